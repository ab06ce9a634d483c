//! The table's byte format: one part per largest channel and its tangents,
//! written and read back, and the embedded sRGB table.

use std::sync::OnceLock;

use super::sigmoid::{LAMBDA_MAX, LAMBDA_MIN};
use super::table::{Table, xy_scale, z_scale};
use crate::error::{Error, Result};

/// File magic of a table part: "PJH" + format version 3 (1: uniform x, y
/// nodes; 2: the paper's z nodes).
pub const MAGIC: [u8; 4] = *b"PJH3";
/// File magic of a tangent part ([`Table::tangents_to_bytes`]).
pub const TANGENT_MAGIC: [u8; 4] = *b"PJT1";
/// Bytes before the tangents: magic, resolution, channel.
pub const TANGENT_HEADER_LEN: usize = 4 + 4 + 4;
/// Bytes before the scale array: magic, resolution, channel, λ range.
pub const HEADER_LEN: usize = 4 + 4 + 4 + 4 + 4;

impl Table {
    /// The sRGB table (IEC 61966-2-1 matrices, D65, CIE 1931, resolution 64),
    /// embedded in the binary and parsed on first use.
    pub fn srgb() -> &'static Table {
        static CELL: OnceLock<Table> = OnceLock::new();
        CELL.get_or_init(|| {
            Table::from_bytes(
                [
                    include_bytes!("../../../data/recovery/jakob2019_srgb_r.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_g.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_b.bin"),
                ],
                [
                    include_bytes!("../../../data/recovery/jakob2019_srgb_r_tangents.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_g_tangents.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_b_tangents.bin"),
                ],
            )
            .expect("the embedded Jakob 2019 sRGB table is valid")
        })
    }

    /// The file of largest channel `l` (0 = R, 1 = G, 2 = B), all
    /// little-endian:
    ///
    /// | offset | type | content |
    /// |---|---|---|
    /// | 0 | 4 bytes | magic `PJH3` ([`MAGIC`]) |
    /// | 4 | u32 | resolution n |
    /// | 8 | u32 | largest channel l |
    /// | 12 | f32 | λ_min = 360 (t = 0) |
    /// | 16 | f32 | λ_max = 830 (t = 1) |
    /// | 20 | n × f32 | z nodes ([`z_scale`]) |
    /// | 20 + 4n | n × f32 | x, y nodes |
    /// | 20 + 8n | n³ × 3 × f32 | normalised (a, b, c), index (k · n + j) · n + i |
    ///
    /// Errors: `l` > 2 ([`Error::OutOfDomain`]).
    pub fn part_to_bytes(&self, l: usize) -> Result<Vec<u8>> {
        let l = Table::check_channel(l)?;
        let n = self.resolution;
        let mut out = Vec::with_capacity(HEADER_LEN + 8 * n + 12 * n * n * n);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&(n as u32).to_le_bytes());
        out.extend_from_slice(&(l as u32).to_le_bytes());
        out.extend_from_slice(&(LAMBDA_MIN as f32).to_le_bytes());
        out.extend_from_slice(&(LAMBDA_MAX as f32).to_le_bytes());
        for s in self.scale().iter().chain(self.xy_nodes()) {
            out.extend_from_slice(&s.to_le_bytes());
        }
        for c in &self.coefficients[l] {
            for v in c {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        Ok(out)
    }

    /// The tangents of largest channel `l`, little-endian:
    ///
    /// | offset | type | content |
    /// |---|---|---|
    /// | 0 | 4 bytes | magic `PJT1` ([`TANGENT_MAGIC`]) |
    /// | 4 | u32 | resolution n |
    /// | 8 | u32 | largest channel l |
    /// | 12 | n³ × 9 × f16 | per node (index as the part's): for x, y, z, the tangent of q √z, q = the quadratic at the [`SAMPLE_WAVELENGTHS`](super::SAMPLE_WAVELENGTHS) ([`tangent_slopes`](super::build::tangent_slopes)) |
    ///
    /// Errors: `l` > 2 ([`Error::OutOfDomain`]).
    pub fn tangents_to_bytes(&self, l: usize) -> Result<Vec<u8>> {
        let l = Table::check_channel(l)?;
        let n = self.resolution;
        let mut out = Vec::with_capacity(TANGENT_HEADER_LEN + 18 * n * n * n);
        out.extend_from_slice(&TANGENT_MAGIC);
        out.extend_from_slice(&(n as u32).to_le_bytes());
        out.extend_from_slice(&(l as u32).to_le_bytes());
        for node in &self.nodes[l] {
            for m in [1, 2, 4] {
                for q in 0..3 {
                    out.extend_from_slice(&node.d[q][m].to_le_bytes());
                }
            }
        }
        Ok(out)
    }

    /// Parse the three parts (largest channel R, G, B) written by
    /// [`part_to_bytes`](Self::part_to_bytes) and their tangents
    /// ([`tangents_to_bytes`](Self::tangents_to_bytes)).
    pub fn from_bytes(parts: [&[u8]; 3], tangents: [&[u8]; 3]) -> Result<Self> {
        let bad = |what: &'static str, value: f64| Error::OutOfDomain {
            what,
            expected: "as written by Table::part_to_bytes (see data/README.md)",
            value,
        };
        let u32_at = |b: &[u8], o: usize| u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
        let f32_at = |b: &[u8], o: usize| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
        let mut resolution = 0;
        let mut coefficients: [Vec<[f32; 3]>; 3] = Default::default();
        for (l, b) in parts.iter().enumerate() {
            if b.len() < HEADER_LEN || b[0..4] != MAGIC {
                return Err(bad("Jakob 2019 table part: magic/length", b.len() as f64));
            }
            let n = u32_at(b, 4) as usize;
            if !(2..=1024).contains(&n) || (l > 0 && n != resolution) {
                return Err(bad("Jakob 2019 table part: resolution", n as f64));
            }
            resolution = n;
            if u32_at(b, 8) as usize != l {
                return Err(bad("Jakob 2019 table part: channel", u32_at(b, 8) as f64));
            }
            if f32_at(b, 12) != LAMBDA_MIN as f32 || f32_at(b, 16) != LAMBDA_MAX as f32 {
                return Err(bad("Jakob 2019 table part: λ range", f32_at(b, 12) as f64));
            }
            let expected = HEADER_LEN + 8 * n + 12 * n * n * n;
            if b.len() != expected {
                return Err(bad("Jakob 2019 table part: length", b.len() as f64));
            }
            let nodes = z_scale(n).into_iter().chain(xy_scale(n));
            for (k, s) in nodes.enumerate() {
                if f32_at(b, HEADER_LEN + 4 * k) != s {
                    return Err(bad("Jakob 2019 table part: axis nodes", k as f64));
                }
            }
            let base = HEADER_LEN + 8 * n;
            coefficients[l] = (0..n * n * n)
                .map(|idx| {
                    let o = base + 12 * idx;
                    [f32_at(b, o), f32_at(b, o + 4), f32_at(b, o + 8)]
                })
                .collect();
            if coefficients[l].iter().flatten().any(|v| !v.is_finite()) {
                return Err(bad(
                    "Jakob 2019 table part: non-finite coefficient",
                    l as f64,
                ));
            }
        }
        let n = resolution;
        let mut slopes: [Vec<[[f32; 3]; 3]>; 3] = Default::default();
        for (l, b) in tangents.iter().enumerate() {
            if b.len() != TANGENT_HEADER_LEN + 18 * n * n * n || b[0..4] != TANGENT_MAGIC {
                return Err(bad("Jakob 2019 tangent part: magic/length", b.len() as f64));
            }
            if u32_at(b, 4) as usize != n || u32_at(b, 8) as usize != l {
                return Err(bad("Jakob 2019 tangent part: resolution/channel", l as f64));
            }
            let f16_at = |o: usize| half::f16::from_le_bytes([b[o], b[o + 1]]).to_f32();
            slopes[l] = (0..n * n * n)
                .map(|idx| {
                    let o = TANGENT_HEADER_LEN + 18 * idx;
                    std::array::from_fn(|axis| {
                        std::array::from_fn(|q| f16_at(o + 6 * axis + 2 * q))
                    })
                })
                .collect();
        }
        Table::from_parts(resolution, coefficients, slopes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_out_of_range_are_none_or_errors() {
        let t = Table::srgb();
        let n = t.resolution();
        assert!(t.node(2, n - 1, n - 1, n - 1).is_some());
        for (l, k, j, i) in [(3, 0, 0, 0), (0, n, 0, 0), (0, 0, n, 0), (0, 0, 0, n)] {
            assert_eq!(t.node(l, k, j, i), None, "{l} {k} {j} {i}");
        }
        assert_eq!(t.node(usize::MAX, 0, 0, 0), None);
        for l in [3, usize::MAX] {
            assert!(matches!(t.part_to_bytes(l), Err(Error::OutOfDomain { .. })));
            assert!(matches!(
                t.tangents_to_bytes(l),
                Err(Error::OutOfDomain { .. })
            ));
        }
    }
}
