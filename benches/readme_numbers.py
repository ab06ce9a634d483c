"""The speed table of docs/performance.md ("Against colour-science and palette"), measured in one run.

    .venv-ref/bin/python benches/readme_numbers.py [--batch 100000] [--rows 100000]

Runs, in one session:

- `compare_colour.measure` (prism's examples/bench_vs_colour.rs against
  colour-science 0.4.7 with its cache off): one fresh 5 nm spectrum -> XYZ by
  ASTM E308 and by Integration, and a batch of --batch spectra x 81 bands;
- `compare_cli_colour.measure`: `prism color --rows` on a --rows CSV against
  colour-science doing the same job (loadtxt, msds_to_XYZ, XYZ_to_sRGB,
  savetxt), whole jobs;
- examples/bench_vs_palette.rs: prism against palette 0.7 on the
  conversions of benches/models.rs (1e6 elements, one thread).

Writes docs/readme_numbers.md (the table pasted into docs/performance.md) and prints it.  The
machine is shared and noisy: the figures are from one run; read the ratios.
"""

import argparse
import datetime
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_cli_colour  # noqa: E402
import compare_colour  # noqa: E402

ROOT = compare_colour.ROOT
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))


def machine():
    model = "unknown CPU"
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return f"{model}, {os.cpu_count()} vCPUs"


def palette(n):
    subprocess.run(["cargo", "build", "--release", "--quiet", "--example", "bench_vs_palette"],
                   cwd=ROOT, check=True)
    exe = os.path.join(TARGET, "release", "examples", "bench_vs_palette")
    return json.loads(subprocess.run([exe, str(n)], check=True, capture_output=True,
                                     text=True).stdout)


def t(s):
    """Seconds, in the unit that reads best."""
    for unit, f in (("s", 1.0), ("ms", 1e3), ("µs", 1e6), ("ns", 1e9)):
        if s * f >= 1.0:
            return f"{s * f:.3g} {unit}"
    return f"{s * 1e9:.2g} ns"


def count(n):
    return f"{n:,}".replace(",", " ")


def e(x):
    return f"{x:.1e}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=100_000, help="spectra in the batch case")
    ap.add_argument("--rows", type=int, default=100_000, help="rows in the CLI case")
    ap.add_argument("--palette-n", type=int, default=1_000_000, help="elements per conversion")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "readme_numbers.md"))
    args = ap.parse_args()

    started = time.perf_counter()
    sp = compare_colour.measure(args.batch)
    cli = compare_cli_colour.measure(args.rows)
    pal = palette(args.palette_n)
    elapsed = time.perf_counter() - started
    p = sp["prism"]

    rows = []
    for key, name in (("astm_e308", "ASTM E308"), ("integration", "Integration (Sprague to 1 nm)")):
        c = sp[f"colour_single_{key}_s"]
        prep, fresh = p[f"single_{key}_prepared_s"], p[f"single_{key}_fresh_s"]
        rows.append((
            f"one fresh 5 nm spectrum → XYZ, {name}, D65 (`sd_to_XYZ`, cache off)",
            t(c), f"{t(prep)} · {t(fresh)}", f"{c / prep:.0f}× · {c / fresh:.0f}×",
            f"{e(sp[f'single_{key}_max_dxyz'])} (64 spectra)",
        ))
    c = sp["colour_batch_s"]
    rows.append((
        f"batch of {count(args.batch)} spectra × 81 bands → XYZ, Integration, per spectrum "
        f"(`msds_to_XYZ` on an ndarray with `shape=`; prism `apply_batch`, {p['threads']} threads)",
        t(c), t(p["batch_per_spectrum_s"]), f"{c / p['batch_per_spectrum_s']:.0f}×",
        f"{e(sp['batch_max_dxyz_exact'])} vs colour's 1 nm path; {e(sp['batch_max_dxyz_ndarray'])} "
        f"vs the timed 5 nm ndarray path (it sums at 5 nm)",
    ))
    n = cli["rows"]
    rows.append((
        f"CLI end to end: {count(n)} × 81 CSV ({cli['size_mb']:.0f} MB) → CSV of XYZ + sRGB, per "
        f"spectrum (`prism color --rows`, ASTM E308, vs `np.loadtxt` + `msds_to_XYZ` + "
        f"`XYZ_to_sRGB` + `np.savetxt`; whole jobs {t(cli['t_colour'])} / {t(cli['t_prism'])})",
        t(cli["t_colour"] / n), t(cli["t_prism"] / n), f"{cli['t_colour'] / cli['t_prism']:.1f}×",
        f"XYZ {e(cli['d_astm'])} vs colour's ASTM E308; {cli['d_int']:.3f} vs the timed "
        f"Integration (5 nm, 380–780 nm); sRGB {e(cli['d_rgb'])}",
    ))
    for key, name, note in (
        ("xyz_to_srgb_encoded", "XYZ → sRGB (encoded)",
         "sRGB; prism the IEC 61966-2-1 matrix, palette its own from the primaries "
         f"(over the {count(pal['xyz_to_srgb_encoded']['compared'])} in-gamut inputs; palette clamps the rest)"),
        ("srgb_to_lab", "sRGB (encoded) → CIELAB", "L*a*b*; the same matrix difference"),
        ("delta_e_2000", "CIEDE2000", "ΔE (prism matches colour-science to 2.3e-10)"),
    ):
        r = pal[key]
        rows.append((
            f"palette 0.7: {name}, {count(pal['n'])} elements, one thread, per element",
            t(r["palette_s"]), t(r["prism_s"]), f"{r['palette_s'] / r['prism_s']:.2f}×",
            f"{e(r['max_diff'])} {note}",
        ))

    when = datetime.date.today().isoformat()
    md = [
        f"Measured in one run by `benches/readme_numbers.py` ({when}, {elapsed:.0f} s) on "
        f"{machine()}, shared with other jobs: the absolute times move between runs by up to "
        f"~2×, read the ratios.  Reference: colour-science 0.4.7 (numpy, one thread) or "
        f"palette 0.7; prism release build.  \"·\": observer/illuminant prepared once · "
        f"prepared every call.  Max difference: |ΔXYZ| on Y = 100 unless said.",
        "",
        "| case | reference | prism | prism faster by | max difference |",
        "|---|---|---|---|---|",
    ]
    md += [f"| {' | '.join(r)} |" for r in rows]
    text = "\n".join(md) + "\n"
    with open(args.output, "w", encoding="utf-8") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
