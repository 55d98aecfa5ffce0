//! Excluding crossings of the threshold line from boxes of speed and frequency.
//!
//! For speeds `x = xc + t`, `|t| <= h` (the piece's normalised coordinate) and `s =
//! sc + τ`, `|τ| <= δ` (a rectangle of the threshold strip inside that disc, `δ`
//! widened by the eigenvalues' error allowance), with `Q_k(s) = W_k Π_i (s - ν_ki)`
//! and `y_ki = 1 / (sc - ν_ki)`:
//!
//! ```text
//! Q_k(sc + τ) = Q_k(sc) (1 + τ e1(y_k) + τ^2 e2(y_k) + R_k),
//!     |R_k| <= g(δ S_k),  S_k = Σ_i |y_ki|,  g(z) = e^z - 1 - z - z^2/2
//! ℓ_k(xc + t) = Σ_m T_km t^m                      (exact: ℓ_k has degree D - 1)
//! q(s, x) = Σ_{r=0..2} τ^r Σ_m t^m A_rm + Σ_k ℓ_k(x) Q_k(sc) R_k,
//!     A_rm = Σ_k T_km Q_k(sc) e_r(y_k)
//! ```
//!
//! so `|q(s, x) - A_00| <= Σ_{(r, m) ≠ (0, 0)} δ^r h^m |A_rm| + Σ_k L_k |Q_k(sc)|
//! g(δ S_k)` with `L_k = Σ_m |T_km| h^m >= |ℓ_k(x)|`. The sums `A_rm` keep the
//! cancellation between nodes (the interpolant's derivatives in speed and frequency at
//! the box centre), so the bound is tight to first order: near a crossing a box is
//! excluded once it is smaller than its distance to the crossing, not that distance
//! divided by the size of the nodes' terms. When `|A_00|` exceeds the bound plus a
//! rounding allowance, no root lies in the rectangle at any speed of the interval.

use nalgebra::Complex;

use super::Change;
use super::piece::Piece;

/// Allowance (normalised) for the error of the computed eigenvalues at the nodes: about
/// `10^4 ε`, the error of an eigenvalue of condition number `10^4`.
pub(super) const EIGEN_ERROR: f64 = 1e-12;

/// What became of a part of the piece.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// No root crosses the threshold strip at any speed of the part.
    Certified,
    /// A part narrower than the bracket width where a crossing could not be excluded.
    Bracket,
    /// A part left to sampling: the piece is marginal, or the budget ran out.
    Uncertified,
}

/// A part of the speed range and what is known of it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Segment {
    /// Upper end (speed; the lower end is the previous segment's upper end).
    pub hi: f64,
    /// What is known.
    pub kind: Kind,
    /// Of a certified part, the number of roots above the threshold on it, where the
    /// guard's Routh counts on balls decided it.
    pub count: Option<usize>,
    /// Of a bracket, its change of the count, narrowed on the guard (see
    /// [`Guard::crossing`](super::guard::Guard::crossing)).
    pub change: Option<Change>,
}

/// Appends the part of the range that ends at `hi`, merged with the last part when
/// of the same kind.
pub(super) fn push_segment(out: &mut Vec<Segment>, hi: f64, kind: Kind) {
    push(
        out,
        Segment {
            hi,
            kind,
            count: None,
            change: None,
        },
    );
}

/// Appends a segment, merged with the last one when of the same kind and neither
/// holds a change (the count kept where both have the same).
pub(super) fn push(out: &mut Vec<Segment>, s: Segment) {
    match out.last_mut() {
        Some(last) if last.kind == s.kind && last.change.is_none() && s.change.is_none() => {
            last.hi = s.hi;
            if last.count != s.count {
                last.count = None;
            }
        }
        _ => out.push(s),
    }
}

/// The verdict on one box.
enum Test {
    /// Excluded, with the ratio of the centre's distance to the bound (how much room
    /// was left: a hint for the next box's width).
    Excluded(f64),
    /// Not excluded; the frequency half of the bound dominates: narrower frequencies,
    /// with the same ratio (below one).
    SplitOmega(f64),
    /// Not excluded; the speed half dominates (or the frequencies are as fine as the
    /// strip): split the speeds.
    SplitSpeed,
}

