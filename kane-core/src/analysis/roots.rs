//! Roots of a real polynomial by the Aberth–Ehrlich iteration (no matrix eigensolver).

use std::f64::consts::PI;

use nalgebra::Complex;

/// Sweeps of the iteration at most.
const MAX_SWEEPS: usize = 500;

/// `p(z)` and `p'(z)` by Horner's rule, `p` descending, with the running error bound
/// of the evaluation: `|computed p(z) - p(z)| <= eps * bound` (Higham, ch. 5).
fn eval(p: &[f64], z: Complex<f64>) -> (Complex<f64>, Complex<f64>, f64) {
    let mut v = Complex::new(0.0, 0.0);
    let mut d = Complex::new(0.0, 0.0);
    let r = z.norm();
    let mut bound = 0.0;
    for c in p {
        d = d * z + v;
        v = v * z + c;
        bound = bound * r + v.norm();
    }
    (v, d, bound)
}

fn finite(z: Complex<f64>) -> bool {
    z.re.is_finite() && z.im.is_finite()
}

/// All `n` roots of the monic real polynomial `p` (descending, `p[0] = 1`, degree `n`),
/// whose roots are of order one (the caller scales the variable). Simultaneous
/// Newton corrections with Aberth's repulsion term, from points on a circle; cubic
/// convergence to simple roots, linear to clusters. Each root stops when its residual is
/// at the rounding level of its Horner evaluation or its step is below `4 eps`
/// relative (without the residual test, roots of very different sizes stalled at
/// rounding level for all 500 sweeps: 470 us on the bogie's degree-12 polynomial).
/// `None` if the sweeps run out or the iteration breaks down.
pub(crate) fn roots(p: &[f64]) -> Option<Vec<Complex<f64>>> {
    let n = p.len().checked_sub(1)?;
    // Start on a circle of the Cauchy-type radius, rotated off the real axis.
    let radius = p
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| c.abs().powf(1.0 / k as f64))
        .fold(0.0, f64::max)
        .max(1e-3);
    let mut z: Vec<Complex<f64>> = (0..n)
        .map(|k| Complex::from_polar(radius, 2.0 * PI * (k as f64 + 0.25) / n as f64 + 0.4))
        .collect();
    // A root is done when its residual is at the rounding level of its evaluation (a
    // backward-stable root: moving it cannot be told from noise) or its step is.
    let mut done = vec![false; n];
    for _ in 0..MAX_SWEEPS {
        let mut biggest = 0.0_f64;
        for k in 0..n {
            if done[k] {
                continue;
            }
            let (v, d, bound) = eval(p, z[k]);
            if v.norm() <= 8.0 * f64::EPSILON * bound {
                done[k] = true;
                continue;
            }
            let w = v / d;
            let mut s = Complex::new(0.0, 0.0);
            for j in 0..n {
                if j != k {
                    s += (z[k] - z[j]).inv();
                }
            }
            let step = w / (Complex::new(1.0, 0.0) - w * s);
            let step = if finite(step) {
                step
            } else if finite(w) {
                w
            } else {
                // p'(z) = 0 or coincident points: a small deterministic nudge.
                Complex::new(1e-8 * radius, 1e-8 * radius * (k + 1) as f64)
            };
            z[k] -= step;
            let relative = step.norm() / z[k].norm().max(radius * 1e-3);
            if relative <= 4.0 * f64::EPSILON {
                done[k] = true;
            }
            biggest = biggest.max(relative);
        }
        if !z.iter().all(|x| finite(*x)) {
            return None;
        }
        if done.iter().all(|d| *d) || biggest <= 4.0 * f64::EPSILON {
            return Some(z);
        }
    }
    // Clusters converge linearly and may stall at rounding level: accept small residuals.
    let scale: f64 = p.iter().map(|c| c.abs()).sum::<f64>() * radius.max(1.0).powi(n as i32);
    z.iter()
        .all(|x| eval(p, *x).0.norm() <= 1e-8 * scale)
        .then_some(z)
}
