//! The interpolant in coefficients: the fast path of the root inclusion
//! (`include.rs`).
//!
//! The nodes' polynomials `Π_i (s - ν_ki)` are expanded once per piece into
//! coefficients `P_kj`; per interval, with the Lagrange basis's Taylor coefficients
//! `T_km` at its centre, `q(s, xc + t) = Σ_m t^m A_m(s)` with `A_m(s) = Σ_j C_jm s^j`,
//! `C_jm = Σ_k T_km W_k P_kj`, exactly. Every `A_m` is evaluated at a root (their
//! coefficients' moduli would lose the cancellation of a root among others of its
//! size). The error bound `E(|s|) = Σ_j E_j |s|^j` carries the eigenvalues'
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
        let (a0, a0d, a0dd) = horner2(self.row(0), z);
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
        // The second-order terms exactly, the rest by the coefficients' moduli (the
        // whole majorant less its terms up to second order in `h`; its rounding at the
        // majorant's size).
        let za = modulus(zeta);
        let rz = r + h * za * (1.0 + 4.0 * f64::EPSILON);
        let (_, a1d, _) = horner2(self.row(1), z);
        let n1 = a[1] + zeta * a0d;
        let n2 = a[2] + zeta * a1d + zeta * zeta * a0dd;
        let whole = (0..d)
            .rev()
            .fold(0.0, |acc, m| acc * h + horner_real(self.row_abs(m), rz));
        let (m0, m0d, m0dd) = horner2_real(self.row_abs(0), r);
        let (m1, m1d, _) = horner2_real(self.row_abs(1), r);
        let m2 = if d > 2 {
            horner_real(self.row_abs(2), r)
        } else {
            0.0
        };
        let low = m0 + h * (m1 + za * m0d) + h * h * (m2 + za * m1d + za * za * m0dd);
        let third = (whole - low).max(0.0) + 8.0 * f64::EPSILON * (self.n1 + d + 4) as f64 * whole;
        let moving =
            (a0 + h * modulus(n1) + h * h * modulus(n2) + third + horner_real(&self.err, rz))
                * (1.0 + ulps);
        Bounds {
            fixed,
            moving: Some((moving, zeta)),
        }
    }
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

/// `(p(z), p'(z), p''(z) / 2)` for ascending coefficients, by Horner's rule.
fn horner2(c: &[f64], z: Complex<f64>) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
    let zero = Complex::new(0.0, 0.0);
    c.iter().rev().fold((zero, zero, zero), |(p, p1, p2), &cj| {
        (p * z + cj, p1 * z + p, p2 * z + p1)
    })
}

/// [`horner2`] on the real line.
fn horner2_real(c: &[f64], r: f64) -> (f64, f64, f64) {
    c.iter().rev().fold((0.0, 0.0, 0.0), |(p, p1, p2), &cj| {
        (p * r + cj, p1 * r + p, p2 * r + p1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horner_gives_the_value_and_derivatives() {
        // p(s) = 2 - 3 s + s^3: p(z), 3 z^2 - 3, 3 z.
        let c = [2.0, -3.0, 0.0, 1.0];
        let z = Complex::new(0.7, -1.3);
        let (p, p1, p2) = horner2(&c, z);
        let close = |a: Complex<f64>, b: Complex<f64>| (a - b).norm() <= 1e-14 * (1.0 + b.norm());
        assert!(close(p, z * z * z - z * 3.0 + 2.0));
        assert!(close(p1, z * z * 3.0 - 3.0));
        assert!(close(p2, z * 3.0));
        let (q, q1, q2) = horner2_real(&[1.0, 2.0, 3.0], 0.5);
        assert!((q - 2.75).abs() < 1e-15 && (q1 - 5.0).abs() < 1e-15 && (q2 - 3.0).abs() < 1e-15);
        assert_eq!(horner_real(&[1.0, 2.0, 3.0], 0.5), q);
    }
}