/// Per-interval data: the Taylor coefficients of the Lagrange basis at the centre.
pub(super) struct Interval {
    /// `T_km W_k`, row-major (`k * D + m`).
    pub tw: Vec<f64>,
    /// `L_k W_k`.
    pub lw: Vec<f64>,
    /// Powers `h^m`.
    pub hm: Vec<f64>,
    /// A bound on `Σ_m |ΔT_km W_k| h^m`, the rounding of the Taylor coefficients
    /// (`tw`): `4 D ε |c_k| W_k Π_{j≠k} (|xc - x_j| + h)`, the expansion's majorant.
    /// It can exceed `ε L_k W_k` by many decades for many nodes on a wide interval,
    /// where the coefficients cancel.
    pub rw: Vec<f64>,
}

pub(super) fn interval(piece: &Piece, x1: f64, x2: f64) -> Interval {
    let (xc, h) = ((x1 + x2) / 2.0, (x2 - x1) / 2.0);
    let d = piece.x.len();
    let mut tw = vec![0.0; d * d];
    let mut poly = Vec::with_capacity(d);
    let hm: Vec<f64> = (0..d).map(|m| h.powi(m as i32)).collect();
    let mut lw = Vec::with_capacity(d);
    let mut rw = Vec::with_capacity(d);
    for k in 0..d {
        // ℓ_k(xc + t) = c_k Π_{j≠k} ((xc - x_j) + t), expanded in t.
        poly.clear();
        poly.push(piece.c[k]);
        for (j, xj) in piece.x.iter().enumerate() {
            if j == k {
                continue;
            }
            let dj = xc - xj;
            poly.push(0.0);
            for m in (1..poly.len()).rev() {
                poly[m] = poly[m] * dj + poly[m - 1];
            }
            poly[0] *= dj;
        }
        let w = piece.w[k];
        let mut bound = 0.0;
        for (m, p) in poly.iter().enumerate() {
            tw[k * d + m] = p * w;
            bound += p.abs() * hm[m];
        }
        lw.push(bound * w);
        let majorant: f64 = piece
            .x
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != k)
            .map(|(_, xj)| (xc - xj).abs() + h)
            .product();
        rw.push(4.0 * d as f64 * f64::EPSILON * piece.c[k].abs() * w * majorant);
    }
    Interval { tw, lw, hm, rw }
}

/// Reused per-box buffers: `Q_k(sc) e_r(y_k)` for `r = 0, 1, 2`, per node.
#[derive(Default)]
struct Scratch {
    x: [Vec<Complex<f64>>; 3],
}

/// `e^z - 1 - z - z^2 / 2` for `z >= 0` given `ez = e^z`, without cancellation for
/// small `z`, rounded up.
fn third_order_tail(z: f64, ez: f64) -> f64 {
    if z < 0.1 {
        // The series, whose terms decrease fast; bounded above by its first terms
        // times 1.01.
        z * z * z / 6.0 * (1.0 + z / 4.0 + z * z / 20.0) * 1.01
    } else {
        // At least 1.7e-4 of `ez` here: the allowance covers `ez`'s rounding.
        (ez - 1.0 - z - z * z / 2.0) + 8.0 * f64::EPSILON * ez
    }
}

/// `|z|` as `sqrt(re^2 + im^2)`, within two ulps of `hypot` (which guards against
/// overflow at a cost that dominated the exclusion); `hypot` where the squares leave
/// the normal range.
#[inline]
pub(super) fn modulus(z: Complex<f64>) -> f64 {
    let m = z.re * z.re + z.im * z.im;
    if m.is_finite() && m >= f64::MIN_POSITIVE {
        m.sqrt()
    } else {
        z.norm()
    }
}

/// The distance from 0 to the parallelogram `{p + t u + θ v : |t| <= h, |θ| <= k}`.
fn distance_to_parallelogram(
    p: Complex<f64>,
    u: Complex<f64>,
    v: Complex<f64>,
    h: f64,
    k: f64,
) -> f64 {
    let cross = |a: Complex<f64>, b: Complex<f64>| a.re * b.im - a.im * b.re;
    let det = cross(u, v);
    if det != 0.0 {
        let t = cross(-p, v) / det;
        let th = cross(u, -p) / det;
        if t.abs() <= h && th.abs() <= k {
            return 0.0;
        }
    }
    // On the boundary: the nearest point of each edge.
    let edge = |base: Complex<f64>, dir: Complex<f64>, half: f64| {
        let d2 = dir.norm_sqr();
        let x = if d2 > 0.0 {
            (-(base.re * dir.re + base.im * dir.im) / d2).clamp(-half, half)
        } else {
            0.0
        };
        modulus(base + dir * x)
    };
    edge(p + u * h, v, k)
        .min(edge(p - u * h, v, k))
        .min(edge(p + v * k, u, h))
        .min(edge(p - v * k, u, h))
}

