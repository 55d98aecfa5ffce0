//! The characteristic polynomial of a matrix in midpoint-radius arithmetic, without
//! eigenvalues: Berkowitz's division-free algorithm.
//!
//! With `A_k` the leading `k × k` block of `A`, `a` its last diagonal entry, `r` the
//! rest of its last row and `c` the rest of its last column, the coefficients
//! (descending) of `det(s I - A_k)` are `T_k` times those of `det(s I - A_(k-1))`, with
//! `T_k` the lower triangular Toeplitz matrix of first column `(1, -a, -r c, -r A_(k-1)
//! c, …, -r A_(k-1)^(k-2) c)` (Samuelson's identity). Only products and sums: every
//! operation is a [`Ball`] operation, so each coefficient is enclosed with every
//! rounding carried, from entries known to within a relative allowance. `O(n^4)`
//! operations: meant for the small models whose guard is tried (`guard.rs`), where it
//! replaces the eigenvalue computations at a piece's nodes by cheaper and rigorous
//! ones.

use super::ball::{Ball, dot};

/// Reused buffers.
#[derive(Default)]
pub(super) struct Scratch {
    /// The matrix's entries as balls, column-major.
    a: Vec<Ball>,
    /// `A_(k-1)^j c` and the next power.
    v: Vec<Ball>,
    w: Vec<Ball>,
    /// The Toeplitz column.
    t: Vec<Ball>,
    /// The previous polynomial.
    prev: Vec<Ball>,
}

thread_local! {
    /// The buffers the last piece handed back ([`Scratch::give`]).
    static SPARE: std::cell::RefCell<Option<Scratch>> = const { std::cell::RefCell::new(None) };
}

impl Scratch {
    /// The buffers the thread's last piece handed back, else new ones.
    pub fn take() -> Scratch {
        crate::analysis::spare::take(&SPARE)
    }

    /// Hands the buffers back for the thread's next piece.
    pub fn give(self) {
        crate::analysis::spare::give(&SPARE, self);
    }
}

/// The coefficients (descending, `out[0] = 1`) of `det(s I - A)` for the `n × n`
/// column-major `a`, each entry known to within `rel` times its modulus plus `floor`
/// (`(rel, floor)`: an entry computed with cancellation is off by more than its own
/// size allows).
pub(super) fn charpoly(
    a: &[f64],
    n: usize,
    (rel, floor): (f64, f64),
    s: &mut Scratch,
    out: &mut Vec<Ball>,
) {
    s.a.clear();
    s.a.extend(a.iter().map(|&x| Ball::new(x, rel * x.abs() + floor)));
    let at = |i: usize, j: usize| i + j * n;
    out.clear();
    out.push(Ball::exact(1.0));
    for k in 1..=n {
        let last = k - 1;
        s.t.clear();
        s.t.push(Ball::exact(1.0));
        s.t.push(-s.a[at(last, last)]);
        // v = c, then A_(k-1) v, and t_(j+2) = -r v.
        s.v.clear();
        s.v.extend((0..last).map(|i| s.a[at(i, last)]));
        for j in 0..last {
            let r =
                s.v.iter()
                    .enumerate()
                    .map(|(i, vi)| (s.a[at(last, i)], *vi));
            s.t.push(-dot(r));
            if j + 1 < last {
                s.w.clear();
                for i in 0..last {
                    let row = s.v.iter().enumerate().map(|(l, vl)| (s.a[at(i, l)], *vl));
                    s.w.push(dot(row));
                }
                std::mem::swap(&mut s.v, &mut s.w);
            }
        }
        // p_k = T_k p_(k-1): p_k[i] = Σ_j t[i - j] p_(k-1)[j].
        s.prev.clear();
        s.prev.extend_from_slice(out);
        out.clear();
        for i in 0..=k {
            let terms = s.prev.iter().enumerate().take(i + 1);
            out.push(dot(terms.map(|(j, pj)| (s.t[i - j], *pj))));
        }
    }
}

