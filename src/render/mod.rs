//! Rendering: the OpenGL fixed-function lighting model on RGB or on spectra.
//!
//! Data flows one way: the renderer calls the colour core (spectra,
//! tristimulus, models), never the reverse.

pub mod lighting;
