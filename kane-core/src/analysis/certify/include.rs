//! Root inclusion: no root reaches the threshold strip over an interval of speeds,
//! proved from approximations of the roots themselves, with no sweep over
//! frequencies.
//!
//! Let `p(s, x) = q(s, x) / W(x)` be the piece's interpolated characteristic
//! polynomial made monic (`piece.rs`: degree `n` in `s`, structural zeros divided
//! out, leading coefficient `W(x)` since the nodes' polynomials are monic), and `z_1
//! .. z_n` distinct approximations of its roots. With Weierstrass's corrections
//! `w_i(x) = p(z_i, x) / Π_{j≠i} (z_i - z_j)`, the roots of `p(·, x)` are exactly the
//! eigenvalues of `B(x) = diag(z) - w(x) eᵀ` (its characteristic polynomial is monic
//! of degree `n` and equals `p` at every `z_k`). Gerschgorin's theorem for `D⁻¹ B D`,
//! `D = diag(d)`, puts every root in the union of the discs of centre `z_i - w_i(x)`
//! and radius `|w_i(x)| Σ_{j≠i} d_j / d_i`. With `ŵ_i >= |w_i(x)|` over the interval
//! and `δ_i` the distance of `Re z_i` to the strip, some `d > 0` keeps every disc off
//! the strip (`ŵ_i (1 + Σ_{j≠i} d_j / d_i) < δ_i` for all `i`) if and only if
//!
//! ```text
//! Σ_i ŵ_i / δ_i < 1          (take d_i = ŵ_i / δ_i + η, η small)
//! ```
//!
//! and then no root lies in the strip at any speed of the interval: the number of
//! roots above the threshold is constant there. The roots' separations enter only
//! through the corrections (`Π_{j≠i} (z_i - z_j)`), not as a condition of their own.
//!
//! The approximations may move with the speed: `z_i(t) = z_i + t ζ_i` over `x = xc +
//! t`, `|t| <= h`, with `ζ_i` the root's first-order drift. The same argument holds at
//! every `t` with `δ_i` less `h |Re ζ_i|` and `|Π_{j≠i} (z_i(t) - z_j(t))|` bounded
//! below by `|Π_{j≠i} (z_i - z_j)| Π_{j≠i} (1 - h |ζ_i - ζ_j| / |z_i - z_j|)`; the
//! numerator then loses its first-order term, which matters for a root close to the
//! strip whose drift is along it (a slow oscillation whose frequency changes with the
//! speed).
//!
//! `ŵ_i` bounds `|q(z_i(t), xc + t)| / (W_min |Π_i|)`: from the interpolant in
//! coefficients (`coefficients.rs`, cheap), and where that bound leaves a root too
//! large a share, from the nodes' eigenvalues directly (`product.rs`, after a Newton
//! step in that form). The approximations are refined at each interval's centre by
//! Weierstrass's iteration itself, from those of the previous interval; approximations
//! of nearly equal roots far from the strip are first spread apart ([`spread`]).

use nalgebra::Complex;

use super::coefficients::{Coefficients, Rows, ulps};
use super::exclude::{Kind, interval, modulus};
use super::piece::Piece;
use super::product;

/// The test passes below this sum (the rounding of the sum itself is far smaller).
const PASS: f64 = 0.999;

/// Weierstrass sweeps at most per test, and for the first test of a part (whose
/// roots come from the nearest node).
const SWEEPS: usize = 8;
const FIRST_SWEEPS: usize = 60;

/// Brackets in a run (with no certified part longer than [`LONG`] brackets between
/// them) after which a stretch of the part is left to the exclusion: the test is at
/// its floor (a root lingering within rounding of the strip).
const MAX_RUN: usize = 16;

/// A certified part longer than this many bracket widths ends a run of brackets.
const LONG: f64 = 64.0;

/// Failed tests at most per part beyond twice the passed ones; the rest is then left
/// to the exclusion, which does better where the inclusion keeps failing.
const FAILURES: usize = 12;

