//! Reading and writing colour data files: images ([`image`]: PNG and
//! OpenEXR of linear RGB) and spectral images ([`fichet2021`]: the
//! spectral OpenEXR layout).

pub mod fichet2021;
pub mod image;
