//! The characteristic polynomial, without the eigenvalue solver.

use nalgebra::DMatrix;

use super::check;
use super::error::{AnalysisError, Result};
use super::scale::balance;

/// The coefficients of `det(s I - H)` of an upper Hessenberg matrix, ascending
/// (`c[k]` multiplies `s^k`), by La Budde's recurrence on the leading principal
/// submatrices `H_i`:
///
/// ```text
/// p_0 = 1
/// p_i(s) = (s - h_ii) p_{i-1}(s) - Σ_{m=1}^{i-1} h_{i-m,i} β_i β_{i-1} ⋯ β_{i-m+1} p_{i-m-1}(s)
/// ```
///
/// with `β_j = h_{j,j-1}` the subdiagonal (1-based indices). No divisions: zero
/// subdiagonal entries need no special case.
fn la_budde(h: &DMatrix<f64>) -> Vec<f64> {
    let n = h.nrows();
    // p[i] has i + 1 ascending coefficients.
    let mut p: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
    p.push(vec![1.0]);
    for i in 1..=n {
        let r = i - 1; // 0-based row and column of the new diagonal entry
        let prev = &p[i - 1];
        let mut next = vec![0.0; i + 1];
        for (k, c) in prev.iter().enumerate() {
            next[k + 1] += c;
            next[k] -= h[(r, r)] * c;
        }
        let mut beta = 1.0;
        for m in 1..i {
            // β_i β_{i-1} ⋯ β_{i-m+1}, 1-based: β_j = h[(j-1, j-2)] 0-based.
            beta *= h[(i - m, i - m - 1)];
            let coef = h[(i - m - 1, r)] * beta;
            if coef != 0.0 {
                for (k, c) in p[i - m - 1].iter().enumerate() {
                    next[k] -= coef * c;
                }
            }
        }
        p.push(next);
    }
    p.pop().unwrap_or_else(|| vec![1.0])
}

/// The characteristic polynomial `det(s I - A)` of a square matrix, as coefficients in
/// descending powers: `[1, a_1, ..., a_n]` for `s^n + a_1 s^{n-1} + ... + a_n`.
///
/// Computed independently of the eigenvalue solver: `A` is balanced (a diagonal
/// similarity by powers of two), scaled by a power of two `ρ` near its Frobenius norm,
/// reduced to upper Hessenberg form `H` by Householder reflections (nalgebra's
/// `Hessenberg`, backward stable), and `det(s I - H)` is expanded by La Budde's
/// recurrence (O(n^3), no divisions); the coefficients are scaled back by `ρ^k`, exactly.
/// Each coefficient `a_k` then has an error of a modest multiple of `ε · e_k`, where
/// `e_k` is the `k`-th elementary symmetric function of the eigenvalue moduli (the
/// coefficient of `∏ (s + |λ_i|)`), which is fine for `n` up to a few tens unless the
/// eigenvalues spread over many orders of magnitude. (Faddeev–LeVerrier, the textbook
/// alternative, loses accuracy exponentially with `n`.)
///
/// ```
/// use kane_core::analysis::{DMatrix, characteristic_polynomial};
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -6.0, -5.0]);
/// let p = characteristic_polynomial(&a).unwrap(); // s^2 + 5 s + 6
/// assert!((p[1] - 5.0).abs() < 1e-12 && (p[2] - 6.0).abs() < 1e-12);
/// ```
pub fn characteristic_polynomial(a: &DMatrix<f64>) -> Result<Vec<f64>> {
    let n = check::square(a, "state matrix")?;
    check::finite(a, "state matrix")?;
    let b = balance(a);
    let rho = check::pow2_near(check::frobenius(&b));
    let scaled = b / rho;
    let h = if n > 1 {
        scaled.hessenberg().unpack_h()
    } else {
        scaled
    };
    let ascending = la_budde(&h);
    let mut out = Vec::with_capacity(n + 1);
    let mut power = 1.0;
    for c in ascending.iter().rev() {
        out.push(c * power);
        power *= rho;
    }
    if let Some(k) = out.iter().position(|c| !c.is_finite()) {
        return Err(AnalysisError::NotFinite {
            what: format!(
                "coefficient of s^{} of the characteristic polynomial overflows",
                n - k
            ),
        });
    }
    Ok(out)
}
