//! Allocation-free kernels of one stability evaluation: balancing, Hessenberg
//! reduction, eigenvalues of a Hessenberg matrix (Francis double-shift QR), the
//! characteristic polynomial (La Budde), its shift and scale, and the Routh pivots.
//!
//! A [`Work`] owns every buffer; after the first matrix of a size, evaluating another
//! one of the same size allocates nothing. The critical-speed searches evaluate their
//! stability margin with one [`Work`], and [`characteristic_polynomial`] and
//! [`routh_stable`] are thin wrappers over the same code.
//!
//! [`characteristic_polynomial`]: super::characteristic_polynomial
//! [`routh_stable`]: super::routh_stable

use nalgebra::{Complex, DMatrix};

use super::check;
use super::error::{AnalysisError, Result};
use super::modes;
use super::scale::balance_in_place;

/// QR iterations per eigenvalue before the Hessenberg QR gives up (and the caller falls
/// back to nalgebra's Schur decomposition, which retries on a reflected matrix).
const ITERATIONS_PER_ROOT: usize = 40;

/// Reusable buffers for one matrix size.
#[derive(Default)]
pub(crate) struct Work {
    /// Size of the loaded matrix.
    n: usize,
    /// The working matrix, column-major: balanced, then scaled, then Hessenberg.
    h: Vec<f64>,
    /// A Householder vector.
    v: Vec<f64>,
    /// Another vector.
    w: Vec<f64>,
    /// La Budde's polynomials `p_0 .. p_n`, ascending, `p_i` at offset `i (i + 1) / 2`.
    lb: Vec<f64>,
    /// The characteristic polynomial, descending; shifted and scaled by [`Work::shift`].
    pub q: Vec<f64>,
    /// Rows of the Routh array.
    rows: [Vec<f64>; 3],
}

/// The first column of the Routh array of a polynomial, summarised.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Routh {
    /// Every pivot positive (strict Hurwitz stability).
    pub stable: bool,
    /// The pivot that decides: when unstable, the first non-positive one (or a
    /// non-finite one); when stable, pivot `hint` if given and in range, else the
    /// smallest. Near a crossing it passes through zero continuously.
    pub value: f64,
    /// 1-based index of the first non-positive pivot (`0` when stable).
    pub index: usize,
}

thread_local! {
    /// A workspace handed back by [`Work::give`], for the thread's next [`Work::take`].
    static SPARE: std::cell::RefCell<Option<Work>> = const { std::cell::RefCell::new(None) };
}

impl Work {
    /// An empty workspace; buffers grow on first use.
    pub fn new() -> Work {
        Work::default()
    }

    /// The workspace the thread's last caller handed back ([`Work::give`]), with its
    /// buffers, else a new one: calls that each need a workspace allocate it once
    /// per thread instead of once per call.
    pub fn take() -> Work {
        super::spare::take(&SPARE)
    }

    /// Hands the workspace back for the thread's next [`Work::take`].
    pub fn give(self) {
        super::spare::give(&SPARE, self);
    }