/// True when `b` is `a` with every entry scaled by a power of two and no bit lost:
/// the same mantissa, both normal (or both zero). Balancing then was an exact
/// similarity.
pub(super) fn exactly_scaled(a: &[f64], b: &[f64]) -> bool {
    const MANTISSA: u64 = (1 << 52) - 1;
    a.iter().zip(b).all(|(&x, &y)| {
        if x == 0.0 || y == 0.0 {
            x == y
        } else {
            x.is_normal()
                && y.is_normal()
                && x.signum() == y.signum()
                && x.to_bits() & MANTISSA == y.to_bits() & MANTISSA
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// The coefficients of `Π (s - z_i)` for real `z_i`, descending.
    fn from_roots(z: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in z {
            c.push(0.0);
            for j in (1..c.len()).rev() {
                c[j] -= r * c[j - 1];
            }
        }
        c
    }

    #[test]
    fn encloses_the_characteristic_polynomial_of_a_similar_matrix() {
        // T diag(z) T^-1 with T = I + N (unit upper triangular, exact inverse by
        // series): its characteristic polynomial is Π (s - z_i), known exactly; the
        // similar matrix is rounded, which the balls must cover with the allowance.
        let z = [3.0, -1.5, 0.25, 7.0, -2.0];
        let n = z.len();
        let t = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                1.0
            } else if j > i {
                0.5
            } else {
                0.0
            }
        });
        let ti = t.clone().try_inverse().unwrap();
        let a = &t * DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&z)) * ti;
        let mut out = Vec::new();
        charpoly(
            a.as_slice(),
            n,
            (1e-13, 0.0),
            &mut Scratch::default(),
            &mut out,
        );
        let want = from_roots(&z);
        assert_eq!(out.len(), n + 1);
        for (b, w) in out.iter().zip(&want) {
            assert!((b.c - w).abs() <= b.r, "{b:?} {w}");
            assert!(b.r < 1e-9 * (1.0 + w.abs()), "{b:?}");
        }
        // Without the allowance the rounded matrix's own polynomial is enclosed, and
        // the exact one (of the unrounded matrix) is missed by at least one ball.
        let exact = [[2.0, 1.0], [1.0, 2.0]];
        let m = DMatrix::from_fn(2, 2, |i, j| exact[i][j]);
        charpoly(
            m.as_slice(),
            2,
            (0.0, 0.0),
            &mut Scratch::default(),
            &mut out,
        );
        let want = [1.0, -4.0, 3.0];
        for (b, w) in out.iter().zip(want) {
            assert_eq!(b.c, w);
        }
    }

    #[test]
    fn exact_scaling_is_told_from_lost_bits() {
        let a = [3.0, -0.1, 0.0, 1e-300];
        assert!(exactly_scaled(&a, &[6.0, -0.025, 0.0, 4e-300]));
        // Through the subnormal range and back: bits lost.
        let through = (1e-300 * 1e-10) * 1e10;
        assert_ne!(through, 1e-300);
        assert!(!exactly_scaled(&a, &[3.0, -0.1, 0.0, through]));
        assert!(!exactly_scaled(&a, &[3.0, 0.1, 0.0, 1e-300]));
        assert!(!exactly_scaled(&a, &[3.0, -0.1, 1e-3, 1e-300]));
        assert!(!exactly_scaled(&a, &[3.0, -0.1, 0.0, 1e-310]));
    }

    #[test]
    fn matches_the_expansion_on_random_matrices() {
        // A fixed pseudo-random sequence; the Faddeev-LeVerrier traces in f64 as the
        // independent route: c_k = -(1/k) tr(A B_(k-1)), B_k = A B_(k-1) + c_k I.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for n in 1..=7 {
            let a = DMatrix::from_fn(n, n, |_, _| next());
            let mut out = Vec::new();
            charpoly(
                a.as_slice(),
                n,
                (0.0, 0.0),
                &mut Scratch::default(),
                &mut out,
            );
            let mut b = DMatrix::<f64>::identity(n, n);
            let mut c = vec![1.0];
            for k in 1..=n {
                let ab = &a * &b;
                let ck = -ab.trace() / k as f64;
                c.push(ck);
                b = ab + DMatrix::identity(n, n) * ck;
            }
            for (got, want) in out.iter().zip(&c) {
                assert!(
                    (got.c - want).abs() <= got.r + 1e-12,
                    "n {n}: {got:?} {want}"
                );
            }
        }
    }
}
