//! Critical speed by the eigenvalues of the state matrix.

use std::f64::consts::PI;

use nalgebra::DMatrix;

use super::error::{AnalysisError, Result};
use super::modes::{leading_eigenvalue, max_real_part};
use super::options::{CriticalSpeedOptions, Crossing, Direction};
use super::scale::spectral_scale;
use super::search::{first_change, refine};

/// The verdict of the eigenvalue route: is the largest real part above the threshold?
fn unstable_by_eigenvalues(a: &DMatrix<f64>, opts: &CriticalSpeedOptions) -> Result<bool> {
    let sigma = opts.tolerance.threshold(spectral_scale(a)?);
    Ok(max_real_part(a)? > sigma)
}

/// The stability margins at both ends, for a [`AnalysisError::NoCrossing`] report (NaN
/// where a margin cannot be computed).
pub(crate) fn no_crossing(
    state_at: &mut dyn FnMut(f64) -> Result<DMatrix<f64>>,
    lo: f64,
    hi: f64,
) -> AnalysisError {
    let mut margin = |v: f64| {
        state_at(v)
            .and_then(|a| max_real_part(&a))
            .unwrap_or(f64::NAN)
    };
    AnalysisError::NoCrossing {
        lo,
        hi,
        max_real_lo: margin(lo),
        max_real_hi: margin(hi),
    }
}

/// The speed in `[lo, hi]` at which the system `x' = A(v) x` changes stability, found
/// from the eigenvalues of `A(v) = state_at(v)`.
///
/// The verdict at a speed is *unstable* when the largest real part `g(v)` of the
/// eigenvalues exceeds the threshold `σ` of `opts.tolerance` (by default `1e-10` times
/// the [`spectral_scale`](super::spectral_scale) of `A(v)`): roots within `σ` of the
/// imaginary axis count as not growing, so a marginally stable, conservative system is
/// stable. The verdict is evaluated at `opts.samples` equally spaced speeds from `lo`
/// up; the first interval where it changes is bisected until narrower than
/// `opts.rel_tol` times the speed. The [`Crossing`] reports the midpoint of that
/// bracket and the critical eigenvalue: the leading one at the unstable end of the
/// bracket bisected further, to adjacent floats, where the crossing root has just passed
/// the threshold and so lies above every marginal root (its frequency is 0 for a real
/// root).
///
/// Errors: `lo <= 0` gives [`AnalysisError::NonPositiveSpeed`], `hi <= lo` (or a
/// non-finite end) [`AnalysisError::BadInterval`], no change of verdict
/// [`AnalysisError::NoCrossing`] with `g` at both ends; errors of `state_at` and of the
/// eigenvalue solver are passed on.
///
/// ```
/// use kane_core::analysis::{CriticalSpeedOptions, DMatrix, Direction, critical_speed};
/// // x'' + (1 - v) x' + 4 x = 0: damping vanishes at v = 1.
/// let a = |v: f64| Ok(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, v - 1.0]));
/// let x = critical_speed(a, 0.5, 2.0, &CriticalSpeedOptions::default()).unwrap();
/// assert!((x.speed - 1.0).abs() < 1e-8);
/// assert_eq!(x.direction, Direction::BecomesUnstable);
/// assert!((x.frequency_hz - 2.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-8);
/// ```
pub fn critical_speed<F>(
    mut state_at: F,
    lo: f64,
    hi: f64,
    opts: &CriticalSpeedOptions,
) -> Result<Crossing>
where
    F: FnMut(f64) -> Result<DMatrix<f64>>,
{
    opts.validate(lo, hi)?;
    let bracket = {
        let mut unstable = |v: f64| unstable_by_eigenvalues(&state_at(v)?, opts);
        first_change(lo, hi, opts, &mut unstable)?
    };
    let Some(bracket) = bracket else {
        return Err(no_crossing(&mut state_at, lo, hi));
    };
    let fine = {
        let mut unstable = |v: f64| unstable_by_eigenvalues(&state_at(v)?, opts);
        refine(&bracket, &mut unstable)?
    };
    let eigenvalue = leading_eigenvalue(&state_at(fine.unstable_end())?)?;
    let speed = bracket.mid();
    Ok(Crossing {
        speed,
        bracket: (bracket.lo, bracket.hi),
        direction: if bracket.unstable_lo {
            Direction::BecomesStable
        } else {
            Direction::BecomesUnstable
        },
        frequency_hz: eigenvalue.im.abs() / (2.0 * PI),
        eigenvalue,
    })
}
