//! Mode shapes by inverse iteration.

use nalgebra::{Complex, DMatrix, DVector};

use super::check;
use super::error::{AnalysisError, Result};
use super::scale::balance;

/// Inverse-iteration steps at most.
const MAX_STEPS: usize = 8;
/// Offset of the shift from the eigenvalue, relative to the spectral scale.
const SHIFT: f64 = 1e-10;
/// Accepted residual `|A x - λ x|∞ / |x|∞`, relative to `|A|∞ + |λ|`.
const RESIDUAL: f64 = 1e-6;

/// `x` divided by its (first) largest-magnitude component, which becomes exactly `1`.
fn normalise(x: &mut DVector<Complex<f64>>) -> bool {
    let mut best = 0;
    let mut big = 0.0;
    for (i, z) in x.iter().enumerate() {
        if z.norm() > big {
            big = z.norm();
            best = i;
        }
    }
    if !(big > 0.0 && big.is_finite()) {
        return false;
    }
    let pivot = x[best];
    for z in x.iter_mut() {
        *z /= pivot;
    }
    x[best] = Complex::new(1.0, 0.0);
    x.iter().all(|z| z.re.is_finite() && z.im.is_finite())
}

/// The right eigenvector (mode shape) of `A` for `eigenvalue`, by inverse iteration
/// with a complex LU of `A - (λ + δ) I`, `δ = 1e-10 ·` [`spectral_scale`](super::spectral_scale)
/// (the small offset keeps the factorisation regular; it costs nothing in accuracy since
/// one step gains a factor `δ / gap` towards the eigenvector).
///
/// Normalised so that its largest-magnitude component is exactly `1 + 0i` (the first one
/// among equals): a deterministic phase. For a state `x = (q, q')` the velocity half is
/// `λ` times the displacement half. `eigenvalue` should come from [`eigenvalues`](super::eigenvalues);
/// a value that is not an eigenvalue (residual above `1e-6 (|A|∞ + |λ|)`) gives
/// [`AnalysisError::NotConverged`]. For a repeated eigenvalue the result is one vector
/// of its eigenspace.
pub fn mode_shape(a: &DMatrix<f64>, eigenvalue: Complex<f64>) -> Result<DVector<Complex<f64>>> {
    let n = check::square(a, "state matrix")?;
    check::finite(a, "state matrix")?;
    check::finite_scalar(eigenvalue.re, "real part of the eigenvalue")?;
    check::finite_scalar(eigenvalue.im, "imaginary part of the eigenvalue")?;
    // Eigenvectors do not change under scaling: work with A / ρ and λ / ρ, ρ an exact
    // power of two near the spectral scale, so that huge entries cannot overflow.
    let spectral = check::frobenius(&balance(a));
    let rho = check::pow2_near(spectral.max(eigenvalue.norm()));
    let lambda = eigenvalue / rho;
    let ac: DMatrix<Complex<f64>> = a.map(|x| Complex::new(x / rho, 0.0));
    let norm_inf = (0..n)
        .map(|i| ac.row(i).iter().map(|z| z.norm()).sum::<f64>())
        .fold(0.0, f64::max);
    let scale = spectral / rho;
    let tolerance = RESIDUAL * (norm_inf + lambda.norm());
    let residual = |x: &DVector<Complex<f64>>| -> f64 {
        let r = &ac * x - x * lambda;
        r.iter().fold(0.0_f64, |m, z| m.max(z.norm()))
    };

    let mut offset = if scale > 0.0 { SHIFT * scale } else { SHIFT };
    let mut best: Option<(f64, DVector<Complex<f64>>)> = None;
    for _ in 0..3 {
        let shift = lambda + Complex::new(offset, 0.0);
        let mut shifted = ac.clone();
        for i in 0..n {
            shifted[(i, i)] -= shift;
        }
        let lu = shifted.lu();
        // A generic deterministic start, with a component along every eigenvector.
        let mut x = DVector::from_fn(n, |i, _| {
            Complex::new(1.0 + 0.5 / (i + 1) as f64, 0.25 * (i % 3) as f64)
        });
        let mut ok = normalise(&mut x);
        for _ in 0..MAX_STEPS {
            if !ok {
                break;
            }
            let Some(mut y) = lu.solve(&x) else {
                ok = false;
                break;
            };
            ok = normalise(&mut y);
            let change = (&y - &x).iter().fold(0.0_f64, |m, z| m.max(z.norm()));
            x = y;
            if ok && change <= 1e-13 {
                break;
            }
        }
        if ok {
            let r = residual(&x);
            if r <= tolerance {
                return Ok(x);
            }
            if best.as_ref().is_none_or(|(b, _)| r < *b) {
                best = Some((r, x));
            }
        }
        offset *= 1e3;
    }
    let what = match best {
        Some((r, _)) => format!(
            "inverse iteration for the mode shape of {eigenvalue}: residual {:e} above \
             {:e} (is it an eigenvalue of the matrix?)",
            r * rho,
            tolerance * rho
        ),
        None => format!("inverse iteration for the mode shape of {eigenvalue} broke down"),
    };
    Err(AnalysisError::NotConverged { what })
}
