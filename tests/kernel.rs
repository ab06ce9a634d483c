//! The wavelength kernel at every dispatch level and in both layouts
//! against the scalar reference: ≤ 1e-5 relative (issue 7), on random
//! tiles with 1–8 lights and 1–96 wavelengths.

use prism::recovery::jakob2019::{Jakob2019, normalised_wavelengths};
use prism::render::kernel::{
    LANES, Layout, SpectralLights, Tile, shade_tile, shade_tile_scalar, shade_tile_with,
};
use prism::simd::{Level, detected};

mod common;
use common::Rng;

fn setup(rng: &mut Rng, n: usize, count: usize) -> (SpectralLights, Tile) {
    let nm: Vec<f32> = (0..n)
        .map(|k| 380.0 + (k as f32 + 0.5) * 400.0 / n as f32)
        .collect();
    let lights: Vec<Vec<f32>> = (0..count)
        .map(|_| (0..n).map(|_| 0.2 + rng.uniform_f32()).collect())
        .collect();
    let weights: Vec<[f32; 3]> = (0..n).map(|_| rng.uniform3_f32()).collect();
    let table = Jakob2019::srgb().table();
    let coeffs: Vec<[f32; 3]> = (0..LANES)
        .map(|_| table.lookup_f32(rng.uniform3_f32()))
        .collect();
    let tile = Tile {
        a: std::array::from_fn(|p| coeffs[p][0]),
        b: std::array::from_fn(|p| coeffs[p][1]),
        c: std::array::from_fn(|p| coeffs[p][2]),
        factors: (0..count)
            .map(|_| std::array::from_fn(|_| rng.uniform_f32()))
            .collect(),
    };
    (
        SpectralLights::new(normalised_wavelengths(&nm), &lights, weights).unwrap(),
        tile,
    )
}

#[test]
fn every_level_and_layout_matches_the_scalar_reference() {
    let mut rng = Rng::xorshift64(0x1234_5678_9abc_def1);
    let mut worst = 0.0f32;
    let levels = detected().up_to();
    for n in [1, 7, 8, 16, 31, 32, 64, 81, 96] {
        for count in [1, 3, 8] {
            let (lights, tile) = setup(&mut rng, n, count);
            let want = shade_tile_scalar(&lights, &tile).unwrap();
            for &level in &levels {
                for layout in [Layout::PixelsInLanes, Layout::WavelengthsInLanes] {
                    let got = shade_tile_with(&lights, &tile, level, layout).unwrap();
                    for p in 0..LANES {
                        for c in 0..3 {
                            let d = (got[p][c] - want[p][c]).abs() / want[p][c].abs().max(1e-6);
                            worst = worst.max(d);
                            assert!(
                                d <= 1e-5,
                                "{level:?} {layout:?} n={n} lights={count} pixel {p}: {} vs {}",
                                got[p][c],
                                want[p][c]
                            );
                        }
                    }
                }
            }
        }
    }
    let (lights, tile) = setup(&mut rng, 32, 4);
    assert_eq!(
        shade_tile(&lights, &tile),
        shade_tile_with(&lights, &tile, prism::simd::level(), Layout::PixelsInLanes)
    );
    println!("levels {levels:?}: worst relative {worst:e}");
    assert!(levels.contains(&Level::Scalar));
}

#[test]
fn mismatched_lengths_are_refused() {
    assert!(SpectralLights::new(vec![0.1, 0.2], &[vec![1.0]], vec![[0.0; 3]; 2]).is_none());
    assert!(SpectralLights::new(vec![0.1, 0.2], &[vec![1.0, 1.0]], vec![[0.0; 3]; 1]).is_none());
}
