//! The coefficient table's layout: per largest channel a cube of nodes on
//! non-uniform axes, each node stored as the lookup reads it ([`Node`]).

use rayon::prelude::*;

use super::fitter::solve3;
use super::sigmoid::{LAMBDA_MAX, LAMBDA_MIN};
use crate::error::{Error, Result};

/// The table resolution of the paper, of pbrt-v4 and of the committed table.
pub const RESOLUTION: usize = 64;

/// The coefficient table: for each largest channel l ∈ {R, G, B}, a cube of
/// normalised coefficients at (z = [`z_scale`][k], x = [`xy_scale`][i], y = [`xy_scale`][j])
/// for RGB with rgb[l] = z, rgb[(l + 1) % 3] = x z, rgb[(l + 2) % 3] = y z.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub(super) resolution: usize,
    /// `coefficients[l][((k · n + j) · n + i)]`, normalised, f32.
    pub(super) coefficients: [Vec<[f32; 3]>; 3],
    /// What the lookup reads ([`Node`]: each node's n √z with its
    /// tangents and mixed differences), same index.
    pub(super) nodes: [Vec<Node>; 3],
    /// The coefficients from the quadratic's values ([`vandermonde_inverse`]).
    pub(super) inverse: [[f64; 3]; 3],
    pub(super) inverse_f32: [[f32; 3]; 3],
    /// The z axis (largest channel) and the x, y axes (the other two / z).
    pub(super) z_axis: Axis,
    pub(super) xy_axis: Axis,
}

/// One table node as the lookup reads it: f = n √z, n the node's three
/// normalised coefficients q, and `d[q][m]`, m = dx + 2 dy + 4 dz ∈ 1..8:
/// for m = 1, 2, 4 the exact tangent along x, y, z in central-difference
/// units ([`tangent_slopes`](super::build::tangent_slopes): ∂f/∂v · (v_{i+1} − v_{i−1})), for the mixed
/// m the central differences of those (Δ f_i = f_{i+1} − f_{i−1}, indices
/// clamped: m = 3 is Δy of the x tangent, 5 Δz of x, 6 Δz of y, 7 Δz Δy of
/// x), as f16 bits (`d[q][0]` is 0).
///
/// Why: the tricubic interpolant (cubic Hermite on each axis,
/// [`Table::lookup`]) is a sum over the cell's eight corners of f and these
/// seven terms times products of 1-D Hermite basis functions, so a lookup
/// reads the 8 corner nodes — one cache line each, in 4 pairs of x
/// neighbours — instead of the 4 × 4 × 4 nodes around the point (about 28
/// lines).  The terms enter with weights ≤ 0.15 (first order) down to
/// ≤ 0.003 (third), so f16's 2⁻¹¹ relative rounding stays below the
/// interpolation error, while f keeps f32 (24 bits).  64 bytes, aligned to
/// a cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(super) struct Node {
    pub(super) f: [f32; 4],
    pub(super) d: [[u16; 8]; 3],
}

/// Cells of an axis's locator: the interval of a value in [0, 1] is found
/// from its cell in one or two steps.
const AXIS_CELLS: usize = 4096;

/// A non-uniform interpolation axis on [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Axis {
    nodes: Vec<f32>,
    /// For v in [m / AXIS_CELLS, (m + 1) / AXIS_CELLS): the last node k with
    /// nodes[k] ≤ m / AXIS_CELLS.
    cells: Vec<u16>,
    /// Per interval k, what a lookup in it reads (one load): its ends
    /// v[k], v[k+1], 1 / (v[k+1] − v[k]) and the Hermite tangent factors
    /// (h / (v[k+1] − v[k−1]), h / (v[k+2] − v[k])), h = v[k+1] − v[k],
    /// indices clamped to the axis (so one-sided at its ends, Catmull-Rom
    /// where it is uniform).
    intervals: Vec<Interval>,
}

