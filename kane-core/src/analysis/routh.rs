//! The Routh–Hurwitz route: stability from the characteristic polynomial alone.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};

use super::charpoly::characteristic_polynomial;
use super::check;
use super::critical::no_crossing;
use super::error::{AnalysisError, Result};
use super::options::{CriticalSpeedOptions, Crossing, Direction};
use super::roots::roots;
use super::scale::spectral_scale;
use super::search::{first_change, refine};

/// `coeffs / coeffs[0]`, checked: non-empty, finite, leading coefficient non-zero.
fn monic(coeffs: &[f64]) -> Result<Vec<f64>> {
    let Some(&a0) = coeffs.first() else {
        return Err(AnalysisError::ShapeMismatch {
            expected: "at least one polynomial coefficient".into(),
            found: "none".into(),
        });
    };
    if let Some(k) = coeffs.iter().position(|c| !c.is_finite()) {
        return Err(AnalysisError::NotFinite {
            what: format!("polynomial coefficient {k} is {}", coeffs[k]),
        });
    }
    if a0 == 0.0 {
        return Err(AnalysisError::ZeroLeadingCoefficient);
    }
    let out: Vec<f64> = coeffs.iter().map(|c| c / a0).collect();
    if let Some(k) = out.iter().position(|c| !c.is_finite()) {
        return Err(AnalysisError::NotFinite {
            what: format!("polynomial coefficient {k} divided by the leading one overflows"),
        });
    }
    Ok(out)
}

/// The leading principal minors of the Hurwitz matrix of a monic polynomial.
fn minors(b: &[f64]) -> Vec<f64> {
    let n = b.len() - 1;
    // H[i][j] = b[2j - i + 1] (0-based), zero outside 0..=n.
    let h = DMatrix::from_fn(n, n, |i, j| {
        let k = 2 * j + 1;
        if k >= i && k - i <= n { b[k - i] } else { 0.0 }
    });
    (1..=n)
        .map(|k| h.view((0, 0), (k, k)).clone_owned().lu().determinant())
        .collect()
}

/// The Hurwitz determinants `Δ_1, ..., Δ_n` of `a_0 s^n + a_1 s^{n-1} + ... + a_n`
/// (`coeffs` in descending powers, as [`characteristic_polynomial`] gives them): the
/// leading principal minors of the Hurwitz matrix `H_ij = a_{2j-i}` (1-based, `a_k = 0`
/// outside `0..=n`), after dividing every coefficient by `a_0` (so `a_0 = 1 > 0`).
/// All roots have negative real parts if and only if every `Δ_k > 0`. Each minor is an
/// LU determinant (partial pivoting), in the units of the coefficients: no scaling.
///
/// ```
/// use kane_core::analysis::hurwitz_determinants;
/// // s^3 + 2 s^2 + 3 s + 4: Δ1 = 2, Δ2 = 2*3 - 4 = 2, Δ3 = 4 Δ2 = 8.
/// let d = hurwitz_determinants(&[1.0, 2.0, 3.0, 4.0]).unwrap();
/// assert!((d[0] - 2.0).abs() < 1e-12 && (d[1] - 2.0).abs() < 1e-12 && (d[2] - 8.0).abs() < 1e-12);
/// ```
pub fn hurwitz_determinants(coeffs: &[f64]) -> Result<Vec<f64>> {
    let b = monic(coeffs)?;
    let d = minors(&b);
    if let Some(k) = d.iter().position(|x| !x.is_finite()) {
        return Err(AnalysisError::NotFinite {
            what: format!("Hurwitz determinant {} overflows", k + 1),
        });
    }
    Ok(d)
}

/// A polynomial moved to the variable `z = (s - σ) / ρ`.
struct Shifted {
    /// Monic coefficients of `p(ρ z + σ) / ρ^n`, descending.
    q: Vec<f64>,
    /// The power-of-two scale `ρ`.
    rho: f64,
}

impl Shifted {
    fn stable(&self) -> bool {
        routh_positive(&self.q)
    }
}

