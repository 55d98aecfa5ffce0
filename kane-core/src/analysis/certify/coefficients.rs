//! The interpolant in coefficients: the fast path of the root inclusion
//! (`include.rs`).
//!
//! The nodes' polynomials `Π_i (s - ν_ki)` are expanded once per piece into
//! coefficients `P_kj`; per interval, with the Lagrange basis's Taylor coefficients
//! `T_km` at its centre, `q(s, xc + t) = Σ_m t^m A_m(s)` with `A_m(s) = Σ_j C_jm s^j`,
//! `C_jm = Σ_k T_km W_k P_kj`, exactly. Every `A_m` is evaluated at a root (their
//! coefficients' moduli would lose the cancellation of a root among others of its
//! size). For an approximation following its root's drift, `z + t ζ`, the expansion
//! `q(z + t ζ, xc + t) = Σ_k T_k t^k` is taken exactly up to order [`EXACT`] (`T_k =
//! Σ_{m+j=k} A_m^(j)(z) ζ^j / j!`, the derivatives at the root) and bounded beyond by
//! the majorant `Σ_m h^m |A_m|(|z| + h |ζ|)` less its own terms up to that order: the
//! majorant of one order alone is some `10^4` times the term on the paper's bogie.
//! The error bound `E(|s|) = Σ_j E_j |s|^j` carries the eigenvalues'
//! allowance (the coefficients of `Π (s + |ν| + ε) - Π (s + |ν|)`, formed without
//! cancellation) and every rounding (`ulps` times the majorant `Π (s + |ν| + ε)`),
//! each node's weighted by `L_k W_k >= |ℓ_k(x)| W_k`, and the Taylor coefficients'
//! own rounding against the same majorant.

use nalgebra::Complex;

use super::exclude::{EIGEN_ERROR, Interval, modulus};
use super::piece::Piece;

/// The nodes' polynomials in coefficients, with their error bounds (one piece).
pub(super) struct Coefficients {
    /// Roots per node (degree in `s`).
    pub n: usize,
    /// Nodes.
    pub d: usize,
    /// `P_kj`, ascending in `j`, at `k * (n + 1) + j`.
    p: Vec<f64>,
    /// The error coefficients per node: the eigenvalues' allowance plus `ulps` times
    /// the majorant, at `k * (n + 1) + j`.
    f: Vec<f64>,
}

/// The rounding allowance, relative to the majorant: the node polynomials' expansion
/// (`n` complex multiply-adds), the Taylor basis and the sums over nodes (`D` terms,
/// the basis's own expansion `D` deep), the abscissae's rounding (`D^2` by Markov's
/// inequality) and the evaluations at a root (`n` complex steps), with room.
pub(super) fn ulps(n: usize, d: usize) -> f64 {
    8.0 * f64::EPSILON * (n + d * d + 2 * d + 4) as f64
}

impl Coefficients {
    /// The coefficients of the piece's node polynomials; `None` when the piece has no
    /// roots, nodes with different numbers of roots, or coefficients that overflow.
    pub fn of(piece: &Piece) -> Option<Coefficients> {
        let n = piece.roots.first().map_or(0, Vec::len);
        let d = piece.x.len();
        if n == 0 || piece.roots.iter().any(|r| r.len() != n) {
            return None;
        }
        let ulps = ulps(n, d);
        let mut p = Vec::with_capacity(d * (n + 1));
        let mut f = Vec::with_capacity(d * (n + 1));
        let zero = Complex::new(0.0, 0.0);
        let mut c = vec![zero; n + 1];
        let (mut b, mut e) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for roots in &piece.roots {
            // Ascending coefficients of Π (s - ν), of Π (s + |ν| + ε) (`b`) and of its
            // difference from Π (s + |ν|) (`e' = e (s + |ν|) + ε b`: no cancellation).
            c.fill(zero);
            c[0] = Complex::new(1.0, 0.0);
            b.fill(0.0);
            e.fill(0.0);
            b[0] = 1.0;
            for (r, nu) in roots.iter().enumerate() {
                let m = modulus(*nu);
                let me = m + EIGEN_ERROR;
                for j in (0..=r + 1).rev() {
                    let (cl, bl, el) = if j > 0 {
                        (c[j - 1], b[j - 1], e[j - 1])
                    } else {
                        (zero, 0.0, 0.0)
                    };
                    e[j] = el + m * e[j] + EIGEN_ERROR * b[j];
                    c[j] = cl - nu * c[j];
                    b[j] = bl + me * b[j];
                }
            }
            for j in 0..=n {
                p.push(c[j].re);
                // The discarded imaginary part is rounding, within the allowance.
                f.push((e[j] + ulps * b[j]) * (1.0 + ulps));
            }
        }
        p.iter()
            .chain(&f)
            .all(|x| x.is_finite())
            .then_some(Coefficients { n, d, p, f })
    }
}

