//! Critical speed by the eigenvalues of the state matrix.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};

use super::error::{AnalysisError, Result};
use super::kernel::Work;
use super::modes::max_real_part;
use super::options::{CriticalSpeedOptions, Crossing, Direction};
use super::search::{Sample, first_change};

/// The verdict of the eigenvalue route at one speed, and its margin: the largest real
/// part of the eigenvalues minus the threshold, `g(v) - σ(v)`.
/// Also returns the leading eigenvalue.
fn sample_by_eigenvalues(
    work: &mut Work,
    a: &DMatrix<f64>,
    opts: &CriticalSpeedOptions,
) -> Result<(Sample, Complex<f64>)> {
    let (leading, scale) = work.leading_eigenvalue(a)?;
    let margin = leading.re - opts.tolerance.threshold(scale);
    let sample = Sample {
        unstable: margin > 0.0,
        margin,
        kind: 0,
    };
    Ok((sample, leading))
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
/// stable. The eigenvalues come from the balanced matrix, reduced to Hessenberg form
/// and iterated by the Francis double-shift QR (EISPACK's `hqr`, into reused buffers;
/// nalgebra's Schur decomposition if it does not converge).
///
/// The search works on the continuous margin `g(v) - σ(v)`, whose sign is the
/// verdict. It is evaluated at `opts.samples` equally spaced speeds from `lo` up until
/// the verdict differs from the one at `lo`; whenever the parabola through the last
/// three margins has its extremum between them on the other side of zero, the margin
/// is evaluated there too, which finds a narrow window between samples that the
/// margin's curvature announces (a window that gives no such hint is missed: see
/// [`CriticalSpeedOptions::samples`]). The first bracket of a change is then narrowed
/// by the ITP method (inverse quadratic interpolation of the margin, truncated and
/// projected towards the midpoint: superlinear on a smooth margin, never more than
/// one step more than bisection on this route's margin) until narrower than `opts.rel_tol` times its upper
/// end. The [`Crossing`] reports the midpoint of that bracket and the critical
/// eigenvalue: the leading one at the bracket's unstable end, where the crossing root
/// has passed the threshold and so lies above every marginal root (its frequency is 0
/// for a real root).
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
    let mut work = Work::new();
    // The leading eigenvalue at the latest unstable speed: usually the bracket's
    // unstable end, which then needs no evaluation more.
    let mut last_unstable = None;
    let bracket = first_change(lo, hi, opts, &mut |v| {
        let (sample, leading) = sample_by_eigenvalues(&mut work, &state_at(v)?, opts)?;
        if sample.unstable {
            last_unstable = Some((v, leading));
        }
        Ok(sample)
    })?;
    let Some(bracket) = bracket else {
        return Err(no_crossing(&mut state_at, lo, hi));
    };
    let end = bracket.unstable_end();
    let eigenvalue = match last_unstable {
        Some((v, leading)) if v == end => leading,
        _ => sample_by_eigenvalues(&mut work, &state_at(end)?, opts)?.1,
    };
    Ok(Crossing {
        speed: bracket.mid(),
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