/// A part on which the inclusion advances more slowly than this many tests per part
/// (after 64 tests) is left to the exclusion from there.
const SLOW: usize = 2048;

/// Products of differences below this are treated as a double root (the test fails):
/// far above the subnormal range, where the bounds' relative rounding would not hold.
const TINY_PRODUCT: f64 = 1e-250;

/// Approximations closer together than this fraction of their distance to the strip
/// form a cluster (see [`spread`]).
const CLUSTER: f64 = 0.05;

/// A root whose share of the test's sum from the coefficients exceeds this takes the
/// accurate path (`product.rs`) when the sum fails.
const ACCURATE: f64 = 0.02;

/// A following approximation is worth it when its drift over the half-width exceeds
/// this fraction of its distance to the strip.
pub(super) const FOLLOW: f64 = 0.05;

/// Reused buffers of one sweep.
#[derive(Default)]
struct Scratch {
    rows: Rows,
    /// `Π_{j≠i} (z_i - z_j)` per approximation.
    prod: Vec<Complex<f64>>,
    /// Each root's part of the bound.
    roots: Vec<Root>,
}

/// One root's part of the test: the bound on the numerator over the interval, the
/// approximation's drift (zero when it stays put) and its distance to the strip
/// (less the drift's real part).
#[derive(Clone, Copy)]
struct Root {
    num: f64,
    zeta: Complex<f64>,
    delta: f64,
}

impl Root {
    /// Its share of the test's sum, with the weight's minimum and the product of
    /// differences `prod`.
    fn share(&self, wmin: f64, prod: Complex<f64>) -> f64 {
        self.num / (wmin * modulus(prod)) / self.delta
    }
}

/// The distance of `Re z` to the strip `[σ1, σ2]` (0 inside), rounded down.
fn distance(z: Complex<f64>, (s1, s2): (f64, f64)) -> f64 {
    let d = if z.re > s2 {
        z.re - s2
    } else if z.re < s1 {
        s1 - z.re
    } else {
        0.0
    };
    (d - 2.0 * f64::EPSILON * (z.re.abs() + s1.abs().max(s2.abs()))).max(0.0)
}

/// Finite real and imaginary parts.
fn finite(z: Complex<f64>) -> bool {
    z.re.is_finite() && z.im.is_finite()
}

/// `Π_{j≠i} (z_i - z_j)` for every approximation.
fn products(z: &[Complex<f64>], out: &mut Vec<Complex<f64>>) {
    out.clear();
    out.extend((0..z.len()).map(|i| differences(z, i)));
}

/// `Π_{j≠i} (z_i - z_j)`.
fn differences(z: &[Complex<f64>], i: usize) -> Complex<f64> {
    z.iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .fold(Complex::new(1.0, 0.0), |p, (_, zj)| p * (z[i] - zj))
}

/// Weierstrass's iteration (Gauss-Seidel order) on the interpolant at the centre, at
/// most `sweeps` times, until its corrections are far below what the test can use.
fn refine(rows: &Rows, z: &mut [Complex<f64>], strip: (f64, f64), sweeps: usize) {
    let lead = rows.lead();
    let n = z.len();
    for _ in 0..sweeps {
        let mut used = 0.0;
        let mut settled = true;
        for i in 0..n {
            let w = rows.value(z[i]) / (differences(z, i) * lead);
            let size = modulus(w);
            used += size / distance(z[i], strip);
            settled &= size <= 4.0 * f64::EPSILON * modulus(z[i]);
            if finite(w) {
                z[i] -= w;
            }
        }
        if settled || used < 1e-2 {
            break;
        }
    }
}