/// The interpolant's Taylor terms in the speed on one interval, in coefficients.
#[derive(Default)]
pub(super) struct Rows {
    n1: usize,
    d: usize,
    /// `C_jm` at `m * (n + 1) + j`.
    c: Vec<f64>,
    /// `|C_jm|`.
    abs: Vec<f64>,
    /// `E_j`.
    err: Vec<f64>,
    /// `h^m`.
    hm: Vec<f64>,
}

/// What the coefficients bound for one approximation `z`: `|q(z, x)|` over the
/// interval with `z` fixed, and `|q(z + t ζ, xc + t)|` with `z` following the root's
/// first-order drift `ζ` (when that drift is worth following).
pub(super) struct Bounds {
    pub fixed: f64,
    pub moving: Option<(f64, Complex<f64>)>,
}

impl Rows {
    /// The rows of the interval `iv` (reusing the buffers).
    pub fn fill(&mut self, coef: &Coefficients, iv: &Interval) {
        let (n1, d) = (coef.n + 1, coef.d);
        self.n1 = n1;
        self.d = d;
        self.c.clear();
        self.c.resize(d * n1, 0.0);
        for m in 0..d {
            let row = &mut self.c[m * n1..(m + 1) * n1];
            for k in 0..d {
                let t = iv.tw[k * d + m];
                for (cj, pj) in row.iter_mut().zip(&coef.p[k * n1..(k + 1) * n1]) {
                    *cj += t * pj;
                }
            }
        }
        self.abs.clear();
        self.abs.extend(self.c.iter().map(|x| x.abs()));
        // The basis's own rounding (`iv.rw`) against the majorant `b_kj <= f_kj /
        // ulps`.
        let ulps = ulps(coef.n, d);
        self.err.clear();
        self.err.resize(n1, 0.0);
        for (k, (lw, rw)) in iv.lw.iter().zip(&iv.rw).enumerate() {
            let weight = lw + rw / ulps;
            for (t, fj) in self.err.iter_mut().zip(&coef.f[k * n1..(k + 1) * n1]) {
                *t += weight * fj;
            }
        }
        self.hm.clear();
        self.hm.extend_from_slice(&iv.hm);
    }

    fn row(&self, m: usize) -> &[f64] {
        &self.c[m * self.n1..(m + 1) * self.n1]
    }

    fn row_abs(&self, m: usize) -> &[f64] {
        &self.abs[m * self.n1..(m + 1) * self.n1]
    }

    /// The leading coefficient at the centre, `W(xc)` up to rounding.
    pub fn lead(&self) -> f64 {
        self.c[self.n1 - 1]
    }

    /// `q(z, xc)`.
    pub fn value(&self, z: Complex<f64>) -> Complex<f64> {
        horner(self.row(0), z)
    }

    /// The bounds for `z` (see [`Bounds`]); `dist` is its distance to the strip, which
    /// decides whether following the drift can pay.
    pub fn bound(&self, z: Complex<f64>, dist: f64, ulps: f64) -> Bounds {
        let d = self.d;
        let h = self.hm.get(1).copied().unwrap_or(0.0);
        let r = modulus(z) * (1.0 + 4.0 * f64::EPSILON);
        let [a0, a0d, ..] = taylor(self.row(0), z, 1);
        let a0 = modulus(a0);
        let mut drift = 0.0;
        let mut a = [Complex::new(0.0, 0.0); 3];
        for m in 1..d {
            let am = horner(self.row(m), z);
            if let Some(slot) = a.get_mut(m) {
                *slot = am;
            }
            drift += self.hm[m] * modulus(am);
        }
        let fixed = (a0 + drift + horner_real(&self.err, r)) * (1.0 + ulps);
        let zeta = -a[1] / a0d;
        let follow = d > 1
            && zeta.re.is_finite()
            && zeta.im.is_finite()
            && h * modulus(zeta) > super::include::FOLLOW * dist;
        if !follow {
            return Bounds {
                fixed,
                moving: None,
            };
        }
        // The terms up to order `EXACT` in `h` exactly, the rest by the coefficients'
        // moduli (the whole majorant less its terms up to that order; its rounding at
        // the majorant's size). Each order's majorant alone is some 10^4 times the
        // term on the paper's bogie (the cancellation at a root): with the first two
        // orders exact, the third's majorant was most of the bound.
        let za = modulus(zeta);
        let rz = r + h * za * (1.0 + 4.0 * f64::EPSILON);
        let whole = (0..d)
            .rev()
            .fold(0.0, |acc, m| acc * h + horner_real(self.row_abs(m), rz));
        // `T_k = Σ_{m+j=k} A_m^(j)(z) / j! ζ^j` and the majorant's `M_k` likewise.
        let zero = Complex::new(0.0, 0.0);
        let mut t = [zero; EXACT + 1];
        let mut big = [0.0; EXACT + 1];
        for m in 0..d.min(EXACT + 1) {
            let top = EXACT - m;
            let exact = taylor(self.row(m), z, top);
            let bound = taylor_real(self.row_abs(m), r, top);
            let (mut zj, mut aj) = (Complex::new(1.0, 0.0), 1.0);
            for j in 0..=top {
                t[m + j] += exact[j] * zj;
                big[m + j] += bound[j] * aj;
                zj *= zeta;
                aj *= za;
            }
        }
        let (mut terms, mut low, mut hk) = (0.0, 0.0, 1.0);
        for (k, (tk, mk)) in t.iter().zip(&big).enumerate() {
            if k > 0 {
                terms += hk * modulus(*tk);
            }
            low += hk * mk;
            hk *= h;
        }
        let rest = (whole - low).max(0.0) + 8.0 * f64::EPSILON * (self.n1 + d + 4) as f64 * whole;
        let moving = if terms.is_finite() {
            (a0 + terms + rest + horner_real(&self.err, rz)) * (1.0 + ulps)
        } else {
            f64::INFINITY
        };
        Bounds {
            fixed,
            moving: Some((moving, zeta)),
        }
    }
}