impl Axis {
    fn new(nodes: Vec<f32>) -> Self {
        let n = nodes.len();
        let cells: Vec<u16> = (0..=AXIS_CELLS)
            .map(|m| {
                let v = (m as f64 / AXIS_CELLS as f64) as f32;
                nodes[1..n - 1].partition_point(|&s| s <= v) as u16
            })
            .collect();
        let intervals = (0..n - 1)
            .map(|k| {
                let v = |i: usize| nodes[i] as f64;
                let h = v(k + 1) - v(k);
                let (km1, kp2) = (k.saturating_sub(1), (k + 2).min(n - 1));
                Interval {
                    start: nodes[k],
                    end: nodes[k + 1],
                    inv_h: (1.0 / h) as f32,
                    t0: (h / (v(k + 1) - v(km1))) as f32,
                    t1: (h / (v(kp2) - v(k))) as f32,
                }
            })
            .collect();
        Axis {
            nodes,
            cells,
            intervals,
        }
    }

    /// The interval k ∈ [0, n − 2] of `v` ∈ [0, 1] and the cubic Hermite
    /// basis there ([`hermite_basis`]).
    #[inline(always)]
    pub(super) fn basis(&self, v: f32) -> (usize, [f32; 4]) {
        // [0, 1] (NaN → 0), so the cell index is in 0..=AXIS_CELLS.
        let v = unit(v);
        let last = self.intervals.len() - 1;
        // SAFETY: v · AXIS_CELLS ∈ [0, AXIS_CELLS] is finite and fits in
        // u32 (no saturating conversion in the per-texel path).
        let m = unsafe { (v * AXIS_CELLS as f32).to_int_unchecked::<u32>() } as usize;
        let mut k = self.cells[m] as usize;
        // Almost always no step (a node inside the cell is rare except
        // where the nodes crowd): a predicted branch keeps the node load
        // off the lookup's dependency chain, which branch-free steps don't.
        while k < last && self.intervals[k].end <= v {
            k += 1;
        }
        let i = &self.intervals[k];
        let d = ((v - i.start) * i.inv_h).clamp(0.0, 1.0);
        (k, hermite_basis(d, i.t0, i.t1))
    }
}

/// `v` limited to [0, 1], NaN → 0.  As selects these are one max and one
/// min instruction; `f32::max` / `min` add NaN fix-ups and `clamp` keeps
/// the NaN.
#[inline(always)]
pub(super) fn unit(v: f32) -> f32 {
    let v = if v > 0.0 { v } else { 0.0 };
    if v < 1.0 { v } else { 1.0 }
}

/// One interval of an [`Axis`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
struct Interval {
    start: f32,
    end: f32,
    inv_h: f32,
    t0: f32,
    t1: f32,
}

/// Wavelengths (nm) at which the table holds the quadratic of R = S(q):
/// its values there ([`Node`]), not its monomial coefficients, because
/// a t² + b t + c cancels (|a|, |b| ≫ |q| where R is between 0 and 1) and
/// rounding the coefficients' tangents to f16 then moves the colour 7 ×
/// more (mean ΔE2000 3.9e-4 against 5.6e-5 in a f64 prototype).
pub const SAMPLE_WAVELENGTHS: [f64; 3] = [440.0, 540.0, 620.0];

fn sample_t() -> [f64; 3] {
    SAMPLE_WAVELENGTHS.map(|l| (l - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN))
}

/// The quadratic a t² + b t + c at the sample wavelengths' t.
pub(super) fn at_samples([a, b, c]: [f64; 3]) -> [f64; 3] {
    sample_t().map(|t| (a * t + b) * t + c)
}

/// Inverse of the Vandermonde matrix rows (t², t, 1): the coefficients
/// from the values at the sample wavelengths.
fn vandermonde_inverse(t: [f64; 3]) -> [[f64; 3]; 3] {
    let mut inv = [[0.0; 3]; 3];
    for col in 0..3 {
        let mut e = [0.0; 3];
        e[col] = 1.0;
        let v = t.map(|t| [t * t, t, 1.0]);
        let x = solve3(v, e).expect("distinct sample wavelengths");
        for row in 0..3 {
            inv[row][col] = x[row];
        }
    }
    inv
}