/// The test on `[x1, x2]` (piece coordinates), refining the approximations `z` at its
/// centre first: `Some(Σ ŵ_i / δ_i)`, a pass when below [`PASS`]; `None` when the
/// bound is not finite (a root in the strip, a double root, an overflow).
fn test(
    piece: &Piece,
    coef: &Coefficients,
    (x1, x2): (f64, f64),
    sweeps: usize,
    z: &mut [Complex<f64>],
    scratch: &mut Scratch,
) -> Option<f64> {
    let (n, d) = (coef.n, coef.d);
    let iv = interval(piece, x1, x2);
    let Scratch { rows, prod, roots } = scratch;
    rows.fill(coef, &iv);
    let lead = rows.lead();
    if !(lead > 0.0 && lead.is_finite()) {
        return None;
    }
    let strip = piece.strip;
    spread(z, strip);
    refine(rows, z, strip, sweeps);
    let pinned = spread(z, strip);
    products(z, prod);
    let ulps = ulps(n, d);
    let wmin = piece.weight(piece.speed(x1)) * (1.0 - ulps);
    let h = iv.hm.get(1).copied().unwrap_or(0.0);
    let moving = |num: f64, zeta: Complex<f64>, dist: f64| Root {
        num,
        zeta,
        delta: dist * (1.0 - 4.0 * f64::EPSILON) - h * zeta.re.abs() * (1.0 + 4.0 * f64::EPSILON),
    };
    let fixed = |num: f64, dist: f64| Root {
        num,
        zeta: Complex::new(0.0, 0.0),
        delta: dist,
    };
    // The better of the two bounds from the coefficients, per root.
    roots.clear();
    for &zi in z.iter() {
        let dist = distance(zi, strip);
        let b = rows.bound(zi, dist, ulps);
        let mut best = fixed(b.fixed, dist);
        if let Some((num, zeta)) = b.moving {
            let m = moving(num, zeta, dist);
            if m.delta > 0.0 && m.num / m.delta < best.num / best.delta {
                best = m;
            }
        }
        roots.push(best);
    }
    // Where the sum fails: the accurate path, roots by decreasing share, until the
    // sum would pass with room.
    let total: f64 = roots
        .iter()
        .zip(prod.iter())
        .map(|(r, p)| r.share(wmin, *p))
        .sum();
    if total.partial_cmp(&PASS) != Some(std::cmp::Ordering::Less) {
        let mut order: Vec<(f64, usize)> =
            (0..n).map(|i| (roots[i].share(wmin, prod[i]), i)).collect();
        order.sort_by(|p, q| q.0.total_cmp(&p.0));
        let tails = product::tails(&iv, d);
        let mut left = total;
        let mut moved = false;
        for (share, i) in order {
            if share <= ACCURATE || left < 0.5 * PASS {
                break;
            }
            let (v, vs, vt) = product::derivatives(piece, &iv, z[i]);
            // A Newton step only where the coefficients' bound is of no use (that
            // bound holds for the approximation as it was).
            let useless = share.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less);
            let mut candidates = Vec::with_capacity(3);
            let mut stepped = false;
            if useless && !pinned[i] {
                let step = v / vs;
                if finite(step) && modulus(step) < 0.1 * distance(z[i], strip) {
                    z[i] -= step;
                    moved = true;
                    stepped = true;
                }
            } else {
                candidates.push(roots[i]);
            }
            let zeta = -vt / vs;
            let zeta = if finite(zeta) {
                zeta
            } else {
                Complex::new(0.0, 0.0)
            };
            let (f, m) = product::bound(piece, &iv, &tails, z[i], zeta, ulps);
            let dist = distance(z[i], strip);
            candidates.push(fixed(f, dist));
            candidates.push(moving(m, zeta, dist));
            let best = candidates
                .into_iter()
                .filter(|c| c.delta > 0.0)
                .min_by(|p, q| (p.num / p.delta).total_cmp(&(q.num / q.delta)));
            match best {
                Some(best) => {
                    left += best.share(wmin, prod[i]) - share;
                    roots[i] = best;
                }
                // The approximation moved and no bound holds for where it is now.
                None if stepped => roots[i].num = f64::INFINITY,
                None => {}
            }
        }
        if moved {
            products(z, prod);
        }
    }
    gerschgorin_sum(roots, z, prod, wmin, h)
}

