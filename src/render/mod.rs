//! Rendering: the OpenGL fixed-function lighting model on RGB or on spectra.
//!
//! Data flows one way: the renderer calls the colour core (spectra,
//! tristimulus, models), never the reverse.

pub mod colour;
pub mod dielectric;
pub mod geometry;
pub mod kernel;
pub mod lighting;
pub mod pipeline;
pub mod scene;
pub mod whitted;