/// The orders in the half-width to which [`Rows::bound`] follows a moving root's
/// expansion exactly. Measured on the paper's bogie: 246 inclusion tests with 2,
/// 182 with 3, 160 with 4, 173 with 5; 3 is as fast as 4 (each order costs a
/// Horner recurrence per row) and has the fewest operations.
pub(super) const EXACT: usize = 3;

/// `p^(k)(z) / k!` for `k <= top` (at most [`EXACT`]) of the polynomial with
/// ascending coefficients `c` (zero for none), by Horner's rule carried to the
/// derivatives.
fn taylor(c: &[f64], z: Complex<f64>, top: usize) -> [Complex<f64>; EXACT + 1] {
    let mut t = [Complex::new(0.0, 0.0); EXACT + 1];
    for &cj in c.iter().rev() {
        for k in (1..=top).rev() {
            t[k] = t[k] * z + t[k - 1];
        }
        t[0] = t[0] * z + cj;
    }
    t
}

/// [`taylor`] on the real line.
fn taylor_real(c: &[f64], r: f64, top: usize) -> [f64; EXACT + 1] {
    let mut t = [0.0; EXACT + 1];
    for &cj in c.iter().rev() {
        for k in (1..=top).rev() {
            t[k] = t[k] * r + t[k - 1];
        }
        t[0] = t[0] * r + cj;
    }
    t
}

/// `Σ_j c_j z^j` (ascending coefficients) by Horner's rule.
fn horner(c: &[f64], z: Complex<f64>) -> Complex<f64> {
    c.iter()
        .rev()
        .fold(Complex::new(0.0, 0.0), |acc, &cj| acc * z + cj)
}

/// `Σ_j c_j r^j` for `c_j, r >= 0`.
fn horner_real(c: &[f64], r: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &cj| acc * r + cj)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn taylor_gives_the_value_and_derivatives() {
        // p(s) = 2 - 3 s + s^3: p(z), 3 z^2 - 3, 3 z, 1 (each over k!).
        let c = [2.0, -3.0, 0.0, 1.0];
        let z = Complex::new(0.7, -1.3);
        let t = taylor(&c, z, 3);
        let close = |a: Complex<f64>, b: Complex<f64>| (a - b).norm() <= 1e-14 * (1.0 + b.norm());
        assert!(close(t[0], z * z * z - z * 3.0 + 2.0));
        assert!(close(t[1], z * z * 3.0 - 3.0));
        assert!(close(t[2], z * 3.0));
        assert!(close(t[3], Complex::new(1.0, 0.0)));
        // Orders above `top` are left at zero.
        let low = taylor(&c, z, 1);
        assert_eq!((low[0], low[1]), (t[0], t[1]));
        assert_eq!(low[2], Complex::new(0.0, 0.0));
        let q = taylor_real(&[1.0, 2.0, 3.0], 0.5, 2);
        assert!(
            (q[0] - 2.75).abs() < 1e-15 && (q[1] - 5.0).abs() < 1e-15 && (q[2] - 3.0).abs() < 1e-15
        );
        assert_eq!(horner_real(&[1.0, 2.0, 3.0], 0.5), q[0]);
        assert_eq!(horner(&c, z), t[0]);
    }
}