/// For one node's roots `ν_i`: `Π (sc - ν_i)`, `Σ y_i`, `Σ y_i^2` and `Σ |y_i|` with
/// `y_i = 1 / (sc - ν_i)`, in four independent lanes (the hot loop of the exclusion:
/// the lanes let the divisions and square roots overlap); the plain loop where a
/// distance leaves the normal range.
fn node_sums(
    sc: Complex<f64>,
    roots: &[Complex<f64>],
) -> (Complex<f64>, Complex<f64>, Complex<f64>, f64) {
    const L: usize = 4;
    let (mut pr, mut pi) = ([1.0; L], [0.0; L]);
    let (mut er, mut ei, mut qr, mut qi, mut sa) =
        ([0.0; L], [0.0; L], [0.0; L], [0.0; L], [0.0; L]);
    let mut normal = true;
    let chunks = roots.chunks_exact(L);
    let rest = chunks.remainder();
    for ch in chunks {
        for l in 0..L {
            let (dr, di) = (sc.re - ch[l].re, sc.im - ch[l].im);
            let (a, b) = (pr[l], pi[l]);
            pr[l] = a * dr - b * di;
            pi[l] = a * di + b * dr;
            let d2 = dr * dr + di * di;
            let inv = 1.0 / d2;
            // Also false for a NaN; `inv` is then at most `1 / MIN_POSITIVE`.
            normal &= d2 >= f64::MIN_POSITIVE;
            let (yr, yi) = (dr * inv, -di * inv);
            er[l] += yr;
            ei[l] += yi;
            qr[l] += yr * yr - yi * yi;
            qi[l] += 2.0 * yr * yi;
            sa[l] += inv.sqrt();
        }
    }
    if !normal {
        return node_sums_plain(sc, roots);
    }
    let mut prod = Complex::new(1.0, 0.0);
    let mut e1 = Complex::new(0.0, 0.0);
    let mut p2 = Complex::new(0.0, 0.0);
    let mut s1 = 0.0;
    for l in 0..L {
        prod *= Complex::new(pr[l], pi[l]);
        e1 += Complex::new(er[l], ei[l]);
        p2 += Complex::new(qr[l], qi[l]);
        s1 += sa[l];
    }
    let (p, e, q, s) = node_sums_plain(sc, rest);
    (prod * p, e1 + e, p2 + q, s1 + s)
}

/// [`node_sums`] in one lane, guarded where a distance leaves the normal range.
fn node_sums_plain(
    sc: Complex<f64>,
    roots: &[Complex<f64>],
) -> (Complex<f64>, Complex<f64>, Complex<f64>, f64) {
    let mut prod = Complex::new(1.0, 0.0);
    let mut e1 = Complex::new(0.0, 0.0);
    let mut p2 = Complex::new(0.0, 0.0);
    let mut s1 = 0.0;
    for z in roots {
        let diff = sc - z;
        prod *= diff;
        let d2 = diff.norm_sqr();
        let inv = d2.recip();
        let y = Complex::new(diff.re * inv, -diff.im * inv);
        e1 += y;
        p2 += y * y;
        s1 += if d2.is_finite() && d2 >= f64::MIN_POSITIVE && inv.is_finite() {
            inv.sqrt()
        } else {
            y.norm()
        };
    }
    (prod, e1, p2, s1)
}