/// `Σ_i ŵ_i / δ_i` with `ŵ_i` from the numerators and the products of differences,
/// bounded below over the interval for approximations that move; `None` when a
/// product may vanish or a distance is not positive.
fn gerschgorin_sum(
    roots: &[Root],
    z: &[Complex<f64>],
    prod: &[Complex<f64>],
    wmin: f64,
    h: f64,
) -> Option<f64> {
    let n = z.len();
    let mut sum = 0.0;
    for (i, ri) in roots.iter().enumerate() {
        let mut low = modulus(prod[i]) * (1.0 - 8.0 * n as f64 * f64::EPSILON);
        for (j, rj) in roots.iter().enumerate() {
            if j != i && ri.zeta != rj.zeta {
                let f = 1.0
                    - h * modulus(ri.zeta - rj.zeta) / modulus(z[i] - z[j])
                        * (1.0 + 4.0 * f64::EPSILON);
                if f.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                    return None;
                }
                low *= f;
            }
        }
        if low.partial_cmp(&TINY_PRODUCT) == Some(std::cmp::Ordering::Less)
            || low.is_nan()
            || ri.delta.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return None;
        }
        sum += ri.num / (wmin * low) / ri.delta;
    }
    let sum = sum * (1.0 + 4.0 * n as f64 * f64::EPSILON);
    sum.is_finite().then_some(sum)
}

/// Spreads each cluster of approximations (two or more closer together than
/// [`CLUSTER`] times their distance to the strip: nearly equal roots) evenly on a
/// circle about its mean, of a quarter of the mean's distance to the strip (and to
/// the nearest other approximation); returns which were spread. Weierstrass's
/// corrections of approximations of a cluster that moved together are of the size of
/// the motion squared over the roots' separation, however far the cluster is from
/// the strip; spread out, they are about the circle's radius over the cluster's size,
/// and the test needs only that the discs stay off the strip.
fn spread(z: &mut [Complex<f64>], strip: (f64, f64)) -> Vec<bool> {
    let n = z.len();
    let mut pinned = vec![false; n];
    let dist: Vec<f64> = z.iter().map(|w| distance(*w, strip)).collect();
    // Single linkage, by labels.
    let mut label: Vec<usize> = (0..n).collect();
    for i in 0..n {
        for j in i + 1..n {
            if modulus(z[i] - z[j]) < CLUSTER * dist[i].min(dist[j]) {
                let (a, b) = (label[i], label[j]);
                if a != b {
                    label.iter_mut().filter(|l| **l == b).for_each(|l| *l = a);
                }
            }
        }
    }
    for l in 0..n {
        let members: Vec<usize> = (0..n).filter(|&i| label[i] == l).collect();
        let k = members.len();
        if k < 2 {
            continue;
        }
        let c = members.iter().map(|&i| z[i]).sum::<Complex<f64>>() / k as f64;
        let diameter = members
            .iter()
            .map(|&i| modulus(z[i] - c))
            .fold(0.0, f64::max);
        let others = (0..n)
            .filter(|&j| label[j] != l)
            .map(|j| modulus(z[j] - c))
            .fold(f64::INFINITY, f64::min);
        let r = 0.25 * distance(c, strip).min(others);
        if r.partial_cmp(&(4.0 * diameter)) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        for (m, &i) in members.iter().enumerate() {
            let theta = std::f64::consts::PI * (2.0 * m as f64 + 0.5) / k as f64;
            z[i] = c + Complex::new(theta.cos(), theta.sin()) * r;
            pinned[i] = true;
        }
    }
    pinned
}

/// The sum a pass aims the next interval at (see [`grow`]): 0.7 of the pass mark
/// leaves room for the sum's growth being faster than linear, where a failed test
/// costs a test. Against 0.5, the paper's bogie takes 246 tests instead of 281 and
/// 2 000 random bogies and wagons 6 % and 5 % less time, with the same crossings.
const AIM: f64 = 0.7;