/// Whether the first column of the Routh array of `q` (descending, `q[0] > 0`) is
/// positive, which holds exactly when every Hurwitz determinant is (the first column is
/// `Δ_1, Δ_2/Δ_1, Δ_3/Δ_2, ...`). The rows are Routh's rule, the Euclidean algorithm on
/// the even and odd parts of `q`, stopping at the first non-positive pivot, so only
/// positive numbers are divided by.
fn routh_positive(q: &[f64]) -> bool {
    let n = q.len() - 1;
    let mut prev: Vec<f64> = q.iter().step_by(2).copied().collect();
    let mut cur: Vec<f64> = q.iter().skip(1).step_by(2).copied().collect();
    for _ in 1..=n {
        let Some(&pivot) = cur.first() else {
            return false;
        };
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        let ratio = prev[0] / pivot;
        let next: Vec<f64> = (0..prev.len().saturating_sub(1))
            .map(|j| prev[j + 1] - ratio * cur.get(j + 1).copied().unwrap_or(0.0))
            .collect();
        prev = cur;
        cur = next;
    }
    true
}

/// `p(ρ z + σ) / ρ^n` for a power of two `ρ` near the root bound `max |a_k|^(1/k)` of
/// the monic `p` (and near `|σ|`), so that the roots are of order one and the Routh
/// array neither overflows nor underflows: scaling by `ρ` is exact.
fn shift(coeffs: &[f64], sigma: f64) -> Result<Shifted> {
    check::finite_scalar(sigma, "stability threshold")?;
    let b = monic(coeffs)?;
    let n = b.len() - 1;
    let bound = b
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| c.abs().powf(1.0 / k as f64))
        .fold(sigma.abs(), f64::max);
    let rho = check::pow2_near(bound);
    let mut power = 1.0;
    let mut q: Vec<f64> = b
        .iter()
        .map(|c| {
            let x = c / power;
            power *= rho;
            x
        })
        .collect();
    // Taylor shift z -> z + σ/ρ by repeated synthetic division.
    let tau = sigma / rho;
    if tau != 0.0 {
        for i in 0..n {
            for j in 1..=n - i {
                q[j] += tau * q[j - 1];
            }
        }
    }
    if q.iter().any(|c| !c.is_finite()) {
        return Err(AnalysisError::NotFinite {
            what: "scaled, shifted polynomial coefficients overflow".into(),
        });
    }
    Ok(Shifted { q, rho })
}

/// Whether every root of `a_0 s^n + ... + a_n` (`coeffs` descending) has real part
/// below `tol` (an absolute threshold in the units of `s`; `0` is the classical strict
/// test), by the Routh–Hurwitz criterion.
///
/// The polynomial is moved to `z = (s - tol) / ρ` (an exact power-of-two scale `ρ`
/// that makes the roots of order one, and a Taylor shift), and stability is *strict*
/// Hurwitz stability of the result: every Hurwitz determinant positive, decided by the
/// signs of the first column of the Routh array (`Δ_1, Δ_2/Δ_1, ...`). Routh's rows
/// are computed from the coefficients directly and keep the sign right next to many
/// marginal pairs, where the determinants shrink like `tol^pairs` and LU determinants
/// of the Hurwitz matrix lose it (seen with six marginal pairs at `n = 16`). Unlike testing
/// `Δ_k ≥ -tol` on the unshifted polynomial, this is a correct criterion: a marginally
/// stable polynomial such as `s^4 + 1` (all `Δ_k = 0`, roots `±0.7 ± 0.7i`) is not
/// mistaken for a stable one, while `s^2 + ω^2` is stable for any `tol > 0`. With
/// `tol = σ` it is the same verdict as "largest real part `< σ`" of the eigenvalue route.
/// A polynomial of degree 0 has no roots and is stable.
///
/// ```
/// use kane_core::analysis::routh_stable;
/// assert!(routh_stable(&[1.0, 0.0, 4.0], 1e-9).unwrap()); // s^2 + 4: marginal
/// assert!(!routh_stable(&[1.0, 0.0, 4.0], 0.0).unwrap());
/// assert!(!routh_stable(&[1.0, 0.0, 0.0, 0.0, 1.0], 1e-9).unwrap()); // s^4 + 1
/// ```
pub fn routh_stable(coeffs: &[f64], tol: f64) -> Result<bool> {
    Ok(shift(coeffs, tol)?.stable())
}

/// The Routh–Hurwitz verdict at one speed: the threshold and the shifted polynomial.
fn shifted_at(a: &DMatrix<f64>, opts: &CriticalSpeedOptions) -> Result<(f64, Shifted)> {
    let sigma = opts.tolerance.threshold(spectral_scale(a)?);
    let p = characteristic_polynomial(a)?;
    Ok((sigma, shift(&p, sigma)?))
}