    /// Checks that `a` is a non-empty, square, finite matrix (`what` names it in
    /// errors), copies it in and balances it. Returns the spectral scale, the Frobenius
    /// norm of the balanced matrix.
    pub fn load(&mut self, a: &DMatrix<f64>, what: &str) -> Result<f64> {
        let n = check::square(a, what)?;
        check::finite(a, what)?;
        if self.n != n || self.h.len() != n * n {
            self.n = n;
            self.h = vec![0.0; n * n];
            self.v = vec![0.0; n];
            self.w = vec![0.0; n];
            self.lb = vec![0.0; (n + 1) * (n + 2) / 2];
            self.q = vec![0.0; n + 1];
            self.rows = [vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1]];
        }
        self.h.copy_from_slice(a.as_slice());
        if !balance_in_place(&mut self.h, n) {
            self.h.copy_from_slice(a.as_slice());
        }
        Ok(check::frobenius_of(&self.h))
    }

    /// The loaded matrix, balanced (column-major): [`Work::load`]'s result, exactly
    /// similar to its input (balancing scales by powers of two).
    pub fn balanced(&self) -> &[f64] {
        &self.h
    }

    /// Divides the loaded matrix by the power of two `ρ` nearest `scale` (exact) and
    /// reduces it to upper Hessenberg form. Returns `ρ`.
    fn reduce(&mut self, scale: f64) -> f64 {
        let rho = check::pow2_near(scale);
        for x in &mut self.h {
            *x /= rho;
        }
        hessenberg(&mut self.h, &mut self.v, &mut self.w, self.n);
        rho
    }

    /// The eigenvalue of largest real part of `a` (of a pair, the one with `Im ≥ 0`;
    /// of equal real parts, the largest imaginary part) and the spectral scale, by the
    /// Hessenberg QR iteration here, or by [`modes::leading_eigenvalue`] if it does
    /// not converge.
    pub fn leading_eigenvalue(&mut self, a: &DMatrix<f64>) -> Result<(Complex<f64>, f64)> {
        let scale = self.load(a, "state matrix")?;
        if scale == 0.0 {
            return Ok((Complex::new(0.0, 0.0), 0.0));
        }
        let rho = self.reduce(scale);
        match hqr_leading(&mut self.h, self.n) {
            Some(z) if z.re.is_finite() && z.im.is_finite() => Ok((z * rho, scale)),
            _ => Ok((modes::leading_eigenvalue(a)?, scale)),
        }
    }

    /// Every eigenvalue of `a` into `out` (cleared first; a complex pair as both
    /// members), in no particular order, and the spectral scale: by the Hessenberg QR
    /// iteration here, or by [`modes::eigenvalues`] if it does not converge.
    pub fn eigenvalues(&mut self, a: &DMatrix<f64>, out: &mut Vec<Complex<f64>>) -> Result<f64> {
        let scale = self.load(a, "state matrix")?;
        out.clear();
        if scale == 0.0 {
            out.resize(self.n, Complex::new(0.0, 0.0));
            return Ok(0.0);
        }
        let rho = self.reduce(scale);
        let converged = hqr(&mut self.h, self.n, &mut |z: Complex<f64>| {
            out.push(z * rho);
            if z.im != 0.0 {
                out.push(z.conj() * rho);
            }
        });
        if !converged
            || out.len() != self.n
            || out.iter().any(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            *out = modes::eigenvalues(a)?;
        }
        Ok(scale)
    }

    /// The characteristic polynomial of `a` into [`Work::q`] (descending, monic), as
    /// [`characteristic_polynomial`](super::characteristic_polynomial) documents.
    /// Returns the spectral scale.
    pub fn charpoly(&mut self, a: &DMatrix<f64>) -> Result<f64> {
        let scale = self.load(a, "state matrix")?;
        let n = self.n;
        let rho = self.reduce(scale);
        la_budde(&self.h, n, &mut self.lb);
        let asc = &self.lb[n * (n + 1) / 2..];
        let mut power = 1.0;
        for (k, c) in asc.iter().rev().enumerate() {
            self.q[k] = c * power;
            power *= rho;
        }
        if let Some(k) = self.q.iter().position(|c| !c.is_finite()) {
            return Err(AnalysisError::NotFinite {
                what: format!(
                    "coefficient of s^{} of the characteristic polynomial overflows",
                    n - k
                ),
            });
        }
        Ok(scale)
    }

    /// Moves the monic [`Work::q`] to `z = (s - σ) / ρ` in place (see [`shift_monic`]).
    /// Returns `ρ`.
    pub fn shift(&mut self, sigma: f64) -> Result<f64> {
        shift_monic(&mut self.q, sigma)
    }

    /// The Routh pivots of [`Work::q`] (see [`routh`]).
    pub fn routh(&mut self, hint: Option<usize>) -> Routh {
        routh(&self.q, &mut self.rows, hint)
    }
}