fn test(piece: &Piece, iv: &Interval, (w1, w2): (f64, f64), scratch: &mut Scratch) -> Test {
    let d = piece.x.len();
    let (x1, x2) = piece.strip;
    let hx = (x2 - x1) / 2.0;
    let hw = (w2 - w1) / 2.0;
    let sc = Complex::new((x1 + x2) / 2.0, (w1 + w2) / 2.0);
    let delta = hx.hypot(hw);
    for x in &mut scratch.x {
        x.clear();
    }
    let (mut tail, mut size, mut eigen) = (0.0, 0.0, 0.0);
    // The same at the box centre: the noise floor no finer box gets below.
    let (mut size0, mut eigen0) = (0.0, 0.0);
    let mut n = 0;
    let (mut basis, mut basis0) = (0.0, 0.0);
    for ((roots, lw), rw) in piece.roots.iter().zip(&iv.lw).zip(&iv.rw) {
        let (prod, e1, p2, s1) = node_sums(sc, roots);
        n = roots.len();
        let e2 = (e1 * e1 - p2) * 0.5;
        scratch.x[0].push(prod);
        scratch.x[1].push(prod * e1);
        scratch.x[2].push(prod * e2);
        let q = lw * modulus(prod);
        let z = delta * s1;
        let ez = z.exp();
        tail += q * third_order_tail(z, ez);
        size += q * ez;
        // Each factor's computed root may be off by EIGEN_ERROR:
        // `e^((delta + EIGEN_ERROR) s1) = e^z e^(EIGEN_ERROR s1)`, the second factor
        // bounded by `1 + 2 EIGEN_ERROR s1` while that exponent is below one.
        let ee = EIGEN_ERROR * s1;
        let grow = if ee < 1.0 { 1.0 + 2.0 * ee } else { ee.exp() };
        eigen += q * ee * ez * grow;
        size0 += q;
        eigen0 += q * EIGEN_ERROR * s1;
        // The basis's Taylor coefficients' own rounding (`eigen`'s factor covers
        // the eigenvalues' part of the product's growth).
        let b = rw * modulus(prod);
        basis += b * ez * grow;
        basis0 += b;
    }
    // A_rm = Σ_k T_km W_k X_rk.
    let mut a = [[Complex::new(0.0, 0.0); 2]; 3];
    let (mut speed_rest, mut omega_rest) = (0.0, tail);
    for (r, xr) in scratch.x.iter().enumerate() {
        for (m, hm) in iv.hm.iter().enumerate() {
            let mut sum = Complex::new(0.0, 0.0);
            for (k, xk) in xr.iter().enumerate() {
                sum += xk * iv.tw[k * d + m];
            }
            if m < 2 {
                a[r][m] = sum;
            }
            let norm = modulus(sum) * hm;
            match (r, m) {
                (0, 0) | (0, 1) | (1, 0) => {}
                (0, _) => speed_rest += norm,
                (1, _) => speed_rest += delta * norm,
                _ => omega_rest += delta * delta * norm,
            }
        }
    }
    // The first-order part in the speed `t` and the frequency `θ` (`τ = τr + iθ`),
    // exactly; the strip's width `τr` and everything of higher order bounded.
    let first = distance_to_parallelogram(
        a[0][0],
        a[0][1],
        a[1][0] * Complex::new(0.0, 1.0),
        iv.hm[1],
        hw,
    );
    omega_rest += hx * modulus(a[1][0]);
    let ulps = 8.0 * f64::EPSILON * (n + 2 * d + 4) as f64;
    let rounding = ulps * size + eigen + basis;
    let floor = ulps * size0 + eigen0 + basis0;
    let bound = speed_rest + omega_rest + rounding;
    if first > bound && bound.is_finite() {
        return Test::Excluded(first / bound);
    }
    // Below the noise floor of rounding and eigenvalue errors, finer frequencies do not
    // help: only a narrower speed interval (or a bracket) does.
    let omega_fine = hw <= 4.0 * (hx + EIGEN_ERROR) || modulus(a[0][0]) <= 2.0 * floor;
    // Split the dimension that contributes more: to the linear part when it reaches
    // zero, to the remainder otherwise.
    let (by_speed, by_omega) = if first == 0.0 || first <= 0.5 * bound {
        (iv.hm[1] * modulus(a[0][1]), hw * modulus(a[1][0]))
    } else {
        (speed_rest, omega_rest)
    };
    if by_omega >= by_speed && !omega_fine {
        Test::SplitOmega(first / bound)
    } else {
        Test::SplitSpeed
    }
}

/// A range of frequencies still to exclude, and the width of the box to try first.
type Range = (f64, f64, f64);

/// A speed interval still to do, with the frequency ranges not yet excluded for it.
type Pending = (f64, f64, Vec<Range>);

/// How much wider the next box after an excluded one may be: the square root of the
/// room left (the frequency half of the bound grows about quadratically), at most 2.
fn grow(ratio: f64) -> f64 {
    if ratio.is_finite() {
        ratio.sqrt().clamp(1.0, 2.0)
    } else {
        2.0
    }
}

/// How much narrower the retry of a box that failed is: the square root of the
/// room, between an eighth and a half.
fn shrink(ratio: f64) -> f64 {
    if ratio.is_finite() && ratio > 0.0 {
        ratio.sqrt().clamp(0.125, 0.5)
    } else {
        0.5
    }
}

/// Speed intervals that end as brackets, at most per piece: beyond, the exclusion is
/// at its floor over a range (a root lingering within rounding of the threshold), and
/// the rest of the piece is left to sampling.
const MAX_BRACKETS: usize = 4096;

