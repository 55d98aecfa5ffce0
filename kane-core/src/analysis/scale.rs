//! Balancing and the spectral scale that relative tolerances refer to.

use nalgebra::DMatrix;

use super::check;
use super::error::Result;

/// Sweeps of the balancing iteration at most (it usually stops after two or three).
const MAX_SWEEPS: usize = 64;

/// A diagonal similarity `D^-1 A D` by powers of two (exact, eigenvalues unchanged)
/// that makes each row and column comparable in size (Parlett and Reinsch's balancing,
/// as in LAPACK's `dgebal` without the permutation step). Badly scaled models, with
/// stiffnesses of `1e7` next to lengths of `1e-2`, get eigenvalues and characteristic
/// coefficients of much better accuracy from the balanced matrix.
pub(crate) fn balance(a: &DMatrix<f64>) -> DMatrix<f64> {
    let mut b = a.clone();
    if balance_in_place(b.as_mut_slice(), a.nrows()) {
        b
    } else {
        a.clone()
    }
}

/// [`balance`] of the `n x n` column-major matrix `b`, in place. `false` (and `b`
/// unusable) if an entry overflowed, in which case the caller uses the unbalanced
/// matrix.
pub(crate) fn balance_in_place(b: &mut [f64], n: usize) -> bool {
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += b[j + i * n].abs();
                    r += b[i + j * n].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let s = c + r;
            let mut f = 1.0_f64;
            let mut cs = c;
            let mut rs = r;
            while cs < rs / 2.0 && f < 1e150 {
                f *= 2.0;
                cs *= 2.0;
                rs /= 2.0;
            }
            while cs > rs * 2.0 && f > 1e-150 {
                f /= 2.0;
                cs /= 2.0;
                rs *= 2.0;
            }
            if cs + rs < 0.95 * s {
                changed = true;
                // Column i times f, row i divided by f.
                for k in 0..n {
                    b[k + i * n] *= f;
                    b[i + k * n] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    b.iter().all(|x| x.is_finite())
}

/// The spectral scale of a square matrix `A`: the Frobenius norm of its balanced form
/// `D^-1 A D` (see the [module docs](crate::analysis)). It bounds every eigenvalue
/// modulus and is the size of the rounding noise (times machine epsilon) of the
/// computed eigenvalues, so a [`Tolerance::Relative`](super::Tolerance::Relative)
/// threshold is a multiple of it.
pub fn spectral_scale(a: &DMatrix<f64>) -> Result<f64> {
    check::square(a, "matrix")?;
    check::finite(a, "matrix")?;
    Ok(check::frobenius(&balance(a)))
}
