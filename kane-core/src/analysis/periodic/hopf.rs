//! The Hopf point of an equilibrium: where a complex pair of the Jacobian's
//! eigenvalues crosses the imaginary axis as the parameter varies, and the orbit
//! guess it gives.

use super::{Flow, OrbitError, OrbitSpec};
use crate::analysis::{Complex, eigenvalues, mode_shape, spectral_scale};
use nalgebra::{DMatrix, DVector};

/// A Hopf point.
#[derive(Clone, Debug, PartialEq)]
pub struct Hopf {
    /// The parameter.
    pub p: f64,
    /// The crossing pair's frequency `ω` (rad/s) there.
    pub omega: f64,
    /// Its eigenvector (for `+iω`).
    pub eigenvector: DVector<Complex<f64>>,
    /// True when the pair crosses into the right half-plane as `p` grows.
    pub destabilising: bool,
}

/// The largest real part over the complex pairs (roots with `|Im| > 1e-9` of the
/// spectral scale): real roots (the zero roots of conserved quantities and cyclic
/// coordinates among them) do not make a Hopf point.
fn margin(
    flow: &mut impl Flow,
    p: f64,
    x: &DVector<f64>,
) -> Result<(f64, Complex<f64>, DMatrix<f64>), OrbitError> {
    let j = flow
        .jacobian(p, 0.0, x)
        .map_err(|e| OrbitError::Eigen { what: e })?;
    let scale = spectral_scale(&j).map_err(|e| OrbitError::Eigen {
        what: e.to_string(),
    })?;
    let ev = eigenvalues(&j).map_err(|e| OrbitError::Eigen {
        what: e.to_string(),
    })?;
    let best = ev
        .iter()
        .filter(|e| e.im > 1e-9 * scale.max(1e-300))
        .copied()
        .max_by(|a, b| a.re.total_cmp(&b.re));
    match best {
        Some(e) => Ok((e.re, e, j)),
        None => Ok((f64::NEG_INFINITY, Complex::new(f64::NEG_INFINITY, 0.0), j)),
    }
}

/// The first Hopf point of the equilibrium `spec.base` in `[lo, hi]`: the margin of
/// the complex pairs scanned at `samples` speeds from `lo` up, the first change of
/// sign narrowed by bisection to `1e-12` relative.
///
/// # Errors
/// [`OrbitError::NoHopf`] when no complex pair crosses in the range; an eigenvalue
/// failure.
pub fn hopf_point(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    lo: f64,
    hi: f64,
    samples: usize,
) -> Result<Hopf, OrbitError> {
    spec.check()?;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(OrbitError::BadSpec {
            what: format!("the range [{lo}, {hi}] is empty or not finite"),
        });
    }
    let x = spec.base.clone();
    let n = samples.max(2);
    let mut prev = (lo, margin(flow, lo, &x)?.0);
    for k in 1..n {
        let p = lo + (hi - lo) * k as f64 / (n - 1) as f64;
        let m = margin(flow, p, &x)?.0;
        if (prev.1 < 0.0) != (m < 0.0) && prev.1.is_finite() && m.is_finite() {
            let (mut a, mut b) = (prev.0, p);
            let sa = prev.1 < 0.0;
            for _ in 0..200 {
                if (b - a) <= 1e-12 * b.abs().max(1.0) {
                    break;
                }
                let c = 0.5 * (a + b);
                if (margin(flow, c, &x)?.0 < 0.0) == sa {
                    a = c;
                } else {
                    b = c;
                }
            }
            let pc = 0.5 * (a + b);
            let (_, e, j) = margin(flow, pc, &x)?;
            let v = mode_shape(&j, Complex::new(0.0, e.im)).or_else(|_| mode_shape(&j, e));
            let v = v.map_err(|e| OrbitError::Eigen {
                what: e.to_string(),
            })?;
            return Ok(Hopf {
                p: pc,
                omega: e.im,
                eigenvector: v,
                destabilising: sa,
            });
        }
        prev = (p, m);
    }
    Err(OrbitError::NoHopf { lo, hi })
}

impl Hopf {
    /// The small orbit the linearisation predicts: `base + eps Re(v e^{i θ})`, with
    /// the phase `θ` that puts it on the section and the scale that makes component
    /// `amplitude` equal to `eps` there; and the period `2 π / ω`.
    ///
    /// # Errors
    /// [`OrbitError::BadSpec`] when the component does not move in the mode.
    pub fn guess(
        &self,
        spec: &OrbitSpec,
        amplitude: usize,
        eps: f64,
    ) -> Result<(DVector<f64>, f64), OrbitError> {
        let v = &self.eigenvector;
        let n = spec.base.len();
        if v.len() != n || amplitude >= n {
            return Err(OrbitError::BadSpec {
                what: format!(
                    "component {amplitude} of an eigenvector of size {}",
                    v.len()
                ),
            });
        }
        let vs = v[spec.section];
        let theta = std::f64::consts::FRAC_PI_2 - vs.arg();
        let rot = Complex::from_polar(1.0, theta);
        let w: Vec<f64> = v.iter().map(|c| (c * rot).re).collect();
        let a = w[amplitude];
        if a.abs() < 1e-12 * w.iter().fold(0.0_f64, |m, x| m.max(x.abs())) {
            return Err(OrbitError::BadSpec {
                what: format!(
                    "component {amplitude} does not move in the critical mode at the section"
                ),
            });
        }
        let mut x = spec.base.clone();
        for i in 0..n {
            x[i] += eps * w[i] / a;
        }
        x[spec.section] = spec.base[spec.section];
        Ok((x, std::f64::consts::TAU / self.omega))
    }
}
