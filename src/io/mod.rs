//! Reading and writing colour data files.

pub mod fichet2021;
