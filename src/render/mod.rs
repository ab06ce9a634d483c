//! Rendering: the OpenGL fixed-function lighting model on RGB or on spectra.
//!
//! Data flows one way: the renderer calls the colour core (spectra,
//! tristimulus, models), never the reverse.  Within it a scene goes one way
//! too: [`scene`] (the JSON, validated) → [`assemble`] (lights, materials
//! and geometry in eye space: a `World`) → [`plan`] (what a
//! spectral render computes) → visibility and lighting ([`camera`],
//! [`geometry`], [`lighting`], [`whitted`], [`kernel`]) → [`film`] (pixel
//! sinks, the [`film::Frame`]) → an image ([`crate::io::image`]);
//! [`pipeline`] drives it.

pub mod assemble;
pub mod camera;
pub mod colour;
pub mod dielectric;
pub mod film;
pub mod geometry;
pub mod kernel;
pub mod lighting;
pub mod pipeline;
pub mod plan;
pub mod sampling;
pub mod scene;
pub mod whitted;
mod wireframe;
pub mod world;
