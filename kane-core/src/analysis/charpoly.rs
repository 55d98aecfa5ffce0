//! The characteristic polynomial, without the eigenvalue solver.

use nalgebra::DMatrix;

use super::error::Result;
use super::kernel::Work;

/// The characteristic polynomial `det(s I - A)` of a square matrix, as coefficients in
/// descending powers: `[1, a_1, ..., a_n]` for `s^n + a_1 s^{n-1} + ... + a_n`.
///
/// Computed independently of the eigenvalue solver: `A` is balanced (a diagonal
/// similarity by powers of two), scaled by a power of two `ρ` near its Frobenius norm,
/// reduced to upper Hessenberg form `H` by Householder reflections (backward stable),
/// and `det(s I - H)` is expanded by La Budde's recurrence (O(n^3), no divisions); the
/// coefficients are scaled back by `ρ^k`, exactly. The work is done in reused buffers
/// (the critical-speed search evaluates it without allocating).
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
    let mut work = Work::new();
    work.charpoly(a)?;
    Ok(work.q)
}