/// How much wider the next interval after a pass is: the test's sum grows about
/// linearly with the width, so the width that would have given [`AIM`], at most 2.
fn grow(sum: f64) -> f64 {
    if sum > 0.0 {
        (AIM / sum).clamp(1.0, 2.0)
    } else {
        2.0
    }
}

/// How much narrower the retry of an interval that failed is.
fn shrink(sum: Option<f64>) -> f64 {
    match sum {
        Some(s) if s > 0.0 => (0.5 / s).clamp(0.125, 0.5),
        _ => 0.5,
    }
}

/// Sweeps the part `[x1, x2]` of the piece (coordinates) upwards: certified parts,
/// brackets narrower than `bracket_rel` times their upper speed, and parts left
/// uncertified for the exclusion: a stretch where the test is at its floor
/// ([`MAX_RUN`] brackets in a run; a 64th of the part the first time), a shorter run
/// of two brackets or more once it ends, and the rest of the part at the floor again,
/// once the test is unproductive ([`FAILURES`], [`SLOW`]) or `max_tests` are spent.
/// Returns the parts' upper ends (coordinates) with their kinds, and the tests made.
pub(super) fn sweep(
    piece: &Piece,
    coef: &Coefficients,
    (x1, x2): (f64, f64),
    bracket_rel: f64,
    max_tests: usize,
) -> (Vec<(f64, Kind)>, usize) {
    let mut out: Vec<(f64, Kind)> = Vec::new();
    let push = |out: &mut Vec<(f64, Kind)>, x: f64, kind: Kind| match out.last_mut() {
        Some(last) if last.1 == kind => last.0 = x,
        _ => out.push((x, kind)),
    };
    let half = (piece.b - piece.a) / 2.0;
    // The roots of the node nearest the part's start.
    let near = piece
        .x
        .iter()
        .enumerate()
        .min_by(|p, q| (p.1 - x1).abs().total_cmp(&(q.1 - x1).abs()))
        .map_or(0, |(k, _)| k);
    let mut z = piece.roots[near].clone();
    let mut scratch = Scratch::default();
    let (mut x, mut width) = (x1, x2 - x1);
    let mut tests = 0;
    // The brackets since the last long certified part: how many, and where the
    // parts found stood at the first of them.
    let mut run = 0;
    let mut run_from = (0, x1);
    let mut sweeps = FIRST_SWEEPS;
    let handed = (x2 - x1) / 64.0;
    let mut floors = 0;
    let (mut passes, mut failures) = (0usize, 0usize);
    // Back to where the current run of brackets began (at the test's floor, they
    // are the exclusion's to decide).
    let back = |out: &mut Vec<(f64, Kind)>, run: usize, from: (usize, f64), x: f64| {
        if run > 0 {
            out.truncate(from.0);
            from.1
        } else {
            x
        }
    };
    while x < x2 {
        // Never narrower than a bracket.
        let bracket = 0.99 * bracket_rel * piece.speed(x) / half;
        let width_now = width.max(bracket);
        let mut hi = x + width_now;
        if hi >= x2 || x2 - hi <= 1e-3 * width_now {
            hi = x2;
        }
        if hi <= x {
            hi = x2.min(x + 4.0 * f64::EPSILON * (1.0 + x.abs()));
        }
        let slow = tests >= 64 && (x - x1) / (x2 - x1) < tests as f64 / SLOW as f64;
        let diverged = z.iter().any(|w| !(w.re.is_finite() && w.im.is_finite()));
        if tests >= max_tests || failures > FAILURES + 2 * passes || slow || diverged {
            // Unproductive here (or the iteration diverged): the rest to the
            // exclusion.
            back(&mut out, run, run_from, x);
            push(&mut out, x2, Kind::Uncertified);
            break;
        }
        tests += 1;
        let sum = test(piece, coef, (x, hi), sweeps, &mut z, &mut scratch);
        sweeps = SWEEPS;
        match sum {
            Some(s) if s < PASS => {
                passes += 1;
                if hi - x > LONG * bracket {
                    hand_back(&mut out, run, run_from);
                    run = 0;
                }
                push(&mut out, hi, Kind::Certified);
                width = (hi - x) * grow(s);
                x = hi;
            }
            _ => {
                failures += 1;
                let (v1, v2) = (piece.speed(x), piece.speed(hi));
                if v2 - v1 <= bracket_rel * v2 || hi - x <= 4.0 * f64::EPSILON {
                    if run == 0 {
                        run_from = (out.len(), x);
                    }
                    run += 1;
                    if run > MAX_RUN {
                        // At the floor: from the run's start, a stretch to the
                        // exclusion and the inclusion tried again after it; the
                        // second time, the rest of the part.
                        let from = back(&mut out, run, run_from, x);
                        let end = if floors == 0 {
                            (from + handed).min(x2).max(hi)
                        } else {
                            x2
                        };
                        floors += 1;
                        push(&mut out, end, Kind::Uncertified);
                        x = end;
                        run = 0;
                        width = handed;
                        sweeps = FIRST_SWEEPS;
                        continue;
                    }
                    push(&mut out, hi, Kind::Bracket);
                    x = hi;
                } else {
                    width = (hi - x) * shrink(sum);
                }
            }
        }
    }
    hand_back(&mut out, run, run_from);
    (out, tests)
}