/// The frequency `ω` (rad/s) of the critical pair `σ ± iω` at a Hopf crossing: of the
/// roots of the shifted, scaled polynomial `q` (Aberth–Ehrlich iteration), the one
/// nearest the imaginary axis is the critical one, and `ω = ρ |Im z|`.
///
/// (The Routh-array formula `(ω/ρ)^2 = q_n Δ_{n-3} / Δ_{n-2}` is exact where
/// `Δ_{n-1} = 0` but ill-conditioned next to other marginal pairs: they make `Δ_{n-2}`
/// as small as the perturbation of the crossing; with two marginal pairs it was off by
/// more than ten percent across a bracket of relative width `1e-10`.)
fn hopf_frequency(s: &Shifted) -> Option<f64> {
    let z = roots(&s.q)?;
    let critical = z.iter().min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))?;
    Some(s.rho * critical.im.abs())
}

/// The speed in `[lo, hi]` at which `x' = A(v) x` changes stability, found from the
/// characteristic polynomial of `A(v) = state_at(v)` by the Routh–Hurwitz criterion,
/// without the eigenvalue solver: the counterpart of [`critical_speed`](super::critical_speed),
/// with the same options, grid, bisection and verdict.
///
/// The verdict at a speed is *unstable* unless every root has real part below the
/// threshold `σ` of `opts.tolerance` (relative to the
/// [`spectral_scale`](super::spectral_scale) of `A(v)`, as in the eigenvalue route),
/// that is, unless [`routh_stable`]`(p, σ)`. So a marginally stable, conservative system,
/// whose unshifted Hurwitz determinants are 0 up to rounding, is stable here too.
///
/// The [`Crossing`] reports the critical root on the threshold line, `σ + iω`, found
/// from the polynomial alone. The final bracket is bisected further, to adjacent floats,
/// so that the critical pair of the shifted polynomial `q(z) = p(ρ z + σ) / ρ^n` lies on
/// the imaginary axis to rounding, well apart from any marginal pair (which sits at
/// `Re z = -σ/ρ`). If the constant coefficient of `q` changes sign across that bracket,
/// a real root crosses and `ω = 0`. Otherwise it is a Hopf crossing: the roots of `q`
/// at the unstable end are computed by the Aberth–Ehrlich iteration (a polynomial root
/// finder, not the matrix eigenvalue solver), and `ω = ρ |Im z|` for the root nearest
/// the axis. If that
/// iteration fails, [`AnalysisError::NotConverged`] is returned.
///
/// [`AnalysisError::NoCrossing`] reports the eigenvalue margins at both ends for
/// diagnosis (the only use of the eigenvalue solver here; NaN if it fails).
pub fn critical_speed_routh<F>(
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
        let mut unstable = |v: f64| Ok(!shifted_at(&state_at(v)?, opts)?.1.stable());
        first_change(lo, hi, opts, &mut unstable)?
    };
    let Some(bracket) = bracket else {
        return Err(no_crossing(&mut state_at, lo, hi));
    };
    let speed = bracket.mid();
    let fine = {
        let mut unstable = |v: f64| Ok(!shifted_at(&state_at(v)?, opts)?.1.stable());
        refine(&bracket, &mut unstable)?
    };
    let constant = |s: &Shifted| s.q.last().copied().unwrap_or(1.0);
    let (_, stable) = shifted_at(&state_at(fine.stable_end())?, opts)?;
    let (sigma, unstable) = shifted_at(&state_at(fine.unstable_end())?, opts)?;
    let omega = if (constant(&stable) > 0.0) != (constant(&unstable) > 0.0) {
        0.0
    } else {
        hopf_frequency(&unstable).ok_or_else(|| AnalysisError::NotConverged {
            what: format!("roots of the characteristic polynomial at the critical speed {speed}"),
        })?
    };
    Ok(Crossing {
        speed,
        bracket: (bracket.lo, bracket.hi),
        direction: if bracket.unstable_lo {
            Direction::BecomesStable
        } else {
            Direction::BecomesUnstable
        },
        frequency_hz: omega / (2.0 * PI),
        eigenvalue: Complex::new(sigma, omega),
    })
}
