//! Input validation shared by the analysis routines.

use nalgebra::DMatrix;

use super::error::{AnalysisError, Result};

/// The size `n` of a non-empty square matrix, or a shape error naming `what`.
pub(crate) fn square(a: &DMatrix<f64>, what: &str) -> Result<usize> {
    let (r, c) = a.shape();
    if r == 0 || r != c {
        return Err(AnalysisError::ShapeMismatch {
            expected: format!("a non-empty square {what}"),
            found: format!("{r}x{c}"),
        });
    }
    Ok(r)
}

/// A shape error unless `a` is `rows x cols`.
pub(crate) fn shape(a: &DMatrix<f64>, rows: usize, cols: usize, what: &str) -> Result<()> {
    if a.shape() != (rows, cols) {
        let (r, c) = a.shape();
        return Err(AnalysisError::ShapeMismatch {
            expected: format!("{what} of size {rows}x{cols}"),
            found: format!("{r}x{c}"),
        });
    }
    Ok(())
}

/// A [`AnalysisError::NotFinite`] naming the first NaN or infinite entry of `a`.
pub(crate) fn finite(a: &DMatrix<f64>, what: &str) -> Result<()> {
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let x = a[(i, j)];
            if !x.is_finite() {
                return Err(AnalysisError::NotFinite {
                    what: format!("entry ({i}, {j}) of the {what} is {x}"),
                });
            }
        }
    }
    Ok(())
}

/// A [`AnalysisError::NotFinite`] unless `x` is finite.
pub(crate) fn finite_scalar(x: f64, what: &str) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(AnalysisError::NotFinite {
            what: format!("the {what} is {x}"),
        })
    }
}

/// Largest absolute entry.
pub(crate) fn max_abs(a: &DMatrix<f64>) -> f64 {
    max_abs_of(a.as_slice())
}

/// Largest absolute value in a slice.
pub(crate) fn max_abs_of(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// Frobenius norm, computed without overflow for entries up to `f64::MAX`.
pub(crate) fn frobenius(a: &DMatrix<f64>) -> f64 {
    frobenius_of(a.as_slice())
}

/// The Frobenius norm of the entries in a slice, as [`frobenius`].
pub(crate) fn frobenius_of(a: &[f64]) -> f64 {
    let m = max_abs_of(a);
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    let s: f64 = a.iter().map(|x| (x / m) * (x / m)).sum();
    m * s.sqrt()
}

/// The power of two nearest to a positive finite `x` (1 for anything else), so that
/// scaling by it is exact.
pub(crate) fn pow2_near(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let e = x.log2().round().clamp(-1000.0, 1000.0);
    2.0_f64.powi(e as i32)
}
