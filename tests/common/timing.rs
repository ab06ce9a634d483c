//! Wall-clock medians for the examples that time prism against other
//! libraries without criterion.

use std::time::Instant;

/// The median over `reps` repeats of the seconds per call of `f`, a repeat
/// being `loops` back-to-back calls.
pub fn median_secs(reps: usize, loops: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..loops {
                f();
            }
            t.elapsed().as_secs_f64() / loops as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[reps / 2]
}

/// [`median_secs`] with as many calls per repeat as make it last at least
/// `min_s`, judged from one timed call first (which also warms up).
pub fn median_secs_lasting(reps: usize, min_s: f64, mut f: impl FnMut()) -> f64 {
    let t = Instant::now();
    f();
    let once = t.elapsed().as_secs_f64().max(1e-9);
    let loops = ((min_s / once).ceil() as usize).max(1);
    median_secs(reps, loops, f)
}