/// A run of `run` brackets that ended (short certified parts between them, the
/// first at `from`) handed to the exclusion, from its first bracket's start to its
/// last one's end: a stretch where the test was at its floor. (Kept as brackets, it
/// would leave each of them unresolved; merged into one, it would lose crossings
/// between them.)
fn hand_back(out: &mut Vec<(f64, Kind)>, run: usize, (at, _): (usize, f64)) {
    if run < 2 {
        return;
    }
    if let Some(last) = out.iter().rposition(|p| p.1 == Kind::Bracket)
        && last >= at
    {
        let end = out[last].0;
        let tail: Vec<(f64, Kind)> = out.split_off(last + 1);
        out.truncate(at);
        match out.last_mut() {
            Some(prev) if prev.1 == Kind::Uncertified => prev.0 = end,
            _ => out.push((end, Kind::Uncertified)),
        }
        out.extend(tail);
    }
}

#[cfg(test)]
mod tests {
    use super::super::piece::test_piece;
    use super::*;
    use nalgebra::DMatrix;

    /// Two oscillators with roots `a(v) ± i` and `a(v) + δ ± i`, `a(v) = k (v - 2)`,
    /// made non-normal by a fixed similarity, plus a fast damped pair whose
    /// frequency changes with the speed (not linearly, so that a root's drift is not
    /// its whole motion): nearly equal roots that cross the imaginary
    /// axis at `v = 2` and `v = 2 - δ / k`.
    const K: f64 = 1e-3;

    fn model(v: f64, delta: f64) -> DMatrix<f64> {
        let a1 = K * (v - 2.0);
        let a2 = a1 + delta;
        let (c, w) = (-3.0, 4.0 + 0.3 * v * v);
        #[rustfmt::skip]
        let d = DMatrix::from_row_slice(6, 6, &[
            a1, -1.0, 0.0, 0.0, 0.0, 0.0,
            1.0, a1, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, a2, -1.0, 0.0, 0.0,
            0.0, 0.0, 1.0, a2, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, c, -w,
            0.0, 0.0, 0.0, 0.0, w, c,
        ]);
        #[rustfmt::skip]
        let s = DMatrix::from_row_slice(6, 6, &[
            1.0, 0.3, 0.2, 0.0, 0.1, 0.0,
            0.0, 1.0, 0.5, 0.1, 0.0, 0.2,
            0.2, 0.0, 1.0, 0.4, 0.0, 0.0,
            0.0, 0.1, 0.0, 1.0, 0.3, 0.0,
            0.1, 0.0, 0.0, 0.2, 1.0, 0.1,
            0.0, 0.2, 0.1, 0.0, 0.0, 1.0,
        ]);
        let si = s.clone().try_inverse().expect("regular");
        &s * d * si
    }

