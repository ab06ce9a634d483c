//! Building the table: a fit per node, walked along z from a neighbour's
//! solution, and the fit's exact tangents at each node.

use rayon::prelude::*;

use super::fitter::Fitter;
use super::sigmoid::Coefficients;
use super::table::{Table, at_samples, xy_scale, z_scale};
use crate::error::{Error, Result};
use crate::models::rgb::RgbColourspace;

/// Build the table for `colourspace` (under its white's illuminant) at
/// `resolution`, in parallel (rayon), as pbrt-v4's `rgb2spec_opt` does:
/// for each largest channel and each chromaticity column (x, y), start at
/// z = scale[n / 5] and walk up, then down, the z axis, each fit starting
/// from the previous solution; each column's first fit starts from its
/// neighbour column's (walking from the less saturated side).
pub fn build_table(colourspace: &RgbColourspace, resolution: usize) -> Result<Table> {
    let fitter = Fitter::new(colourspace)?;
    build_table_with(&fitter, resolution)
}

/// [`build_table`] with a given [`Fitter`] (e.g. another illuminant).
pub fn build_table_with(fitter: &Fitter, resolution: usize) -> Result<Table> {
    let n = resolution;
    if !(2..=1024).contains(&n) {
        return Err(Error::OutOfDomain {
            what: "Jakob 2019 table resolution",
            expected: "2..=1024",
            value: n as f64,
        });
    }
    let scale = z_scale(n);
    let xy = xy_scale(n);
    // One task per (l, j) row: n columns × n z nodes.
    type Row = (usize, usize, Vec<[f32; 3]>, Vec<[[f32; 3]; 3]>);
    let rows: Vec<Row> = (0..3 * n)
        .into_par_iter()
        .map(|task| {
            let (l, j) = (task / n, task % n);
            let y = xy[j] as f64;
            let rgb_at = |k: usize, i: usize| {
                let z = scale[k] as f64;
                let mut rgb = [0.0; 3];
                rgb[l] = z;
                rgb[(l + 1) % 3] = xy[i] as f64 * z;
                rgb[(l + 2) % 3] = y * z;
                rgb
            };
            let mut row = vec![Coefficients::constant(0.5); n * n]; // [k][i]
            let start_k = n / 5;
            let mut column_start: Option<Coefficients> = None;
            for i in (0..n).rev() {
                let first = fitter.fit(rgb_at(start_k, i), column_start);
                column_start = Some(first.coefficients);
                row[start_k * n + i] = first.coefficients;
                let mut c = first.coefficients;
                for k in start_k + 1..n {
                    c = fitter.fit(rgb_at(k, i), Some(c)).coefficients;
                    row[k * n + i] = c;
                }
                let mut c = first.coefficients;
                for k in (0..start_k).rev() {
                    c = fitter.fit(rgb_at(k, i), Some(c)).coefficients;
                    row[k * n + i] = c;
                }
            }
            let slopes = (0..n * n)
                .map(|at| {
                    let (k, i) = (at / n, at % n);
                    // Black: node 1's x, y slopes and a flat z (the
                    // interpolated q √z tends to a constant).
                    let node_slopes = tangent_slopes(
                        fitter,
                        l,
                        &row[k.max(1) * n + i],
                        rgb_at(k.max(1), i),
                        [&xy, &xy, &scale],
                        [i, j, k.max(1)],
                    );
                    if k == 0 {
                        [node_slopes[0], node_slopes[1], [0.0; 3]]
                    } else {
                        node_slopes
                    }
                })
                .collect();
            let coefficients = row
                .iter()
                .map(|c| c.normalised().map(|v| v as f32))
                .collect();
            (l, j, coefficients, slopes)
        })
        .collect();
    let mut coefficients: [Vec<[f32; 3]>; 3] =
        std::array::from_fn(|_| vec![[0.0f32; 3]; n * n * n]);
    let mut slopes: [Vec<[[f32; 3]; 3]>; 3] =
        std::array::from_fn(|_| vec![[[0.0f32; 3]; 3]; n * n * n]);
    for (l, j, row, row_slopes) in rows {
        for k in 0..n {
            for i in 0..n {
                coefficients[l][(k * n + j) * n + i] = row[k * n + i];
                slopes[l][(k * n + j) * n + i] = row_slopes[k * n + i];
            }
        }
    }
    Table::from_parts(n, coefficients, slopes)
}

/// The Hermite tangents of one node, as the lookup reads them: for each
/// axis v ∈ (x, y, z), d(q √z)/dv · (v_{i+1} − v_{i−1}) (indices clamped
/// to the axis), q the quadratic at the [`SAMPLE_WAVELENGTHS`] — in the
/// units of the central difference Δ f_i = f_{i+1} − f_{i−1} that the
/// lookup's basis ([`hermite_basis`]) scales, so exact tangents and
/// differences share it.
/// From [`Fitter::coefficient_gradient`] (exact at the fitted node) and
/// the node's RGB: r_l = z, r_{l+1} = x z, r_{l+2} = y z; 0 where the
/// gradient is undefined, limited to ±65504 (f16).
pub(super) fn tangent_slopes(
    fitter: &Fitter,
    l: usize,
    coefficients: &Coefficients,
    rgb: [f64; 3],
    axes: [&[f32]; 3],
    at: [usize; 3],
) -> [[f32; 3]; 3] {
    let Some(grad) = fitter.coefficient_gradient(coefficients, rgb) else {
        return [[0.0; 3]; 3];
    };
    let z = rgb[l];
    let (x, y) = (rgb[(l + 1) % 3] / z, rgb[(l + 2) % 3] / z);
    let (rz, n) = (z.sqrt(), coefficients.normalised());
    // d rgb / d (x, y, z).
    let mut d_rgb = [[0.0; 3]; 3];
    d_rgb[0][(l + 1) % 3] = z;
    d_rgb[1][(l + 2) % 3] = z;
    d_rgb[2][l] = 1.0;
    d_rgb[2][(l + 1) % 3] = x;
    d_rgb[2][(l + 2) % 3] = y;
    std::array::from_fn(|axis| {
        let nodes = axes[axis];
        let i = at[axis];
        let spacing = (nodes[(i + 1).min(nodes.len() - 1)] - nodes[i.saturating_sub(1)]) as f64;
        let dg: [f64; 3] = std::array::from_fn(|q| {
            let dn: f64 = (0..3).map(|c| grad[q][c] * d_rgb[axis][c]).sum();
            rz * dn + if axis == 2 { n[q] / (2.0 * rz) } else { 0.0 }
        });
        // Within f16's range, as the table stores it (only next to white,
        // where n runs off towards +∞, does it pass 1e4).
        at_samples(dg).map(|v| (v * spacing).clamp(-65504.0, 65504.0) as f32)
    })
}
