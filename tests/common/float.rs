//! Float comparison with the tolerance stated at the call.

/// |a − b| ≤ tol · (1 + |b|): relative for |b| ≫ 1, absolute near zero
/// (`b` is the expected value).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// Same length and every pair [`close`].
pub fn all_close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close(*x, *y, tol))
}

/// Same length and every |aᵢ − bᵢ| ≤ tol (absolute).
pub fn all_within(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// Asserts [`all_close`], the message naming `what`, both sides and the
/// tolerance.
#[track_caller]
pub fn assert_all_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert!(
        all_close(got, want, tol),
        "{what}: {got:?} vs {want:?} (tolerance {tol:e} · (1 + |want|))"
    );
}

/// maxᵢ |aᵢ − bᵢ| (0 for empty slices; a NaN difference is passed over,
/// as `f64::max` does); panics on different lengths.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "compared slices differ in length");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
