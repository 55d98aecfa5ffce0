//! The Routh–Hurwitz route: stability from the characteristic polynomial alone.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};

use super::critical::no_crossing;
use super::error::{AnalysisError, Result};
use super::kernel::{Routh, Work, routh, shift_monic};
use super::options::{CriticalSpeedOptions, Crossing, Direction};
use super::roots::roots;
use super::search::{Sample, first_change};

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
/// (`coeffs` in descending powers, as
/// [`characteristic_polynomial`](super::characteristic_polynomial) gives them): the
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
    let mut q = monic(coeffs)?;
    shift_monic(&mut q, tol)?;
    let mut rows = [vec![0.0; q.len()], vec![0.0; q.len()], vec![0.0; q.len()]];
    Ok(routh(&q, &mut rows, None).stable)
}

/// The Routh–Hurwitz verdict at one speed and its margin: the deciding Routh pivot
/// of the shifted polynomial `q` left in `work.q` (see [`Routh`]). `hint` is the index
/// of the failing pivot at the last unstable speed, so that near a crossing the same
/// pivot is the margin on both sides.
fn sample_by_routh(
    work: &mut Work,
    a: &DMatrix<f64>,
    opts: &CriticalSpeedOptions,
    hint: &mut Option<usize>,
) -> Result<(Sample, f64, f64)> {
    let scale = work.charpoly(a)?;
    let sigma = opts.tolerance.threshold(scale);
    let rho = work.shift(sigma)?;
    let r: Routh = work.routh(*hint);
    if !r.stable {
        *hint = Some(r.index);
    }
    let sample = Sample {
        unstable: !r.stable,
        margin: r.value,
        kind: hint.unwrap_or(0),
    };
    Ok((sample, sigma, rho))
}

/// The Routh route's evaluations, and what the report needs from the latest stable and
/// unstable speeds (usually the ends of the final bracket, which then need no
/// evaluation more).
#[derive(Default)]
struct Memo {
    work: Work,
    /// The failing pivot's index at the latest unstable speed.
    hint: Option<usize>,
    /// The latest stable speed and the constant coefficient of `q` there.
    stable: (f64, f64),
    /// The latest unstable speed, with `σ` and `ρ` there.
    unstable: (f64, f64, f64),
    /// `q` at the latest unstable speed.
    q_unstable: Vec<f64>,
}

impl Memo {
    fn evaluate(
        &mut self,
        a: &DMatrix<f64>,
        v: f64,
        opts: &CriticalSpeedOptions,
    ) -> Result<Sample> {
        let (sample, sigma, rho) = sample_by_routh(&mut self.work, a, opts, &mut self.hint)?;
        if sample.unstable {
            self.unstable = (v, sigma, rho);
            self.q_unstable.clone_from(&self.work.q);
        } else {
            self.stable = (v, self.work.q.last().copied().unwrap_or(1.0));
        }
        Ok(sample)
    }
}

/// The frequency `ω` (rad/s) of the critical pair `σ ± iω` at a Hopf crossing, from
/// the shifted, scaled polynomial `q(z) = p(ρ z + σ) / ρ^n` at the unstable end of the
/// final bracket: of its roots (Aberth–Ehrlich iteration), the one of largest real
/// part is the critical one (it has just reached `Re z = 0`; any marginal pair sits at
/// `Re z = -σ/ρ`, every other root to the left of the axis too, as at the stable end),
/// and `ω = ρ |Im z|`.
///
/// (The Routh-array formula `(ω/ρ)^2 = q_n Δ_{n-3} / Δ_{n-2}` is exact where
/// `Δ_{n-1} = 0` but ill-conditioned next to other marginal pairs: they make `Δ_{n-2}`
/// as small as the perturbation of the crossing; with two marginal pairs it was off by
/// more than ten percent across a bracket of relative width `1e-10`.)
fn hopf_frequency(q: &[f64], rho: f64) -> Option<f64> {
    let z = roots(q)?;
    let critical = z.iter().max_by(|a, b| a.re.total_cmp(&b.re))?;
    Some(rho * critical.im.abs())
}

/// The speed in `[lo, hi]` at which `x' = A(v) x` changes stability, found from the
/// characteristic polynomial of `A(v) = state_at(v)` by the Routh–Hurwitz criterion,
/// without the eigenvalue solver: the counterpart of [`critical_speed`](super::critical_speed),
/// with the same options, scan, root finder and verdict.
///
/// The verdict at a speed is *unstable* unless every root has real part below the
/// threshold `σ` of `opts.tolerance` (relative to the
/// [`spectral_scale`](super::spectral_scale) of `A(v)`, as in the eigenvalue route),
/// that is, unless [`routh_stable`]`(p, σ)`. So a marginally stable, conservative system,
/// whose unshifted Hurwitz determinants are 0 up to rounding, is stable here too.
///
/// The continuous margin that the scan and the root finder work on is a pivot of the
/// Routh array of the shifted polynomial `q(z) = p(ρ z + σ) / ρ^n` (the first column,
/// `Δ_1, Δ_2/Δ_1, ..., Δ_n/Δ_{n-1} = q_n`), its sign taken from the verdict: where
/// the verdict is unstable, the first non-positive pivot; where stable, the pivot
/// that failed at the latest unstable speed (before any, the smallest). At a Hopf
/// crossing that is `Δ_{n-1}/Δ_{n-2}`, at a real root crossing `q_n`: both pass
/// through zero smoothly, so the root finder converges as fast as on the eigenvalue
/// route's margin.
///
/// The [`Crossing`] reports the critical root on the threshold line, `σ + iω`, found
/// from the polynomial alone. If the constant coefficient of `q` differs in sign at the
/// two ends of the final bracket, a real root crosses and `ω = 0`. Otherwise it is a
/// Hopf crossing: the roots of `q` at the unstable end are computed by the
/// Aberth–Ehrlich iteration (a polynomial root finder, not the matrix eigenvalue
/// solver), and `ω = ρ |Im z|` for the root of largest real part, the crossing one (a
/// marginal pair sits at `Re z = -σ/ρ`, well to its left). If that iteration fails,
/// [`AnalysisError::NotConverged`] is returned.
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
    let mut memo = Memo::default();
    let bracket = first_change(lo, hi, opts, &mut |v| memo.evaluate(&state_at(v)?, v, opts))?;
    let Some(bracket) = bracket else {
        return Err(no_crossing(&mut state_at, lo, hi));
    };
    let speed = bracket.mid();
    for end in [bracket.stable_end(), bracket.unstable_end()] {
        if memo.stable.0 != end && memo.unstable.0 != end {
            memo.evaluate(&state_at(end)?, end, opts)?;
        }
    }
    let (_, sigma, rho) = memo.unstable;
    let constant = memo.q_unstable.last().copied().unwrap_or(1.0);
    let omega = if (memo.stable.1 > 0.0) != (constant > 0.0) {
        0.0
    } else {
        hopf_frequency(&memo.q_unstable, rho).ok_or_else(|| AnalysisError::NotConverged {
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
