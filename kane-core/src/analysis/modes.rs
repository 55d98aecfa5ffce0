//! Eigenvalues and modal quantities of a state matrix.

use std::cmp::Ordering;
use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};

use super::check;
use super::error::{AnalysisError, Result};
use super::scale::balance;

/// Total QR sweeps allowed per row of the matrix before a Schur attempt gives up.
const SWEEPS_PER_ROW: usize = 100;

/// The order of [`eigenvalues`]: real part descending, then imaginary part descending.
pub(crate) fn by_real_then_imag_desc(x: &Complex<f64>, y: &Complex<f64>) -> Ordering {
    y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im))
}

/// An orthogonal reflection `I - 2 w w^T / w^T w` with a fixed, generic `w`: used to
/// move a matrix on which the QR iteration stalls (a cyclic permutation, say) to a
/// similar one on which it does not.
fn reflected(b: &DMatrix<f64>, seed: usize) -> DMatrix<f64> {
    let n = b.nrows();
    let w = DVector::from_fn(n, |i, _| {
        1.0 + (((i + 1) * (seed + 3)) as f64 * 0.618_033_988_75) % 1.0
    });
    let ww = w.dot(&w);
    let h = DMatrix::identity(n, n) - (&w * w.transpose()) * (2.0 / ww);
    &h * b * &h
}

/// The eigenvalues of a checked, balanced matrix, unsorted.
fn schur_eigenvalues(b: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    let n = b.nrows();
    if b.iter().all(|x| *x == 0.0) {
        return Ok(vec![Complex::new(0.0, 0.0); n]);
    }
    let max_niter = SWEEPS_PER_ROW * n;
    // Entries of order one (an exact power-of-two scaling), so that the 2x2 blocks'
    // discriminants cannot overflow.
    let rho = check::pow2_near(check::max_abs(b));
    let b = b / rho;
    for attempt in 0..3 {
        let m = if attempt == 0 {
            b.clone()
        } else {
            reflected(&b, attempt)
        };
        if let Some(schur) = m.try_schur(f64::EPSILON, max_niter) {
            let ev: Vec<Complex<f64>> = schur
                .complex_eigenvalues()
                .iter()
                .map(|z| z * rho)
                .collect();
            if ev.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
                return Ok(ev);
            }
        }
    }
    Err(AnalysisError::EigenFailed { size: n })
}

/// The eigenvalues of a square matrix, sorted deterministically: by real part
/// descending, then by imaginary part descending (so of a complex pair, the root with
/// positive imaginary part comes first).
///
/// Computed by the real Schur decomposition (nalgebra's implicit double-shift QR with a
/// bounded number of sweeps) of the balanced matrix; if the iteration stalls, it is
/// retried on an orthogonally similar matrix, and [`AnalysisError::EigenFailed`] is
/// returned only if that fails too. Accuracy: eigenvalue errors are of the order of
/// `ε ·` [`spectral_scale`](super::spectral_scale) times the eigenvalue's condition
/// number (larger near a repeated, defective root).
///
/// ```
/// use kane_core::analysis::{DMatrix, eigenvalues};
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]);
/// let ev = eigenvalues(&a).unwrap();
/// assert!((ev[0].im - 2.0).abs() < 1e-12 && (ev[1].im + 2.0).abs() < 1e-12);
/// ```
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    check::square(a, "state matrix")?;
    check::finite(a, "state matrix")?;
    let mut ev = schur_eigenvalues(&balance(a))?;
    ev.sort_by(by_real_then_imag_desc);
    Ok(ev)
}

/// The largest real part of the eigenvalues: the stability margin (negative for an
/// asymptotically stable system).
pub fn max_real_part(a: &DMatrix<f64>) -> Result<f64> {
    Ok(leading_eigenvalue(a)?.re)
}

/// The eigenvalue of largest real part (of a complex pair, the one with positive
/// imaginary part): the first of [`eigenvalues`].
pub fn leading_eigenvalue(a: &DMatrix<f64>) -> Result<Complex<f64>> {
    let ev = eigenvalues(a)?;
    ev.first().copied().ok_or(AnalysisError::ShapeMismatch {
        expected: "a non-empty square state matrix".into(),
        found: "0x0".into(),
    })
}

/// One eigenvalue `λ = σ + iω_d` of a state matrix and the modal quantities derived
/// from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// The eigenvalue `λ`.
    pub eigenvalue: Complex<f64>,
    /// Damped frequency in hertz, `|Im λ| / 2π` (0 for a real root).
    pub frequency_hz: f64,
    /// Damped natural frequency in rad/s, `ω_d = |Im λ|`.
    pub damped_frequency: f64,
    /// Undamped natural frequency in rad/s, `ω_n = |λ|`.
    pub natural_frequency: f64,
    /// Damping ratio `ζ = -Re λ / |λ|`: in `(0, 1]` for a decaying mode, negative for a
    /// growing one, 0 for a purely imaginary root, ±1 for a real root (`+1` when it
    /// decays). By convention `ζ = 1` for `λ = 0` (the limit of a decaying real root;
    /// a rigid-body mode, neither decaying nor oscillating).
    pub damping_ratio: f64,
}

impl Mode {
    /// The modal quantities of one eigenvalue.
    pub fn from_eigenvalue(eigenvalue: Complex<f64>) -> Mode {
        let natural_frequency = eigenvalue.norm();
        let damped_frequency = eigenvalue.im.abs();
        let damping_ratio = if natural_frequency > 0.0 {
            -eigenvalue.re / natural_frequency
        } else {
            1.0
        };
        Mode {
            eigenvalue,
            frequency_hz: damped_frequency / (2.0 * PI),
            damped_frequency,
            natural_frequency,
            damping_ratio,
        }
    }

    /// Undamped natural frequency in hertz, `|λ| / 2π`.
    pub fn natural_frequency_hz(&self) -> f64 {
        self.natural_frequency / (2.0 * PI)
    }
}

/// One [`Mode`] per eigenvalue, in the order of [`eigenvalues`] (both roots of a
/// complex pair are listed; they differ only in the sign of `Im λ`).
pub fn modes(a: &DMatrix<f64>) -> Result<Vec<Mode>> {
    Ok(eigenvalues(a)?
        .into_iter()
        .map(Mode::from_eigenvalue)
        .collect())
}
