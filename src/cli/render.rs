//! `prism render`: a scene file → PNG or OpenEXR.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use prism::render::pipeline::render;
use prism::render::scene::{MAX_IMAGE_SIDE, Mode, Scene, Shading};

use super::{CliError, CliResult, output};

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene (JSON; format in docs/scene.md).
    pub scene: PathBuf,
    /// Output image: .png (8-bit) or .exr (linear float), written atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Override the scene's render.mode.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Override the scene's render.shading.
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,
    /// Override the scene's image.width.
    #[arg(long)]
    pub width: Option<u32>,
    /// Override the scene's image.height.
    #[arg(long)]
    pub height: Option<u32>,
    /// Override the scene's render.wavelengths (spectral mode).
    #[arg(long)]
    pub wavelengths: Option<usize>,
    /// Make a material whose diffuse + specular exceeds 1 at some channel
    /// or wavelength an error (exit 1) instead of a warning.
    #[arg(long)]
    pub strict: bool,
    /// Write the per-wavelength radiance as a spectral OpenEXR (Fichet et
    /// al. 2021 layout, channels S0.<λ>nm) instead of RGB; needs a .exr
    /// output, spectral mode and phong shading.
    #[arg(long)]
    pub spectral_exr: bool,
    /// Print what a spectral render will do (wavelength count, hoisting)
    /// and why, on stderr.
    #[arg(long)]
    pub explain: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum ModeArg {
    Rgb,
    Spectral,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum ShadingArg {
    Wireframe,
    Flat,
    Gouraud,
    Phong,
}

pub fn run(a: RenderArgs) -> CliResult<()> {
    let ext = output::image_extension(&a.output)?;
    for (v, what) in [(a.width, "--width"), (a.height, "--height")] {
        if let Some(v) = v
            && !(1..=MAX_IMAGE_SIDE).contains(&v)
        {
            return Err(CliError::usage(format!(
                "{what} {v}: expected 1..={MAX_IMAGE_SIDE} pixels"
            )));
        }
    }
    let shown = a.scene.display().to_string();
    let mut scene =
        Scene::from_file(&a.scene).map_err(|e| CliError::data(format!("{shown}: {e}")))?;
    if let Some(m) = a.mode {
        scene.render.mode = match m {
            ModeArg::Rgb => Mode::Rgb,
            ModeArg::Spectral => Mode::Spectral,
        };
    }
    if let Some(s) = a.shading {
        scene.render.shading = match s {
            ShadingArg::Wireframe => Shading::Wireframe,
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
        };
    }
    if let Some(w) = a.width {
        scene.image.width = w;
    }
    if let Some(h) = a.height {
        scene.image.height = h;
    }
    if let Some(n) = a.wavelengths {
        scene.render.wavelengths = prism::render::scene::Wavelengths::Count(n);
    }
    scene
        .validate()
        .map_err(|e| CliError::data(format!("{shown}: {e}")))?;
    if a.spectral_exr {
        if ext != "exr" {
            return Err(CliError::usage(
                "--spectral-exr writes OpenEXR: the output must end in .exr",
            ));
        }
        scene.render.mode = Mode::Spectral;
        let image = prism::render::pipeline::render_spectra(&scene, &|_| {})
            .map_err(|e| CliError::data(format!("{shown}: {e}")))?;
        return output::write_atomic(&a.output, |tmp| {
            prism::io::fichet2021::write(tmp, &image).map_err(CliError::data)
        });
    }
    if a.explain {
        if scene.render.mode == Mode::Spectral {
            let plan = prism::render::plan::spectral_plan(&scene);
            let predicted = plan
                .predicted_delta_e
                .map_or("not predicted".to_string(), |e| {
                    format!("predicted ΔE2000 vs 1 nm: {e}")
                });
            eprintln!(
                "prism: explain: {} bins, {}; {predicted}: {}",
                plan.bins,
                if plan.hoisted {
                    "hoisted"
                } else {
                    "per wavelength"
                },
                plan.reason
            );
        } else {
            eprintln!(
                "prism: explain: rgb mode: three channels, clamped per channel as fixed-function GL"
            );
        }
    }
    let rows = scene.image.height as u64;
    let bar = (std::io::stderr().is_terminal() && rows * scene.image.width as u64 > 1 << 20)
        .then(|| indicatif::ProgressBar::new(rows));
    let progress = |n: u64| {
        if let Some(b) = &bar {
            b.inc(n);
        }
    };
    let rendered =
        render(&scene, &progress).map_err(|e| CliError::data(format!("{shown}: {e}")))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if a.strict
        && let Some(e) = rendered.energy.first()
    {
        return Err(CliError::data(format!("{shown}: {e} (--strict)")));
    }
    for w in &rendered.warnings {
        eprintln!("prism: warning: {shown}: {w}");
    }
    output::write_atomic(&a.output, |tmp| {
        rendered.frame.write(tmp).map_err(|e| {
            CliError::data(format!(
                "cannot write output file '{}': {e}; expected a writable file path",
                a.output.display()
            ))
        })
    })
}