/// Householder reduction of the `n x n` column-major `h` to upper Hessenberg form, in
/// place (a similarity, backward stable); `v` and `w` are buffers of length `n`. Entries below the
/// subdiagonal are set to exactly zero.
pub(crate) fn hessenberg(h: &mut [f64], v: &mut [f64], w: &mut [f64], n: usize) {
    for k in 0..n.saturating_sub(2) {
        // The reflection P = I - β u uᵀ that maps h[k+1.., k] to a multiple of e_1.
        let col = &mut h[k * n..(k + 1) * n];
        let scale: f64 = col[k + 1..].iter().map(|x| x.abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let u = &mut v[k + 1..];
        let mut norm2 = 0.0;
        for (ui, x) in u.iter_mut().zip(&col[k + 1..]) {
            *ui = x / scale;
            norm2 += *ui * *ui;
        }
        let norm = norm2.sqrt();
        let alpha = if u[0] > 0.0 { -norm } else { norm };
        // u = x - α e_1, uᵀu = 2 (norm² - α x_1).
        let uu = 2.0 * (norm2 - alpha * u[0]);
        u[0] -= alpha;
        if uu == 0.0 {
            continue;
        }
        let beta = 2.0 / uu;
        col[k + 1] = alpha * scale;
        col[k + 2..].fill(0.0);
        // Left, P H: rows k+1.. of columns k+1.. (column k is set above).
        for j in k + 1..n {
            let c = &mut h[j * n + k + 1..(j + 1) * n];
            let s = beta * c.iter().zip(u.iter()).map(|(x, y)| x * y).sum::<f64>();
            for (x, y) in c.iter_mut().zip(u.iter()) {
                *x -= s * y;
            }
        }
        // Right, H P: columns k+1.. of every row, column by column: w = β H u, then
        // H -= w uᵀ.
        w.fill(0.0);
        for (jj, y) in u.iter().enumerate() {
            let c = &h[(k + 1 + jj) * n..(k + 2 + jj) * n];
            for (wi, x) in w.iter_mut().zip(c) {
                *wi += x * y;
            }
        }
        for (jj, y) in u.iter().enumerate() {
            let c = &mut h[(k + 1 + jj) * n..(k + 2 + jj) * n];
            for (x, wi) in c.iter_mut().zip(w.iter()) {
                *x -= beta * wi * y;
            }
        }
    }
}

/// `|a|` with the sign of `b` (`+` for `b = 0`), as Fortran's `SIGN`.
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

/// The eigenvalue of largest real part (then largest imaginary part) of the `n x n`
/// column-major upper Hessenberg `h`, destroyed (see [`hqr`]). `None` if some root
/// needs more than [`ITERATIONS_PER_ROOT`] iterations.
pub(crate) fn hqr_leading(h: &mut [f64], n: usize) -> Option<Complex<f64>> {
    let mut best: Option<Complex<f64>> = None;
    let converged = hqr(h, n, &mut |z: Complex<f64>| {
        let better = match best {
            None => true,
            Some(b) => z.re > b.re || (z.re == b.re && z.im > b.im),
        };
        if better {
            best = Some(z);
        }
    });
    if converged { best } else { None }
}

/// Every eigenvalue of the `n x n` column-major upper Hessenberg `h`, destroyed, by
/// the implicit Francis double-shift QR iteration with deflation (EISPACK's `hqr`,
/// eigenvalues only, so each sweep updates only the active block). Each real root is
/// offered once, each complex pair once by its member with `Im > 0`. `false` if some
/// root needs more than [`ITERATIONS_PER_ROOT`] iterations.
pub(crate) fn hqr(h: &mut [f64], n: usize, offer: &mut dyn FnMut(Complex<f64>)) -> bool {
    let at = |i: usize, j: usize| i + j * n;
    let eps = f64::EPSILON;
    let mut norm = 0.0;
    for j in 0..n {
        for i in 0..n.min(j + 2) {
            norm += h[at(i, j)].abs();
        }
    }
    // Accumulated exceptional shifts.
    let mut t = 0.0;
    let mut nn = n; // active block is rows and columns l..nn (exclusive end)
    while nn > 0 {
        let e = nn - 1; // last active index
        let mut its = 0;
        loop {
            // Smallest l such that h[l][l-1] is negligible (0 if none).
            let mut l = 0;
            for ll in (1..=e).rev() {
                let mut s = h[at(ll - 1, ll - 1)].abs() + h[at(ll, ll)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if h[at(ll, ll - 1)].abs() <= eps * s {
                    h[at(ll, ll - 1)] = 0.0;
                    l = ll;
                    break;
                }
            }
            let mut x = h[at(e, e)];
            if l == e {
                offer(Complex::new(x + t, 0.0));
                nn -= 1;
                break;
            }
            let mut y = h[at(e - 1, e - 1)];
            let mut w = h[at(e, e - 1)] * h[at(e - 1, e)];
            if l + 1 == e {
                // A 2x2 block: two real roots or a complex pair.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    let z = p + sign(z, p);
                    offer(Complex::new(x + z, 0.0));
                    offer(Complex::new(if z != 0.0 { x - w / z } else { x + z }, 0.0));
                } else {
                    offer(Complex::new(x + p, z));
                }
                nn -= 2;
                break;
            }
            if its == ITERATIONS_PER_ROOT {
                return false;
            }
            if its == 10 || its == 20 || its == 30 {
                // Exceptional shift.
                t += x;
                for i in 0..=e {
                    h[at(i, i)] -= x;
                }
                let s = h[at(e, e - 1)].abs() + h[at(e - 1, e - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Look for two consecutive small subdiagonal entries.
            let mut m = e - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[at(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
                q = h[at(m + 1, m + 1)] - z - rr - ss;
                r = h[at(m + 2, m + 1)];
                // Scaled against overflow (any scale does: only the direction counts).
                let s = (p.abs() + q.abs() + r.abs()).recip();
                p *= s;
                q *= s;
                r *= s;
                if m == l {
                    break;
                }
                let u = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
                if u <= eps * v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=e {
                h[at(i, i - 2)] = 0.0;
                if i != m + 2 {
                    h[at(i, i - 3)] = 0.0;
                }
            }
            // The double QR step on rows and columns l..=e.
            for k in m..e {
                let last = k + 1 == e;
                let mut xk = 0.0;
                if k != m {
                    p = h[at(k, k - 1)];
                    q = h[at(k + 1, k - 1)];
                    r = if last { 0.0 } else { h[at(k + 2, k - 1)] };
                    xk = p.abs() + q.abs() + r.abs();
                    if xk != 0.0 {
                        let inv = xk.recip();
                        p *= inv;
                        q *= inv;
                        r *= inv;
                    }
                }
                let s = sign((p * p + q * q + r * r).sqrt(), p);
                if s == 0.0 {
                    continue;
                }
                if k == m {
                    if l != m {
                        h[at(k, k - 1)] = -h[at(k, k - 1)];
                    }
                } else {
                    h[at(k, k - 1)] = -s * xk;
                }
                p += s;
                let inv = s.recip();
                let xs = p * inv;
                let ys = q * inv;
                let zs = r * inv;
                let inv = p.recip();
                q *= inv;
                r *= inv;
                for j in k..=e {
                    let mut pp = h[at(k, j)] + q * h[at(k + 1, j)];
                    if !last {
                        pp += r * h[at(k + 2, j)];
                        h[at(k + 2, j)] -= pp * zs;
                    }
                    h[at(k + 1, j)] -= pp * ys;
                    h[at(k, j)] -= pp * xs;
                }
                for i in l..=e.min(k + 3) {
                    let mut pp = xs * h[at(i, k)] + ys * h[at(i, k + 1)];
                    if !last {
                        pp += zs * h[at(i, k + 2)];
                        h[at(i, k + 2)] -= pp * r;
                    }
                    h[at(i, k + 1)] -= pp * q;
                    h[at(i, k)] -= pp;
                }
            }
        }
    }
    true
}

/// The coefficients of `det(s I - H)` of the `n x n` column-major upper Hessenberg `h`
/// into `lb` by La Budde's recurrence (see
/// [`characteristic_polynomial`](super::characteristic_polynomial)): `p_i`, ascending,
/// at offset `i (i + 1) / 2`, so `p_n` is the last `n + 1` entries.
///
/// ```text
/// p_0 = 1
/// p_i(s) = (s - h_ii) p_{i-1}(s) - Σ_{m=1}^{i-1} h_{i-m,i} β_i β_{i-1} ⋯ β_{i-m+1} p_{i-m-1}(s)
/// ```
///
/// with `β_j = h_{j,j-1}` the subdiagonal (1-based indices). No divisions.
pub(crate) fn la_budde(h: &[f64], n: usize, lb: &mut [f64]) {
    let at = |i: usize, j: usize| i + j * n;
    let off = |i: usize| i * (i + 1) / 2;
    lb[0] = 1.0;
    for i in 1..=n {
        let r = i - 1; // 0-based row and column of the new diagonal entry
        let (done, rest) = lb.split_at_mut(off(i));
        let next = &mut rest[..=i];
        next.fill(0.0);
        let prev = &done[off(i - 1)..];
        let d = h[at(r, r)];
        for (k, c) in prev.iter().enumerate() {
            next[k + 1] += c;
            next[k] -= d * c;
        }
        let mut beta = 1.0;
        for m in 1..i {
            // β_i β_{i-1} ⋯ β_{i-m+1}, 1-based: β_j = h[(j-1, j-2)] 0-based.
            beta *= h[at(i - m, i - m - 1)];
            let coef = h[at(i - m - 1, r)] * beta;
            if coef != 0.0 {
                let j = i - m - 1;
                for (k, c) in done[off(j)..off(j) + j + 1].iter().enumerate() {
                    next[k] -= coef * c;
                }
            }
        }
    }
}

/// Moves the monic polynomial `q` (descending, `q[0] = 1`, finite) to the variable
/// `z = (s - σ) / ρ` in place: `q(ρ z + σ) / ρ^n` for a power of two `ρ` near the root
/// bound `max |q_k|^(1/k)` (and near `|σ|`), so that the roots are of order one and
/// the Routh array neither overflows nor underflows: scaling by `ρ` is exact. Returns
/// `ρ`.
pub(crate) fn shift_monic(q: &mut [f64], sigma: f64) -> Result<f64> {
    check::finite_scalar(sigma, "stability threshold")?;
    let n = q.len() - 1;
    // log2 of the bound: cheaper than the k-th roots, and the same power of two.
    let log_bound = q
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(_, c)| **c != 0.0)
        .map(|(k, c)| c.abs().log2() / k as f64)
        .fold(sigma.abs().log2(), f64::max);
    let rho = check::pow2_near(log_bound.exp2());
    let mut power = 1.0;
    for c in q.iter_mut() {
        *c /= power;
        power *= rho;
    }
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
    Ok(rho)
}

/// The first column of the Routh array of `q` (descending, `q[0] > 0`), which is
/// positive exactly when every Hurwitz determinant is (the column is
/// `Δ_1, Δ_2/Δ_1, Δ_3/Δ_2, ...`, and its last entry is `q_n`). The rows are Routh's
/// rule, the Euclidean algorithm on the even and odd parts of `q`, stopping at the
/// first non-positive pivot, so only positive numbers are divided by. `rows` are three
/// buffers of length at least `q.len()`. A polynomial of degree 0 is stable (value 1).
pub(crate) fn routh(q: &[f64], rows: &mut [Vec<f64>; 3], hint: Option<usize>) -> Routh {
    let n = q.len() - 1;
    let [prev, cur, next] = rows;
    let mut lp = 0;
    for (k, c) in q.iter().step_by(2).enumerate() {
        prev[k] = *c;
        lp = k + 1;
    }
    let mut lc = 0;
    for (k, c) in q.iter().skip(1).step_by(2).enumerate() {
        cur[k] = *c;
        lc = k + 1;
    }
    let mut smallest = f64::INFINITY;
    let mut hinted = None;
    for step in 1..=n {
        let pivot = if lc > 0 { cur[0] } else { 0.0 };
        if !(pivot > 0.0 && pivot.is_finite()) {
            return Routh {
                stable: false,
                value: pivot,
                index: step,
            };
        }
        smallest = smallest.min(pivot);
        if hint == Some(step) {
            hinted = Some(pivot);
        }
        let ratio = prev[0] / pivot;
        let ln = lp.saturating_sub(1);
        for j in 0..ln {
            let below = if j + 1 < lc { cur[j + 1] } else { 0.0 };
            next[j] = prev[j + 1] - ratio * below;
        }
        std::mem::swap(prev, cur);
        std::mem::swap(cur, next);
        lp = lc;
        lc = ln;
    }
    Routh {
        stable: true,
        value: hinted.unwrap_or(if n == 0 { 1.0 } else { smallest }),
        index: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform in [-1, 1) (xorshift64*).
    fn next(state: &mut u64) -> f64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        let bits = state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
    }

    /// The Hessenberg QR here against nalgebra's Schur decomposition.
    fn agrees(a: &DMatrix<f64>, work: &mut Work) {
        let (z, scale) = work.leading_eigenvalue(a).unwrap();
        let reference = modes::leading_eigenvalue(a).unwrap();
        let tol = 1e-9 * scale.max(1e-300);
        assert!(
            (z.re - reference.re).abs() <= tol && (z.im - reference.im).abs() <= 1e3 * tol,
            "{z} vs {reference} for {a}"
        );
        assert_eq!(scale, super::super::spectral_scale(a).unwrap());
    }

    #[test]
    fn leading_eigenvalue_agrees_with_nalgebra() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut work = Work::new();
        for n in 1..=10 {
            for _ in 0..40 {
                let a = DMatrix::from_fn(n, n, |_, _| next(&mut state));
                agrees(&a, &mut work);
                // Badly scaled: rows and columns spread over six orders of magnitude.
                let d = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * 10f64.powi(i as i32 - j as i32));
                agrees(&d, &mut work);
            }
            // Cyclic permutations (a classic stall of unshifted QR), a zero matrix,
            // and a diagonal one.
            let p = DMatrix::from_fn(n, n, |i, j| f64::from(u8::from(i == (j + 1) % n)));
            let (z, _) = work.leading_eigenvalue(&p).unwrap();
            assert!((z.re - 1.0).abs() < 1e-12 && z.im.abs() < 1e-12, "{z}");
            let (z, scale) = work.leading_eigenvalue(&DMatrix::zeros(n, n)).unwrap();
            assert_eq!((z, scale), (Complex::new(0.0, 0.0), 0.0));
            let d = DMatrix::from_fn(n, n, |i, j| if i == j { -(i as f64) } else { 0.0 });
            assert_eq!(
                work.leading_eigenvalue(&d).unwrap().0,
                Complex::new(0.0, 0.0)
            );
        }
    }

    #[test]
    fn hessenberg_is_a_similarity() {
        let mut state = 0x1234_5678_9abc_def1_u64;
        for n in 1..=8 {
            let a = DMatrix::from_fn(n, n, |_, _| next(&mut state));
            let mut h = a.clone();
            let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
            hessenberg(h.as_mut_slice(), &mut v, &mut w, n);
            for j in 0..n {
                for i in j + 2..n {
                    assert_eq!(h[(i, j)], 0.0);
                }
            }
            // Trace and Frobenius norm are invariant under an orthogonal similarity.
            assert!((h.trace() - a.trace()).abs() < 1e-12);
            assert!((h.norm() - a.norm()).abs() < 1e-12);
        }
    }

    #[test]
    fn routh_pivots_and_hint() {
        // s^3 + 2 s^2 + 3 s + 4: Δ1 = 2, Δ2 = 2, Δ3 = 8, pivots 2, 1, 4.
        let q = [1.0, 2.0, 3.0, 4.0];
        let mut rows = [vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]];
        let r = routh(&q, &mut rows, None);
        assert!(r.stable && r.value == 1.0 && r.index == 0, "{r:?}");
        assert_eq!(routh(&q, &mut rows, Some(3)).value, 4.0);
        // s^3 + s^2 + 3 s + 4: Δ2 = 3 - 4 = -1, so the second pivot is -1.
        let r = routh(&[1.0, 1.0, 3.0, 4.0], &mut rows, None);
        assert!(!r.stable && r.value == -1.0 && r.index == 2, "{r:?}");
        // A constant is stable.
        assert!(routh(&[1.0], &mut rows, None).stable);
    }
}