    fn piece_of(delta: f64, range: (f64, f64)) -> Piece {
        // Degree 2 in `v` per oscillator, 4 for the fast pair: 8 in the
        // characteristic polynomial.
        test_piece(|v| model(v, delta), range, (0, 8))
    }

    #[test]
    fn nearly_equal_roots_are_certified_apart_from_their_crossings() {
        let delta = 1e-7;
        let crossings = [2.0 - delta / K, 2.0];
        let piece = piece_of(delta, (1.5, 3.0));
        let coef = Coefficients::of(&piece).expect("coefficients");
        let bracket_rel = 1e-6;
        let (parts, tests) = sweep(&piece, &coef, (-1.0, 1.0), bracket_rel, 4096);
        assert!(tests < 1000, "{tests}");
        let mut from = piece.a;
        let mut left = 0.0;
        for &(x, kind) in &parts {
            let to = piece.speed(x);
            let inside = crossings.iter().filter(|&&c| c > from && c <= to).count();
            match kind {
                Kind::Certified => assert_eq!(inside, 0, "[{from}, {to}]"),
                Kind::Bracket | Kind::Uncertified => left += to - from,
            }
            from = to;
        }
        assert_eq!(from, piece.b);
        // Between the crossings both roots lie within `δ` of the axis: the test's
        // floor there, the run of brackets and a 64th of the part after it left to
        // the exclusion. Everything else is certified.
        let between = crossings[1] - crossings[0];
        let stretch = (piece.b - piece.a) / 64.0;
        assert!(left <= stretch + 100.0 * between, "{left}");
    }

    /// `q(s, x)` from the nodes' eigenvalues (the interpolant itself).
    fn interpolant(piece: &Piece, x: f64, s: Complex<f64>) -> Complex<f64> {
        let mut basis = Vec::new();
        piece.basis(x, &mut basis);
        basis
            .iter()
            .zip(&piece.w)
            .zip(&piece.roots)
            .map(|((l, w), roots)| roots.iter().map(|z| s - z).product::<Complex<f64>>() * (l * w))
            .sum()
    }

    #[test]
    fn every_bound_holds_over_its_interval() {
        // At every root's approximation and for a few widths, each bound (cheap and
        // accurate, fixed and following the drift) is at least the interpolant's
        // modulus at 41 speeds of the interval, the moving point taken along.
        let piece = piece_of(1e-3, (1.5, 3.0));
        let coef = Coefficients::of(&piece).expect("coefficients");
        let (n, d) = (coef.n, coef.d);
        let ulps = ulps(n, d);
        let mut rows = Rows::default();
        for (xc, h) in [(-0.3, 0.2), (0.1, 0.05), (0.6, 0.01)] {
            let iv = interval(&piece, xc - h, xc + h);
            rows.fill(&coef, &iv);
            let tails = product::tails(&iv, d);
            let mut z = piece.roots[0].clone();
            refine(&rows, &mut z, piece.strip, FIRST_SWEEPS);
            // Approximations a little off, as the test's are.
            for (i, zi) in z.iter_mut().enumerate() {
                *zi += Complex::new(1e-9 * i as f64, -2e-9);
            }
            let mut checked = 0;
            for &zi in &z {
                let b = rows.bound(zi, 1e-12, ulps);
                let (_, vs, vt) = product::derivatives(&piece, &iv, zi);
                let zeta_p = -vt / vs;
                let (pf, pm) = product::bound(&piece, &iv, &tails, zi, zeta_p, ulps);
                let mut cases = vec![
                    (b.fixed, Complex::new(0.0, 0.0)),
                    (pf, Complex::new(0.0, 0.0)),
                    (pm, zeta_p),
                ];
                if let Some((m, zeta)) = b.moving {
                    cases.push((m, zeta));
                }
                for (bound, zeta) in cases {
                    for j in 0..=40 {
                        let t = h * (j as f64 / 20.0 - 1.0);
                        let q = interpolant(&piece, xc + t, zi + zeta * t).norm();
                        assert!(q <= bound, "x {} z {zi} zeta {zeta}: {q} > {bound}", xc + t);
                    }
                    checked += 1;
                }
            }
            assert!(checked >= 3 * n, "{checked}");
        }
    }