/// Divides the part `[x1, x2]` of the piece (normalised coordinates) into certified
/// parts, brackets narrower than `bracket_rel` times their upper end, and (when
/// `budget` boxes run out, or [`MAX_BRACKETS`] brackets are reached) uncertified
/// parts, in order of speed.
pub(super) fn exclude(
    piece: &Piece,
    (x1, x2): (f64, f64),
    bracket_rel: f64,
    budget: &mut usize,
) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::new();
    if piece.marginal {
        push_segment(&mut out, piece.speed(x2), Kind::Uncertified);
        return out;
    }
    let mut scratch = Scratch::default();
    // Speed intervals still to do, leftmost last, with the frequency ranges not yet
    // excluded for them.
    let end = x2;
    let mut stack: Vec<Pending> = vec![(x1, x2, vec![(0.0, piece.omega, piece.omega)])];
    let mut brackets = 0;
    while let Some((x1, x2, pending)) = stack.pop() {
        let iv = interval(piece, x1, x2);
        // Each range swept upwards by boxes whose widths follow the test's margins;
        // boxes at the noise floor (that only narrower speeds can exclude) are
        // collected, adjacent ones merged, for the halves of the speed interval.
        let mut failed: Vec<Range> = Vec::new();
        let mut out_of_budget = false;
        'ranges: for (a, b, first) in pending {
            let (mut w, mut step) = (a, first.min(b - a));
            while w < b {
                if *budget == 0 {
                    out_of_budget = true;
                    break 'ranges;
                }
                let mut hi = w + step;
                if hi >= b || b - hi <= 1e-3 * step {
                    hi = b;
                }
                if hi <= w {
                    // The box is narrower than a float's step: left to the halves.
                    failed.push((w, b, b - w));
                    break;
                }
                *budget -= 1;
                match test(piece, &iv, (w, hi), &mut scratch) {
                    Test::Excluded(ratio) => {
                        step = (hi - w) * grow(ratio);
                        w = hi;
                    }
                    Test::SplitOmega(ratio) => step = (hi - w) * shrink(ratio),
                    Test::SplitSpeed => {
                        // Left to the halves of the speed interval; the next box twice
                        // as wide (narrower frequencies would not help here).
                        match failed.last_mut() {
                            Some(last) if last.1 == w => last.1 = hi,
                            _ => failed.push((w, hi, hi - w)),
                        }
                        step = 2.0 * (hi - w);
                        w = hi;
                    }
                }
            }
        }
        let (v1, v2) = (piece.speed(x1), piece.speed(x2));
        // Giving up leaves the rest of the part, up to its end, to sampling (the
        // intervals still on the stack lie between here and there).
        if out_of_budget {
            push_segment(&mut out, piece.speed(end), Kind::Uncertified);
            break;
        }
        if failed.is_empty() {
            push_segment(&mut out, v2, Kind::Certified);
        } else if v2 - v1 <= bracket_rel * v2 || (x2 - x1) <= 4.0 * f64::EPSILON {
            brackets += 1;
            if brackets > MAX_BRACKETS {
                push_segment(&mut out, piece.speed(end), Kind::Uncertified);
                break;
            }
            push_segment(&mut out, v2, Kind::Bracket);
        } else {
            let xm = (x1 + x2) / 2.0;
            stack.push((xm, x2, failed.clone()));
            stack.push((x1, xm, failed));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_sums_in_lanes_agree_with_the_plain_loop() {
        let sc = Complex::new(0.01, 0.7);
        let roots: Vec<Complex<f64>> = (0..11)
            .map(|i| {
                let t = i as f64;
                Complex::new(-0.05 * t - 0.01, (0.37 * t).sin() * 1.3)
            })
            .collect();
        for n in [0, 3, 4, 7, 11] {
            let (p, e, q, s) = node_sums(sc, &roots[..n]);
            let (pp, ee, qq, ss) = node_sums_plain(sc, &roots[..n]);
            let close =
                |a: Complex<f64>, b: Complex<f64>| (a - b).norm() <= 1e-13 * (1.0 + b.norm());
            assert!(
                close(p, pp) && close(e, ee) && close(q, qq),
                "{n}: {p} {pp}"
            );
            assert!((s - ss).abs() <= 1e-13 * (1.0 + ss), "{n}");
        }
        // A root at the centre: the plain loop's sums, whose NaN makes the box's bound
        // not finite (so the box is not excluded).
        let mut at = roots.clone();
        at[5] = sc;
        let (p, _, _, s) = node_sums(sc, &at);
        assert_eq!(p, Complex::new(0.0, 0.0));
        assert!(s.is_nan() && node_sums_plain(sc, &at).3.is_nan());
    }
}