/// The cubic Hermite basis at local position `d` ∈ [0, 1] of interval k,
/// on [f_k, Δ_k, f_{k+1}, Δ_{k+1}] (Δ_i = f_{i+1} − f_{i−1}, indices
/// clamped): p(d) = h₀₀ f_k + h₁₀ t0 Δ_k + h₀₁ f_{k+1} + h₁₁ t1 Δ_{k+1}.
/// `t0`, `t1` ([`Axis`]'s intervals) turn a difference into the tangent in
/// units of the interval (½ on a uniform grid: Catmull-Rom; 1 at the
/// table's edges: one-sided).
#[inline(always)]
pub(super) fn hermite_basis(d: f32, t0: f32, t1: f32) -> [f32; 4] {
    let d2 = d * d;
    let d3 = d2 * d;
    let h00 = 2.0 * d3 - 3.0 * d2 + 1.0;
    let h10 = d3 - 2.0 * d2 + d;
    let h01 = 3.0 * d2 - 2.0 * d3;
    let h11 = d3 - d2;
    [h00, h10 * t0, h01, h11 * t1]
}

fn smoothstep(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

/// The nodes along the largest channel: smoothstep(smoothstep(g)),
/// g = t (1 + t) / 2, t = k / (n − 1).  The paper's smoothstep∘smoothstep
/// (g = t) crowds the nodes towards black (z ≈ 27 t⁴) and towards 1
/// (1 − z ≈ 27 (1 − t)⁴), where the coefficients change fastest; g's
/// slope ½ at 0 moves about twice as many nodes into the dark decades
/// (z ≈ 1.7 t⁴: node 1 at 1.2e-7, 1e-3 reached at node 9 instead of 5)
/// and keeps the quartic crowding at 1.  Towards black the fit tends to
/// n ∝ 1 / √z (the sigmoid's tail S(q) ≈ 1 / 4q²), and n √z, which the
/// lookup interpolates, is smooth in log z rather than in z: its error
/// over a dark cell goes with the cell's width in log z.  Measured (f64
/// prototype, exact tangents) over 200 000 random in-cube colours: worst
/// ΔE2000 0.0096 with the paper's nodes, 0.0048 with these (slope 0.44 at
/// 0: 0.0049, but the 17³ grid's worst 3.6 × larger).
pub fn z_scale(resolution: usize) -> Vec<f32> {
    (0..resolution)
        .map(|k| {
            let t = k as f64 / (resolution - 1) as f64;
            smoothstep(smoothstep(0.5 * t * (1.0 + t))) as f32
        })
        .collect()
}

/// The nodes along x and y (the other channels over the largest):
/// ½ (smoothstep(t) + smoothstep(smoothstep(t))), t = i / (n − 1).  Denser
/// than the paper's uniform i / (n − 1) near 0 and 1, where the
/// reflectance changes fastest: the most saturated colours (a channel ≈ 0)
/// and the bright edge (two channels equal); first node 8.6e-7, central
/// spacing 1.9 / (n − 1).  Over 200 000 random in-cube colours (skewed
/// towards dark and saturated) the worst lookup went from ΔE2000 3.1 with
/// uniform x, y to 0.016 (the blend beats smoothstep alone, 0.041, and
/// smoothstep∘smoothstep, 0.018).
pub fn xy_scale(resolution: usize) -> Vec<f32> {
    (0..resolution)
        .map(|i| {
            let t = i as f64 / (resolution - 1) as f64;
            (0.5 * (smoothstep(t) + smoothstep(smoothstep(t)))) as f32
        })
        .collect()
}

impl Table {
    /// A table from its parts per largest channel, `resolution³` each,
    /// index `(k · n + j) · n + i`: the normalised coefficients, and each
    /// node's tangents `slopes[l][idx][axis][q]` of q √z, q the quadratic
    /// at the [`SAMPLE_WAVELENGTHS`] ([`tangent_slopes`](super::build::tangent_slopes); the table holds
    /// them as f16, so they are rounded to it here).
    pub fn from_parts(
        resolution: usize,
        coefficients: [Vec<[f32; 3]>; 3],
        slopes: [Vec<[[f32; 3]; 3]>; 3],
    ) -> Result<Self> {
        if !(2..=1024).contains(&resolution) {
            return Err(Error::OutOfDomain {
                what: "Jakob 2019 table resolution",
                expected: "2..=1024",
                value: resolution as f64,
            });
        }
        let cube = resolution * resolution * resolution;
        for len in coefficients
            .iter()
            .map(Vec::len)
            .chain(slopes.iter().map(Vec::len))
        {
            if len != cube {
                return Err(Error::BatchLength { len, bands: cube });
            }
        }
        if slopes
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .any(|v| !v.is_finite())
        {
            return Err(Error::OutOfDomain {
                what: "Jakob 2019 table tangent",
                expected: "finite",
                value: f64::NAN,
            });
        }
        let zs = z_scale(resolution);
        let xys = xy_scale(resolution);
        let nodes = std::array::from_fn(|l| {
            build_nodes(&coefficients[l], &slopes[l], resolution, &zs, &xys)
        });
        let inverse = vandermonde_inverse(sample_t());
        let (z_axis, xy_axis) = (
            Axis::new(z_scale(resolution)),
            Axis::new(xy_scale(resolution)),
        );
        Ok(Table {
            resolution,
            coefficients,
            nodes,
            inverse,
            inverse_f32: inverse.map(|r| r.map(|v| v as f32)),
            z_axis,
            xy_axis,
        })
    }

    /// Resolution n (nodes per axis).
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// The nodes along the largest channel (z).
    pub fn scale(&self) -> &[f32] {
        &self.z_axis.nodes
    }

    /// The nodes along x and y (the other channels over the largest).
    pub fn xy_nodes(&self) -> &[f32] {
        &self.xy_axis.nodes
    }

    /// Normalised coefficients of node (l, k, j, i): largest channel l
    /// (0 = R, 1 = G, 2 = B) at z = [`scale`](Self::scale)`[k]`,
    /// y = [`xy_nodes`](Self::xy_nodes)`[j]`, x = `xy_nodes[i]`; `None` when
    /// l > 2 or an index is not below the resolution.
    pub fn node(&self, l: usize, k: usize, j: usize, i: usize) -> Option<[f32; 3]> {
        let n = self.resolution;
        let inside = l < 3 && k < n && j < n && i < n;
        inside.then(|| self.coefficients[l][(k * n + j) * n + i])
    }

    /// `Ok(l)` for a largest channel 0, 1 or 2.
    pub(super) fn check_channel(l: usize) -> Result<usize> {
        if l < 3 {
            Ok(l)
        } else {
            Err(Error::OutOfDomain {
                what: "Jakob 2019 table largest channel",
                expected: "0 (R), 1 (G) or 2 (B)",
                value: l as f64,
            })
        }
    }
}

/// The [`Node`]s of one largest channel from its normalised coefficients
/// and tangents (index `(k · n + j) · n + i`), in f64 and rounded once.
fn build_nodes(
    part: &[[f32; 3]],
    slopes: &[[[f32; 3]; 3]],
    n: usize,
    zs: &[f32],
    xys: &[f32],
) -> Vec<Node> {
    let n2 = n * n;
    // f = q √z, q the quadratic at the sample wavelengths (a linear
    // function of the coefficients n): towards black n grows as 1 / √z
    // (the sigmoid's tail, S(q) ≈ 1 / 4q²) and n √z tends to a constant
    // shape, which interpolates along z almost exactly.  Node 0 (black)
    // takes node 1's: the limit.
    let f: Vec<[f64; 3]> = (0..part.len())
        .into_par_iter()
        .map(|idx| {
            let k = (idx / n2).max(1);
            let root = (zs[k] as f64).sqrt();
            at_samples(part[k * n2 + idx % n2].map(f64::from)).map(|v| v * root)
        })
        .collect();
    // The tangents rounded to f16 first, so the mixed differences are
    // those of what the node stores.
    // Each tangent limited to the steeper of its two secants (a magnitude
    // limit in the spirit of Fritsch–Carlson, not their monotone one):
    // exact tangents that run away from the neighbouring nodes (a few very
    // dark purple cells, where q √z bends sharply) otherwise make the cubic
    // overshoot.  Measured: it changes the 17³ grid by < 1 % and takes the
    // very dark set (largest channel 1e-7 … 1e-4) from 0.049 to 0.0067.
    let limited_slope = |idx: usize, axis: usize| {
        let raw = slopes[idx][axis].map(|v| half::f16::from_f32(v).to_f64());
        let i = [idx % n, (idx / n) % n, idx / n2][axis];
        let stride = [1, n, n2][axis];
        let v: &[f32] = if axis == 2 { zs } else { xys };
        let pos = |i: usize| v[i] as f64;
        let s = pos((i + 1).min(n - 1)) - pos(i.saturating_sub(1));
        let mut limit = [0.0f64; 3];
        for (lo, hi) in [(i.saturating_sub(1), i), (i, (i + 1).min(n - 1))] {
            if hi > lo {
                let (a, b) = (
                    f[idx - i * stride + lo * stride],
                    f[idx - i * stride + hi * stride],
                );
                for q in 0..3 {
                    limit[q] = limit[q].max((b[q] - a[q]).abs() * s / (pos(hi) - pos(lo)));
                }
            }
        }
        // Rounded to f16 again, so the limited tangent is what the node
        // and the tangent file hold, and reading that file back gives the
        // same table (the limit is then idempotent).
        [0, 1, 2].map(|q| half::f16::from_f64(raw[q].clamp(-limit[q], limit[q])).to_f64())
    };
    // Once per node and axis: the mixed terms below read each tangent up
    // to nine times.
    let limited: Vec<[[f64; 3]; 3]> = (0..part.len())
        .into_par_iter()
        .map(|idx| std::array::from_fn(|axis| limited_slope(idx, axis)))
        .collect();
    let slope = |idx: usize, axis: usize| limited[idx][axis];
    let mut nodes = Vec::with_capacity(part.len());
    huge_pages(&mut nodes);
    (0..part.len())
        .into_par_iter()
        .map(|idx| {
            // Δ along `axis` of `value`: (i + 1) − (i − 1), clamped.
            let along = |axis: usize, idx: usize, value: &dyn Fn(usize) -> [f64; 3]| {
                let i = [idx % n, (idx / n) % n, idx / n2][axis];
                let stride = [1, n, n2][axis];
                let (up, down) = ((i + 1).min(n - 1), i.saturating_sub(1));
                let (a, b) = (
                    value(idx - i * stride + up * stride),
                    value(idx - i * stride + down * stride),
                );
                [0, 1, 2].map(|q| a[q] - b[q])
            };
            let x = |i: usize| slope(i, 0);
            let xy = |i: usize| along(1, i, &x);
            let terms: [[f64; 3]; 8] = [
                [0.0; 3],
                x(idx),
                slope(idx, 1),
                xy(idx),
                slope(idx, 2),
                along(2, idx, &x),
                along(2, idx, &|i| slope(i, 1)),
                along(2, idx, &xy),
            ];
            // Clamped to f16's range, so never ∞ (0 · ∞ = NaN in the sum).
            let d = std::array::from_fn(|q| {
                std::array::from_fn(|m| match m {
                    0 => 0,
                    _ => half::f16::from_f64(terms[m][q].clamp(-65504.0, 65504.0)).to_bits(),
                })
            });
            let [f0, f1, f2] = f[idx].map(|v| v as f32);
            Node {
                f: [f0, f1, f2, 0.0],
                d,
            }
        })
        .collect_into_vec(&mut nodes);
    nodes
}

/// Ask the kernel to back the (not yet touched) capacity of `v` with 2 MiB
/// pages where it can: a lookup touches 4 far-apart places of a ~17 MB part,
/// and with 4 KiB pages each is a TLB miss.  A hint: nothing changes if
/// transparent huge pages are off.
fn huge_pages<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_mut_ptr() as usize;
        let end = start + v.capacity() * std::mem::size_of::<T>();
        let (a, b) = (start.div_ceil(HUGE) * HUGE, end / HUGE * HUGE);
        if a < b {
            // SAFETY: [a, b) is inside v's allocation; MADV_HUGEPAGE only
            // changes how it is backed, not its contents.
            unsafe { libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_HUGEPAGE) };
        }
    }
}
