//! The bad-input corpus (`tests/bad/`, each file described in its
//! README.md) through the `prism` binary, as a user would run it, with
//! `-o` into a fresh temporary directory.
//!
//! Every file must fail: exit 1 (bad data) or 2 (bad usage), nothing on
//! stdout, exactly one line on stderr — `prism: error: …` naming the file
//! as it was given — and the output directory left empty (no output file,
//! no temporary file left behind).
//!
//! The command depends on the file's prefix: `spectrum_*` (not a
//! usable spectrum) through `prism color FILE -o out.json` and
//! `prism plot FILE -o out.png`, `colour_*` (a spectrum, plottable, with
//! no defined colour) through `prism color` only, `rows_*` through `prism color --rows FILE -o out.csv`, `scene_*`
//! through `prism render FILE -o out.png`. `mesh_*` files are meshes the
//! scenes refer to.

use std::path::Path;
use std::time::Duration;

mod common;
use common::{run_limited, temp_dir};

/// A run taking longer than this is killed and counts as a failure.
const LIMIT: Duration = Duration::from_secs(60);

fn corpus() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("tests/bad exists")
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

/// The argument vectors to run `name` through (its path given relative to
/// the repository root, the working directory), writing into `out`.
fn commands(name: &str, out: &Path) -> Vec<Vec<String>> {
    let file = format!("tests/bad/{name}");
    let o = |f: &str| out.join(f).display().to_string();
    let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    if name.starts_with("spectrum_") {
        vec![
            v(&["color", &file, "-o", &o("out.json")]),
            v(&["plot", &file, "-o", &o("out.png")]),
        ]
    } else if name.starts_with("colour_") {
        vec![v(&["color", &file, "-o", &o("out.json")])]
    } else if name.starts_with("rows_") {
        vec![v(&["color", "--rows", &file, "-o", &o("out.csv")])]
    } else if name.starts_with("scene_") {
        vec![v(&["render", &file, "-o", &o("out.png")])]
    } else {
        vec![]
    }
}

/// Every corpus file fails cleanly: exit 1 or 2, no stdout, one
/// `prism: error:` line naming the file, nothing left in the output
/// directory.
#[test]
fn every_bad_input_fails_cleanly() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut runs = 0;
    let mut failures = Vec::new();
    for name in corpus() {
        if name == "README.md" || name.starts_with("mesh_") {
            continue;
        }
        let cmds = {
            let probe = temp_dir();
            commands(&name, probe.path())
        };
        assert!(!cmds.is_empty(), "{name}: no command for this prefix");
        for i in 0..cmds.len() {
            let out = temp_dir();
            let args = &commands(&name, out.path())[i];
            let (code, stdout, stderr) = run_limited(args, Path::new(root), LIMIT);
            runs += 1;
            let lines: Vec<&str> = stderr.trim_end().lines().collect();
            let left: Vec<_> = std::fs::read_dir(out.path())
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            let file = format!("tests/bad/{name}");
            let mut wrong = Vec::new();
            if !matches!(code, Some(1) | Some(2)) {
                wrong.push(format!("exit {code:?}"));
            }
            if !stdout.is_empty() {
                wrong.push(format!("stdout {stdout:?}"));
            }
            if lines.len() != 1 || !lines[0].starts_with("prism: error: ") {
                wrong.push(format!("stderr not one error line: {stderr:?}"));
            } else if !lines[0].contains(&file) {
                wrong.push(format!("stderr does not name {file}: {stderr:?}"));
            }
            if !left.is_empty() {
                wrong.push(format!("left behind {left:?}"));
            }
            if wrong.is_empty() {
                eprintln!(
                    "{} → exit {}: {}",
                    args[..2].join(" "),
                    code.unwrap(),
                    lines[0]
                );
            } else {
                failures.push(format!("{args:?}: {}", wrong.join("; ")));
            }
        }
    }
    assert!(runs >= 60, "the corpus has its files ({runs} runs)");
    assert!(
        failures.is_empty(),
        "{} bad runs:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The README lists every corpus file, and only those.
#[test]
fn the_readme_lists_every_file() {
    let readme = include_str!("bad/README.md");
    let listed: Vec<&str> = readme
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .collect();
    let mut files = corpus();
    files.retain(|f| f != "README.md");
    let mut sorted = listed.clone();
    sorted.sort();
    assert_eq!(sorted, files, "README.md table vs tests/bad/");
}