    #[test]
    fn a_pass_keeps_the_roots_off_the_strip() {
        // Random monic polynomials with known roots; approximations off by up to a
        // tenth of each root's distance to a strip around zero. Where the sum passes,
        // no root may be inside the strip; roots inside it make it fail.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rand = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let strip = (-1e-3, 1e-3);
        let (mut passed, mut failed_inside) = (0, 0);
        for case in 0..400 {
            let n = 2 + case % 7;
            let mut roots: Vec<Complex<f64>> = (0..n)
                .map(|_| Complex::new(rand() * 2.0 - 1.5, rand() * 3.0 - 1.5))
                .collect();
            let mut z: Vec<Complex<f64>> = roots
                .iter()
                .map(|r| {
                    let e = 0.2 * rand() * (r.re.abs() + 1e-3);
                    r + Complex::new(e * (rand() - 0.5), e * (rand() - 0.5))
                })
                .collect();
            if case % 2 == 1 {
                // A root inside the strip, its approximation outside it.
                roots[0].re = 1e-3 * (2.0 * rand() - 1.0);
                let side = if rand() < 0.5 { -1.0 } else { 1.0 };
                z[0] = roots[0] + Complex::new(side * (2e-3 + 0.05 * rand()), 1e-3 * rand());
            }
            let inside = roots.iter().any(|r| r.re >= strip.0 && r.re <= strip.1);
            let p = |s: Complex<f64>| roots.iter().map(|r| s - r).product::<Complex<f64>>();
            let mut prod = Vec::new();
            products(&z, &mut prod);
            let rs: Vec<Root> = z
                .iter()
                .map(|&zi| Root {
                    num: p(zi).norm() * (1.0 + 1e-12),
                    zeta: Complex::new(0.0, 0.0),
                    delta: distance(zi, strip),
                })
                .collect();
            match gerschgorin_sum(&rs, &z, &prod, 1.0, 0.0) {
                Some(s) if s < PASS => {
                    passed += 1;
                    assert!(!inside, "case {case}: {roots:?}");
                }
                _ => failed_inside += usize::from(inside),
            }
        }
        assert!(
            passed > 100 && failed_inside > 0,
            "{passed} {failed_inside}"
        );
    }

    #[test]
    fn clusters_far_from_the_strip_are_spread_and_others_kept() {
        let strip = (-1e-6, 1e-6);
        let mut z = vec![
            Complex::new(-1.0, 0.5),
            Complex::new(-1.0 + 1e-9, 0.5),
            Complex::new(-1e-3, 0.2),
            Complex::new(-1e-3 + 1e-9, 0.2),
            Complex::new(-2.0, 0.0),
        ];
        let before = z.clone();
        let pinned = spread(&mut z, strip);
        assert_eq!(pinned, [true, true, true, true, false]);
        // The far pair on a circle of a quarter of its distance about its mean.
        let c = (before[0] + before[1]) / 2.0;
        assert!(((z[0] - c).norm() - 0.25 * distance(c, strip)).abs() < 1e-12);
        assert!((z[0] + z[1] - before[0] - before[1]).norm() < 1e-12);
        assert_eq!(z[4], before[4]);
        // A pair closer to the strip than it is wide is no cluster.
        let mut near = vec![Complex::new(-1e-3, 0.2), Complex::new(-1e-3, 0.2001)];
        assert_eq!(spread(&mut near, strip), [false, false]);
    }
}
