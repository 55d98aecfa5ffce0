//! The interpolant near one point, from the nodes' eigenvalues themselves (product
//! form): the accurate path of the root inclusion (`include.rs`) for the roots whose
//! bound the coefficients cannot give (a slow root among others of its size, where
//! the coefficients' moduli exceed the polynomial's value by many decades).
//!
//! With `Q_k(s) = Π_i (s - ν_ki)` and `c_k(t) = Σ_m T_km W_k t^m` the weighted
//! Lagrange basis at the interval's centre, `q(s, xc + t) = Σ_k c_k(t) Q_k(s)`
//! exactly. At a point `z` moving as `z + t ζ`, `|t| <= h`, `ρ = h |ζ|`:
//!
//! ```text
//! Q_k(z + τ) = Q_k + τ Q_k' + τ^2 Q_k''/2 + R_k,  |R_k| <= Π (a_i + ρ) - (M0 + M1 ρ + M2 ρ^2)
//! ```
//!
//! with `a_i = |z - ν_ki|` and `M0 + M1 τ + M2 τ^2` the first terms of `Π (a_i + τ)`
//! (the polynomial's coefficientwise majorant). The terms of `q` up to second order
//! in `t` are kept exactly (the cancellation between nodes kept), the rest bounded
//! node by node with the tails `L_k^(j) = Σ_{m>=j} |T_km W_k| h^m`. The eigenvalues'
//! allowance `ε` adds `Π (a_i + ρ + ε) - Π (a_i + ρ)` per node (formed without
//! cancellation), the rounding (the Taylor coefficients' own included) a multiple of
//! `Π (a_i + ρ + ε)`.

use nalgebra::Complex;

use super::exclude::{EIGEN_ERROR, Interval, modulus};
use super::piece::Piece;

/// `L_k^(j)`, `j = 1, 2, 3`, per node, rounded up.
pub(super) fn tails(iv: &Interval, d: usize) -> Vec<[f64; 3]> {
    (0..d)
        .map(|k| {
            let mut out = [0.0; 3];
            for (j, o) in out.iter_mut().enumerate() {
                let s: f64 = (j + 1..d).map(|m| iv.tw[k * d + m].abs() * iv.hm[m]).sum();
                *o = s * (1.0 + 2.0 * d as f64 * f64::EPSILON);
            }
            out
        })
        .collect()
}

/// `q(z, xc)`, `∂q/∂s (z, xc)` and `∂q/∂t (z, xc)`.
pub(super) fn derivatives(
    piece: &Piece,
    iv: &Interval,
    z: Complex<f64>,
) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
    let d = piece.x.len();
    let zero = Complex::new(0.0, 0.0);
    let (mut v, mut vs, mut vt) = (zero, zero, zero);
    for (k, roots) in piece.roots.iter().enumerate() {
        let (mut q, mut q1) = (Complex::new(1.0, 0.0), zero);
        for nu in roots {
            let dz = z - nu;
            q1 = q1 * dz + q;
            q *= dz;
        }
        let t0 = iv.tw[k * d];
        v += q * t0;
        vs += q1 * t0;
        if d > 1 {
            vt += q * iv.tw[k * d + 1];
        }
    }
    (v, vs, vt)
}

/// Bounds on `|q(z, x)|` over the interval with the point fixed, and on `|q(z + t ζ,
/// xc + t)|` with it moving; `ulps` the rounding allowance relative to the
/// majorant.
pub(super) fn bound(
    piece: &Piece,
    iv: &Interval,
    tails: &[[f64; 3]],
    z: Complex<f64>,
    zeta: Complex<f64>,
    ulps: f64,
) -> (f64, f64) {
    let d = piece.x.len();
    let eps = EIGEN_ERROR;
    let h = iv.hm.get(1).copied().unwrap_or(0.0);
    let rho = h * modulus(zeta) * (1.0 + 4.0 * f64::EPSILON);
    let zero = Complex::new(0.0, 0.0);
    // `A_m = Σ_k T_km W_k Q_k` for m < 3 and the drift's sums, exactly; the fixed
    // point's higher terms exactly too.
    let mut a = vec![zero; d];
    let (mut s01, mut s11, mut s02) = (zero, zero, zero);
    let (mut fixed_err, mut moving_rest) = (0.0, 0.0);
    for (k, roots) in piece.roots.iter().enumerate() {
        let one = Complex::new(1.0, 0.0);
        let (mut q, mut q1, mut q2) = (one, zero, zero);
        // At ρ = 0: Π a, Π (a + ε) and their difference; at ρ: the same, and the
        // majorant's Taylor terms M0, M1, M2.
        let (mut p0, mut pe0, mut e0) = (1.0, 1.0, 0.0);
        let (mut pr, mut pre, mut er) = (1.0, 1.0, 0.0);
        let (mut m1, mut m2) = (0.0, 0.0);
        for nu in roots {
            let dz = z - nu;
            q2 = q2 * dz + q1;
            q1 = q1 * dz + q;
            q *= dz;
            let ai = modulus(dz) * (1.0 + 2.0 * f64::EPSILON);
            m2 = m2 * ai + m1;
            m1 = m1 * ai + p0;
            e0 = e0 * ai + eps * pe0;
            pe0 *= ai + eps;
            p0 *= ai;
            er = er * (ai + rho) + eps * pre;
            pre *= ai + rho + eps;
            pr *= ai + rho;
        }
        for (m, am) in a.iter_mut().enumerate() {
            *am += q * iv.tw[k * d + m];
        }
        let t0 = iv.tw[k * d];
        s01 += q1 * t0;
        s02 += q2 * t0;
        if d > 1 {
            s11 += q1 * iv.tw[k * d + 1];
        }
        let (lw, rw) = (iv.lw[k], iv.rw[k]);
        fixed_err += lw * (e0 + ulps * pe0) + rw * pe0;
        let r3 = (pr - (p0 + rho * (m1 + rho * m2))).max(0.0) + ulps * pr;
        let [l1, l2, l3] = tails[k];
        moving_rest +=
            l3 * p0 + l2 * rho * m1 + l1 * rho * rho * m2 + lw * (r3 + er + ulps * pre) + rw * pre;
    }
    let mut fixed = modulus(a[0]) + fixed_err;
    for (hm, am) in iv.hm.iter().zip(&a).skip(1) {
        fixed += hm * modulus(*am);
    }
    let a1 = a.get(1).copied().unwrap_or(zero);
    let a2 = a.get(2).copied().unwrap_or(zero);
    let n1 = a1 + zeta * s01;
    let n2 = a2 + zeta * s11 + zeta * zeta * s02;
    let moving = modulus(a[0]) + h * modulus(n1) + h * h * modulus(n2) + moving_rest;
    let grow = 1.0 + ulps;
    (fixed * grow, moving * grow)
}
