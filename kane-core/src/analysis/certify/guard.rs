//! The one-dimensional guard: crossings of the threshold line located as the real
//! zeros, in the speed, of two polynomials, with no search over frequencies.
//!
//! Let `P(s) = q(s + σ, x)` be the piece's interpolated characteristic polynomial
//! (see `piece.rs`: degree `m` in `s`, degree `D - 1` in the speed coordinate `x`)
//! shifted to a line `Re s = σ`. A root reaches that line at `x` only if
//!
//! * `g0(x) = P(0)` vanishes (a real root at `σ`), or
//! * `g1(x) = Δ_{m-1}(P)` vanishes: the Hurwitz determinant of order `m - 1`, equal by
//!   Orlando's formula to `± q_0^(m-1) Π_{i<j} (μ_i + μ_j)` over the shifted roots, so
//!   zero whenever a pair `σ ± iω` is a root.
//!
//! Both are polynomials in `x` (of degrees `D - 1` and `(m - 1)(D - 1)`), evaluated
//! from the coefficients at the nodes in midpoint-radius arithmetic that carries
//! every rounding (`ball.rs`), and the coefficients' own radii: the balls of the node
//! matrices' polynomials ([`Guard::of_coefficients`]) or the eigenvalues' error
//! allowance ([`Guard::of`]), once per piece at the
//! `N + 1` Chebyshev points; anywhere else each guard is the interpolant of those
//! balls (with the interpolation's rounding bounded). On the piece, the samples give
//! Bernstein coefficients `β` of a polynomial within `E` of the guard (the Lebesgue
//! constant times the largest residual at the points). A guard has no zero on an
//! interval when every `β_k` has one sign beyond `E` (the convex hull), and exactly
//! one simple zero when its ends have opposite signs beyond `E` and the differences
//! `Δβ` keep one sign with `N/2 min |Δβ| > N^2 E` (the error's slope by Markov's
//! inequality); that zero is then located by the Illinois method on the balls'
//! centres and confirmed by the balls' signs around it (bisected on the balls where
//! that fails) to a bracket. Anything else splits the interval at its geometric
//! middle speed, by de Casteljau's algorithm on `β` (the same polynomial, so `E`
//! still bounds the error, plus the subdivision's rounding), and an interval the
//! guard cannot decide (a guard within its error over it, a double zero) is left to
//! the two-dimensional exclusion (`exclude.rs`).
//!
//! The threshold is a strip `[σ1, σ2]` (it follows the spectral scale); the guards
//! are taken at both edges, so on an interval where none vanishes the number of roots
//! inside the strip is constant, and it is checked to be zero at the interval's
//! midpoint by Routh counts at both edges. The two edges' guards of one kind share a
//! Bernstein form: the lower edge's, with its bound widened by a bound on their
//! difference ([`Guard::both_edges`]), so each verdict and subdivision serves both,
//! and only the zeros are narrowed edge by edge; where that leaves a part undecided,
//! the piece is decided again with a form per guard.

use super::ball::{Ball, determinant};
use super::exclude::{EIGEN_ERROR, Kind};
use super::piece::Piece;
use crate::analysis::illinois::illinois;
use crate::analysis::spare;
use nalgebra::{Complex, DMatrix};
use std::cell::RefCell;
use std::ops::{Add, Mul, Sub};
use std::rc::Rc;

/// What the guard made of a part of the piece (normalised coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Part {
    /// No root in the threshold strip at any speed of `[x1, x2]`; with the number of
    /// roots above it there, where Routh counts on the balls decided it.
    Certified(f64, f64, Option<usize>),
    /// A zero of a guard inside, or a root inside the strip; narrower than the
    /// bracket width.
    Bracket(f64, f64),
    /// Left to the exclusion.
    Undecided(f64, f64),
}

impl Part {
    /// The part's ends (normalised coordinates).
    pub fn ends(&self) -> (f64, f64) {
        match *self {
            Part::Certified(a, b, _) | Part::Bracket(a, b) | Part::Undecided(a, b) => (a, b),
        }
    }

    /// What it is as a segment of the range; `None` when undecided.
    pub fn kind(&self) -> Option<Kind> {
        match self {
            Part::Certified(..) => Some(Kind::Certified),
            Part::Bracket(..) => Some(Kind::Bracket),
            Part::Undecided(..) => None,
        }
    }
}

/// Intervals narrower than this (relative to their upper speed) are not split further.
const FINEST: f64 = 1e-5;

/// Secant steps at most in [`Guard::crossing`] (each two evaluations).
const STEPS: usize = 12;

/// Levels of splitting at most below a piece.
const MAX_DEPTH: usize = 40;

/// A guard whose error bound exceeds this fraction of its values on an interval is
/// too ill-conditioned there (the Hurwitz determinant of a stiff polynomial loses
/// digits to cancellation): splitting would not help, and the interval is left to the
/// exclusion at once.
const NOISY: f64 = 1e-3;

/// A guard's verdict on one interval.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Verdict {
    NoZero,
    /// Exactly one simple zero; the guard's sign at the interval's lower end.
    OneZero(i8),
    Unknown,
}

/// Up to `C` coefficients, held inline (a form is split and copied often; no
/// allocation). `C` is [`SMALL`] for guards of degree below it (the forms are then
/// copied at a third of the size), else `MAX_DEGREE + 1`.
#[derive(Clone, Copy)]
struct Coefs<const C: usize> {
    a: [f64; C],
    len: usize,
}

/// The inline capacity of the forms of guards of low degree (the paper's wheelset's
/// is 12).
const SMALL: usize = 16;

/// The inline capacity of every other form.
const LARGE: usize = MAX_DEGREE + 1;

impl<const C: usize> Coefs<C> {
    /// `len` zeros (at most `C`).
    fn zeros(len: usize) -> Coefs<C> {
        Coefs {
            a: [0.0; C],
            len: len.min(C),
        }
    }

    /// The coefficients `x` (at most `C` of them: more are dropped).
    #[cfg(test)]
    fn of(x: &[f64]) -> Coefs<C> {
        let mut c = Coefs::zeros(x.len());
        let len = c.len;
        c.copy_from_slice(&x[..len]);
        c
    }
}

impl<const C: usize> std::ops::Deref for Coefs<C> {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.a[..self.len]
    }
}

impl<const C: usize> std::ops::DerefMut for Coefs<C> {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.a[..self.len]
    }
}

impl<const C: usize> std::fmt::Debug for Coefs<C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

/// A guard on an interval `x = xc + h t`, `t` in `[-1, 1]`: the Bernstein
/// coefficients (in `u = (t + 1) / 2`) of a polynomial `p` with `|g - p| <= e` there.
#[derive(Clone, Copy, Debug)]
struct Form<const C: usize> {
    beta: Coefs<C>,
    e: f64,
}

impl<const C: usize> Form<C> {
    /// The forms on `[0, u]` and `[u, 1]` of the interval (in `u`), by de Casteljau's
    /// algorithm: the same polynomial `p` restricted, so `e` still bounds `|g - p|`,
    /// plus the subdivision's rounding: each level's `a + u (b - a)` is within `5 ε`
    /// of the largest coefficient (the difference, the product and the sum rounded),
    /// and convex combinations carry earlier levels' errors without growth.
    fn split(&self, u: f64) -> (Form<C>, Form<C>) {
        let n1 = self.beta.len();
        // In place: after level `L`, `right[n1 - 1 - L]` is final (the right half's
        // coefficient), and `right[0]` the left half's `L`-th.
        let mut right = self.beta;
        let mut left = self.beta;
        let big = self.largest();
        for level in 0..n1 {
            left[level] = right[0];
            for j in 0..n1 - 1 - level {
                right[j] += u * (right[j + 1] - right[j]);
            }
        }
        // Relative rounding, and the absolute rounding of results below the normal
        // range; a coefficient that overflowed leaves the form undecidable.
        let e = (self.e + 6.0 * n1 as f64 * f64::EPSILON * big + TINY * (n1 * n1) as f64)
            * (1.0 + 4.0 * f64::EPSILON);
        let finite = |b: &Coefs<C>| b.iter().all(|x| x.is_finite());
        let e = if finite(&left) && finite(&right) {
            e
        } else {
            f64::INFINITY
        };
        (Form { beta: left, e }, Form { beta: right, e })
    }

    /// The largest modulus of the coefficients.
    fn largest(&self) -> f64 {
        self.beta.iter().fold(0.0f64, |m, b| m.max(b.abs()))
    }

    /// True when the error bound is too large against the polynomial's coefficients
    /// for the guard to decide anything (see [`NOISY`]).
    fn noisy(&self) -> bool {
        let big = self.largest();
        // Not `e <= NOISY big` (a NaN bound is noisy too).
        !matches!(
            self.e.partial_cmp(&(NOISY * big)),
            Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
        )
    }
}

/// Bounds the absolute rounding error of an operation whose result is below the
/// normal range (at most half the smallest subnormal): the smallest normal number,
/// larger than needed but itself normal, since arithmetic on subnormal operands
/// takes a slow path on common processors (it was a third of the subdivision's time).
const TINY: f64 = f64::MIN_POSITIVE;

/// Guards of a higher degree in the speed are not tried: the Bernstein collocation
/// matrix at the Chebyshev points grows ill-conditioned (about `2^N`), and models
/// with that many roots have Hurwitz determinants without digits left anyway (the
/// bogie's, degree 88, loses them all at low speed).
const MAX_DEGREE: usize = 48;

/// What [`Guard::of`] made of a piece.
pub(super) enum Made {
    /// No root at all (every root structural zero): nothing can cross.
    NoRoots,
    /// The guard's degree is above [`MAX_DEGREE`]: the piece is left to the exclusion.
    TooHigh,
    /// The guards.
    Ready(Guard),
}

/// The guards of one piece.
pub(super) struct Guard {
    /// Degree in `s` (structural zeros divided out).
    m: usize,
    /// Nodes.
    d: usize,
    /// Degree of the highest guard in `x`.
    n: usize,
    /// Per strip edge: the coefficients of `Q_k(s + σ)` at node `k`, `k * (m + 1) + j`
    /// (descending powers), and their error bounds.
    coef: [Vec<f64>; 2],
    err: [Vec<f64>; 2],
    /// The points, weights and Bernstein tables of degree `N`.
    tables: Rc<Tables>,
}

/// What depends on the guard's degree `N` only (computed once per degree and thread).
struct Tables {
    /// The Chebyshev points `cos(π (2i + 1) / (2 (N + 1)))`.
    points: Vec<f64>,
    /// `1 / Π_{j≠i} (t_i - t_j)`, the points' barycentric weights.
    weights: Vec<f64>,
    /// The Bernstein basis of degree `N` on `[-1, 1]` at the points, column-major
    /// (`k * (N + 1) + i` for point `i`, basis polynomial `k`).
    colloc: Vec<f64>,
    /// Its inverse (values at the points to Bernstein coefficients, approximately),
    /// column-major.
    inverse: Vec<f64>,
    /// Bound on the Lebesgue constant of the `N + 1` points.
    lebesgue: f64,
}

thread_local! {
    static TABLES: RefCell<Vec<(usize, Rc<Tables>)>> = const { RefCell::new(Vec::new()) };
}

impl Tables {
    /// The tables of degree `n`, from the thread's cache; `None` when the collocation
    /// matrix cannot be inverted.
    fn of(n: usize) -> Option<Rc<Tables>> {
        let cached =
            TABLES.with_borrow(|c| c.iter().find(|(k, _)| *k == n).map(|(_, t)| t.clone()));
        if cached.is_some() {
            return cached;
        }
        let points: Vec<f64> = (0..=n)
            .map(|i| ((2 * i + 1) as f64 * std::f64::consts::PI / (2 * (n + 1)) as f64).cos())
            .collect();
        let colloc = DMatrix::from_fn(n + 1, n + 1, |i, k| {
            bernstein(n, k, (points[i] + 1.0) / 2.0)
        });
        let inverse = colloc.clone().try_inverse()?;
        let column_major = |m: &DMatrix<f64>| -> Vec<f64> { m.as_slice().to_vec() };
        let weights = (0..=n)
            .map(|i| {
                let p: f64 = (0..=n)
                    .filter(|&j| j != i)
                    .map(|j| points[i] - points[j])
                    .product();
                1.0 / p
            })
            .collect();
        let t = Rc::new(Tables {
            colloc: column_major(&colloc),
            inverse: column_major(&inverse),
            weights,
            points,
            lebesgue: 2.0 / std::f64::consts::PI * ((n + 1) as f64).ln() + 1.0,
        });
        TABLES.with_borrow_mut(|c| {
            if c.len() >= 8 {
                c.remove(0);
            }
            c.push((n, t.clone()));
        });
        Some(t)
    }
}

/// The guards sampled at the piece's Chebyshev points: between them, each is known
/// as the interpolant of these balls (exactly, up to the balls' radii).
struct Sampled {
    vals: [Vec<Ball>; 4],
}

/// The Bernstein polynomial `C(n, k) u^k (1 - u)^(n - k)`.
fn bernstein(n: usize, k: usize, u: f64) -> f64 {
    let mut c = 1.0;
    for j in 0..k {
        c = c * (n - j) as f64 / (j + 1) as f64;
    }
    c * u.powi(k as i32) * (1.0 - u).powi((n - k) as i32)
}

/// `g1`: the Hurwitz determinant of order `m - 1` of the degree-`m` polynomial with
/// coefficients `a` (descending), an unbounded ball when elimination cannot decide a
/// pivot. Orders up to 3 by their expansions (division-free, so no pivot to decide,
/// and a third of the elimination's work): `a1`, `a1 a2 - a0 a3` and
/// `a1 (a2 a3 - a1 a4) - a0 a3²`.
fn hurwitz(a: &[Ball], h: &mut Vec<Ball>) -> Ball {
    if let Some(low) = hurwitz_expansion(a, Ball::exact(1.0)) {
        return low;
    }
    let m = a.len() - 1;
    let k = m - 1;
    h.clear();
    for i in 0..k {
        for j in 0..k {
            let t = 2 * j + 1;
            h.push(if t >= i && t - i <= m {
                a[t - i]
            } else {
                Ball::exact(0.0)
            });
        }
    }
    determinant(h, k).unwrap_or(Ball::new(0.0, f64::INFINITY))
}

/// The Hurwitz determinant of order `m - 1 <= 3` of the coefficients `a` by its
/// division-free expansion (`one` the arithmetic's unit, for order 0); `None` above
/// order 3. In balls or in floating point: a ball's centre is the floating-point
/// result on its operands' centres, so both give the same centre.
fn hurwitz_expansion<T>(a: &[T], one: T) -> Option<T>
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
{
    match (a.len() - 1).saturating_sub(1) {
        0 => Some(one),
        1 => Some(a[1]),
        2 => Some(a[1] * a[2] - a[0] * a[3]),
        3 => Some(a[1] * (a[2] * a[3] - a[1] * a[4]) - a[0] * (a[3] * a[3])),
        _ => None,
    }
}

/// The centre of [`hurwitz`] of the coefficients' centres `a`: orders up to 3 by the
/// same expansion in floating point, higher ones by the elimination on exact balls.
fn hurwitz_centre(a: &[f64], h: &mut Vec<Ball>) -> f64 {
    hurwitz_expansion(a, 1.0).unwrap_or_else(|| {
        let balls: Vec<Ball> = a.iter().map(|&c| Ball::exact(c)).collect();
        hurwitz(&balls, h).c
    })
}

/// Coefficients of `Π (s - z_i)` (descending, real parts) into `out`.
fn expand(roots: &[Complex<f64>], out: &mut Vec<Complex<f64>>) {
    out.clear();
    out.push(Complex::new(1.0, 0.0));
    for z in roots {
        out.push(Complex::new(0.0, 0.0));
        for j in (1..out.len()).rev() {
            let prev = out[j - 1];
            out[j] -= prev * z;
        }
    }
}

/// Coefficients of `Π (s + r_i)` for `r_i >= 0`, rounded up.
fn expand_abs(r: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.push(1.0);
    for &ri in r {
        out.push(0.0);
        for j in (1..out.len()).rev() {
            out[j] += out[j - 1] * ri;
        }
    }
    let up = 1.0 + 4.0 * (r.len() + 1) as f64 * f64::EPSILON;
    out.iter_mut().for_each(|c| *c *= up);
}

/// The degree in the speed coordinate of the highest guard of a polynomial of degree
/// `m` in `s` interpolated on `d` nodes.
pub(super) fn degree(m: usize, d: usize) -> usize {
    if m >= 2 { (m - 1) * (d - 1) } else { d - 1 }
}

/// True when a guard of that degree is tried (see [`MAX_DEGREE`]).
pub(super) fn tried(m: usize, d: usize) -> bool {
    degree(m, d) <= MAX_DEGREE
}

/// What the guard of a degree-`m` polynomial on `d` nodes is when there is none to
/// build (no root, or a degree not tried).
fn unbuilt(m: usize, d: usize) -> Option<Made> {
    if m == 0 {
        Some(Made::NoRoots)
    } else if !tried(m, d) {
        Some(Made::TooHigh)
    } else {
        None
    }
}

/// Per strip edge, empty buffers for the node coefficients and their error bounds.
#[allow(clippy::type_complexity)]
fn buffers(m: usize, d: usize) -> ([Vec<f64>; 2], [Vec<f64>; 2]) {
    let len = d * (m + 1);
    let two = || [Vec::with_capacity(len), Vec::with_capacity(len)];
    (two(), two())
}

/// `P(s) = Q(s + σ)` in place (descending coefficients), by repeated synthetic
/// division: in balls, or in floating point on their centres (the same centres).
fn shift<T>(b: &mut [T], sigma: T)
where
    T: Copy + Add<Output = T> + Mul<Output = T>,
{
    let m = b.len() - 1;
    for i in 0..m {
        for j in 1..=m - i {
            b[j] = b[j] + sigma * b[j - 1];
        }
    }
}

impl Guard {
    /// The guards of a piece that is not marginal, from its node eigenvalues.
    pub fn of(piece: &Piece) -> Made {
        let d = piece.x.len();
        let m = piece.roots.first().map_or(0, Vec::len);
        if let Some(made) = unbuilt(m, d) {
            return made;
        }
        let (mut coef, mut err) = buffers(m, d);
        let (mut c, mut shifted) = (Vec::new(), Vec::new());
        let (mut lo, mut hi, mut mods) = (Vec::new(), Vec::new(), Vec::new());
        let edges = [piece.strip.0, piece.strip.1];
        let gamma = 8.0 * (m + 2) as f64 * f64::EPSILON;
        for (e, &sigma) in edges.iter().enumerate() {
            for (roots, &w) in piece.roots.iter().zip(&piece.w) {
                shifted.clear();
                shifted.extend(roots.iter().map(|z| z - sigma));
                expand(&shifted, &mut c);
                mods.clear();
                mods.extend(shifted.iter().map(|z| z.norm()));
                expand_abs(&mods, &mut lo);
                mods.iter_mut().for_each(|r| *r += EIGEN_ERROR);
                expand_abs(&mods, &mut hi);
                for j in 0..=m {
                    coef[e].push(c[j].re * w);
                    // Roots off by EIGEN_ERROR each, the rounding of the expansion,
                    // and the imaginary residue of a conjugate pair's product.
                    let bound = (hi[j] - lo[j]) + gamma * hi[j] + c[j].im.abs();
                    err[e].push(bound * w * (1.0 + 4.0 * f64::EPSILON));
                }
            }
        }
        Guard::ready(m, d, coef, err)
    }

    /// The guards of a piece from its node polynomials' balls ([`Piece::light`]): no
    /// eigenvalue allowance, the balls' radii instead, with the weights' rounding
    /// (`(|jlo| + 4) ε` relative) and the node speeds': each matrix is evaluated at the
    /// rounded speed, within `δ = 4 ε max(|a|, |b|) / half` of its node in the piece's
    /// coordinate, so each interpolated value is off by at most `δ` times the
    /// interpolant's slope, at most `(D - 1)^2 Λ max_k |value_k|` by Markov's and
    /// Lebesgue's inequalities.
    pub fn of_coefficients(piece: &Piece) -> Made {
        let d = piece.x.len();
        let m = piece.coefficients.first().map_or(0, |c| c.len() - 1);
        if let Some(made) = unbuilt(m, d) {
            return made;
        }
        let (mut coef, mut err) = buffers(m, d);
        let rel = f64::from(piece.jlo.unsigned_abs() + 4) * f64::EPSILON;
        let half = 0.5 * (piece.b - piece.a);
        let delta = 4.0 * f64::EPSILON * piece.a.abs().max(piece.b.abs()) / half;
        let lebesgue = 2.0 / std::f64::consts::PI * ((d + 1) as f64).ln() + 1.0;
        let markov = ((d - 1) * (d - 1)) as f64 * lebesgue * delta;
        let mut b = Vec::with_capacity(m + 1);
        for (e, &sigma) in [piece.strip.0, piece.strip.1].iter().enumerate() {
            let start = coef[e].len();
            for (node, &w) in piece.coefficients.iter().zip(&piece.w) {
                b.clear();
                b.extend_from_slice(node);
                shift(&mut b, Ball::exact(sigma));
                for bj in &b {
                    let c = bj.c * w;
                    coef[e].push(c);
                    err[e]
                        .push((bj.r * w + rel * (c.abs() + bj.r * w)) * (1.0 + 4.0 * f64::EPSILON));
                }
            }
            // The node speeds' rounding, per coefficient: the largest value over the
            // nodes (radius included) times the slope bound.
            for j in 0..=m {
                let biggest = (0..d)
                    .map(|k| {
                        let i = start + k * (m + 1) + j;
                        coef[e][i].abs() + err[e][i]
                    })
                    .fold(0.0, f64::max);
                let extra = markov * biggest * (1.0 + 8.0 * f64::EPSILON);
                for k in 0..d {
                    err[e][start + k * (m + 1) + j] += extra;
                }
            }
        }
        Guard::ready(m, d, coef, err)
    }

    /// The guard from its node data (its degree tried): to each error bound is added
    /// the rounding allowance of the interpolation in [`Guard::coefficients`].
    fn ready(m: usize, d: usize, coef: [Vec<f64>; 2], mut err: [Vec<f64>; 2]) -> Made {
        let round = 4.0 * (d + 2) as f64 * f64::EPSILON;
        for (q, r) in coef.iter().zip(err.iter_mut()) {
            for (qj, rj) in q.iter().zip(r.iter_mut()) {
                *rj = (*rj + round * qj.abs()) * (1.0 + 2.0 * f64::EPSILON);
            }
        }
        // (The degree is tried: `unbuilt` checked it.)
        let n = degree(m, d);
        let Some(tables) = Tables::of(n) else {
            return Made::TooHigh;
        };
        Made::Ready(Guard {
            m,
            d,
            n,
            coef,
            err,
            tables,
        })
    }

    /// The shifted polynomial's coefficients at `x`, as balls, for edge `e`.
    ///
    /// Each centre `Σ_k ℓ_k q_kj` is within `4 (D + 2) ε Σ_k |ℓ_k q_kj|` of its exact
    /// sum; that allowance is in the error bounds already ([`Guard::ready`] adds
    /// `4 (D + 2) ε |q_kj|` to each), so the radius is `Σ_k |ℓ_k| err_kj`, inflated for
    /// its own rounding (`D` positive terms). A node at a time: the `m + 1` sums are
    /// independent and run side by side.
    fn coefficients(&self, basis: &[f64], e: usize, out: &mut Vec<Ball>) {
        let m1 = self.m + 1;
        out.clear();
        out.resize(m1, Ball::exact(0.0));
        let nodes = self.coef[e]
            .chunks_exact(m1)
            .zip(self.err[e].chunks_exact(m1));
        for (l, (q, err)) in basis.iter().zip(nodes) {
            let la = l.abs();
            for ((o, qj), ej) in out.iter_mut().zip(q).zip(err) {
                o.c += l * qj;
                o.r += la * ej;
            }
        }
        let up = 1.0 + 2.0 * (self.d + 2) as f64 * f64::EPSILON;
        for o in out.iter_mut() {
            o.r *= up;
        }
    }

    /// Roots with positive real part of the polynomial with coefficients `a`, by the
    /// Routh array; `None` when a first-column entry holds zero.
    fn routh_count(a: &[Ball], rows: &mut [Vec<Ball>; 2]) -> Option<usize> {
        let m = a.len() - 1;
        routh_rows(a, rows);
        let mut changes = 0;
        let mut prev = rows[0][0].sign();
        if prev == 0 {
            return None;
        }
        for _ in 0..m {
            let sign = rows[1].first()?.sign();
            if sign == 0 {
                return None;
            }
            if sign != prev {
                changes += 1;
            }
            prev = sign;
            routh_step(rows)?;
        }
        Some(changes)
    }

    /// The four guards at `x`: `g0` and `g1` at the strip's lower edge, then at its
    /// upper edge.
    fn values(&self, piece: &Piece, x: f64, s: &mut Scratch) -> [Ball; 4] {
        piece.basis(x, &mut s.basis);
        let mut out = [Ball::exact(0.0); 4];
        for e in 0..2 {
            self.coefficients(&s.basis, e, &mut s.coef);
            out[2 * e] = s.coef[self.m];
            out[2 * e + 1] = hurwitz(&s.coef, &mut s.h);
        }
        out
    }

    /// Guard `g` at `x` from its samples, by the modified Lagrange formula `ℓ(x) Σ
    /// w_i f_i / (x - t_i)` (backward stable: rounding within `(5N + 5) ε Σ |ℓ_i(x)
    /// f_i|`), with the samples' radii carried as `Σ |ℓ_i(x)| r_i`.
    fn approx(&self, sampled: &Sampled, x: f64, g: usize) -> Ball {
        let f = &sampled.vals[g];
        let mut ell = 1.0;
        for (i, t) in self.tables.points.iter().enumerate() {
            let d = x - t;
            if d == 0.0 {
                return f[i];
            }
            ell *= d;
        }
        let (mut sum, mut size, mut rad) = (0.0, 0.0, 0.0);
        for ((t, w), b) in self.tables.points.iter().zip(&self.tables.weights).zip(f) {
            let l = w / (x - t);
            let lc = l * b.c;
            sum += lc;
            size += lc.abs();
            rad += l.abs() * b.r;
        }
        let nf = (self.n + 1) as f64;
        let round = (5.0 * nf + 5.0) * f64::EPSILON * ell.abs();
        let up = 1.0 + 4.0 * nf * f64::EPSILON;
        Ball::new(ell * sum, (ell.abs() * rad + round * size) * up)
    }

    /// The number of roots above the strip at `x` when none lies inside it (Routh
    /// counts at both edges agree); `None` when they differ or cannot be decided.
    fn strip_empty(&self, piece: &Piece, x: f64, s: &mut Scratch) -> Option<usize> {
        piece.basis(x, &mut s.basis);
        let mut counts = [None; 2];
        for (e, count) in counts.iter_mut().enumerate() {
            self.coefficients(&s.basis, e, &mut s.coef);
            *count = Guard::routh_count(&s.coef, &mut s.rows);
        }
        match counts {
            [Some(a), Some(b)] if a == b => Some(a),
            _ => None,
        }
    }

    /// The guard at `x` on the line `Re s = line` (normalised, inside the strip): the
    /// centre of `g0` (`kind` 0) or of `g1` (`kind` 1), from the lower edge's
    /// coefficients shifted by `line - σ1`; the shifted coefficients' centres are left
    /// in `s.centres`. In floating point on the centres alone: the same operations, in
    /// the same order, as the balls' centres (a ball's centre is its operands'
    /// centres' result), without the radii nobody reads here.
    fn on_line(&self, piece: &Piece, x: f64, kind: usize, line: f64, s: &mut Scratch) -> f64 {
        piece.basis(x, &mut s.basis);
        let m1 = self.m + 1;
        let out = &mut s.centres;
        out.clear();
        out.resize(m1, 0.0);
        for (l, q) in s.basis.iter().zip(self.coef[0].chunks_exact(m1)) {
            for (o, qj) in out.iter_mut().zip(q) {
                *o += l * qj;
            }
        }
        shift(out, line - piece.strip.0);
        if kind == 0 {
            out[self.m]
        } else {
            hurwitz_centre(out, &mut s.h)
        }
    }

    /// Narrows the crossing of the line `Re s = line` inside a bracket `[x1, x2]` of
    /// the guard's (where it is the only change of the count): the zero of `g0`
    /// (`kind` 0, a real root) or `g1` (`kind` 1, a pair) on that line, by secant
    /// steps each confirmed by the signs two points a target width apart around it,
    /// to a bracket narrower than `rel_tol` of its upper speed. On the interpolant,
    /// which is the characteristic polynomial up to rounding: the same zero as the
    /// margins of either [`Route`](super::Route), to floating-point accuracy (as
    /// theirs), with no matrix evaluated. `None` when the signs at the ends do not
    /// differ or the steps stall. With the bracket, the crossing root's frequency
    /// (normalised; `0` for a real root): of a pair, `ω² = B / A` from the row
    /// `A s² + B` of the Routh array at the bracket's middle, the auxiliary
    /// polynomial whose roots `±iω` are the pair on the line.
    pub fn crossing(
        &self,
        piece: &Piece,
        (x1, x2): (f64, f64),
        kind: usize,
        line: f64,
        rel_tol: f64,
    ) -> Option<((f64, f64), f64)> {
        let mut s = spare::take(&SPARE);
        let found = (|| {
            let (lo, hi) = self.narrow_on_line(piece, (x1, x2), (kind, line), rel_tol, &mut s)?;
            if kind == 0 {
                return Some(((lo, hi), 0.0));
            }
            self.on_line(piece, 0.5 * (lo + hi), kind, line, &mut s);
            s.coef.clear();
            s.coef.extend(s.centres.iter().map(|&c| Ball::exact(c)));
            let w2 = pair_frequency(&s.coef, &mut s.rows)?;
            Some(((lo, hi), w2.sqrt()))
        })();
        spare::give(&SPARE, s);
        found
    }

    /// The bracket of [`Guard::crossing`] (guard `kind` on the line `line`).
    fn narrow_on_line(
        &self,
        piece: &Piece,
        (x1, x2): (f64, f64),
        (kind, line): (usize, f64),
        rel_tol: f64,
        s: &mut Scratch,
    ) -> Option<(f64, f64)> {
        let mut f = |x: f64| self.on_line(piece, x, kind, line, s);
        let half = 0.5 * (piece.b - piece.a);
        let (mut lo, mut hi) = (x1, x2);
        let (mut flo, mut fhi) = (f(lo), f(hi));
        let s1 = flo.signum();
        if !(flo != 0.0 && fhi != 0.0 && fhi.signum() == -s1 && half > 0.0) {
            return None;
        }
        for _ in 0..STEPS {
            if piece.speed(hi) - piece.speed(lo) <= rel_tol * piece.speed(hi) {
                return Some((lo, hi));
            }
            let mut r = (lo * fhi - hi * flo) / (fhi - flo);
            if !(r > lo && r < hi) {
                r = 0.5 * (lo + hi);
            }
            let delta = 0.4 * rel_tol * piece.speed(r) / half;
            let mut moved = false;
            for y in [r - delta, r + delta] {
                if !(y > lo && y < hi) {
                    continue;
                }
                let fy = f(y);
                if fy == 0.0 || !fy.is_finite() {
                    continue;
                }
                moved = true;
                if fy.signum() == s1 {
                    (lo, flo) = (y, fy);
                } else {
                    (hi, fhi) = (y, fy);
                }
            }
            if !moved {
                return None;
            }
        }
        None
    }

    /// A guard on an interval from its values at the interval's Chebyshev points: the
    /// Bernstein coefficients `β` of a polynomial `p` near the interpolant (from the
    /// inverse collocation matrix) and the bound `E >= |g - p|` on the interval from
    /// the residuals at the points (the Lebesgue constant times the largest, radii and
    /// rounding included); `None` when a value is not finite.
    fn form<const C: usize>(&self, vals: &[Ball]) -> Option<Form<C>> {
        let n1 = self.n + 1;
        if !vals.iter().all(|b| b.c.is_finite() && b.r.is_finite()) {
            return None;
        }
        if n1 > C || vals.len() != n1 {
            return None;
        }
        // Both products a column at a time: `n1` independent sums, which the
        // processor runs side by side (a row at a time, each sum waits on its last
        // addition). The residuals' rounding bound holds in any order of summation.
        let mut beta = Coefs::zeros(n1);
        for (col, v) in self.tables.inverse.chunks_exact(n1).zip(vals) {
            for (b, m) in beta.iter_mut().zip(col) {
                *b += m * v.c;
            }
        }
        let gamma = 2.0 * (n1 + 2) as f64 * f64::EPSILON;
        let (mut p, mut size) = (Coefs::<C>::zeros(n1), Coefs::<C>::zeros(n1));
        for (col, b) in self.tables.colloc.chunks_exact(n1).zip(beta.iter()) {
            for ((pi, si), c) in p.iter_mut().zip(size.iter_mut()).zip(col) {
                let t = c * b;
                *pi += t;
                *si += t.abs();
            }
        }
        let mut worst: f64 = 0.0;
        for ((v, pi), si) in vals.iter().zip(p.iter()).zip(size.iter()) {
            worst = worst.max((v.c - pi).abs() + v.r + gamma * (si + v.c.abs()));
        }
        let e = (self.tables.lebesgue * worst + TINY * (n1 * n1) as f64) * (1.0 + 1e-9);
        (e.is_finite() && beta.iter().all(|b| b.is_finite())).then_some(Form { beta, e })
    }

    /// The verdict on an interval from a guard's [`Form`] there: no zero when every
    /// `β_k` has one sign beyond `E` (the convex hull), exactly one simple zero when the
    /// ends have opposite signs beyond `E` and `p` is monotone with `dp/dt >= N/2 min
    /// Δβ` above `N^2 E`, the bound on the error's slope by Markov's inequality (the
    /// error `g - p` is a polynomial of degree `N` too).
    fn decide<const C: usize>(&self, form: &Form<C>) -> Verdict {
        let (beta, e) = (&form.beta, form.e);
        if !(e.is_finite() && beta.iter().all(|b| b.is_finite())) {
            return Verdict::Unknown;
        }
        let (lo, hi) = beta
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), b| {
                (l.min(*b), h.max(*b))
            });
        if lo > e || hi < -e {
            return Verdict::NoZero;
        }
        let sign = |v: f64| {
            if v.abs() > e { v.signum() as i8 } else { 0 }
        };
        let (sl, su) = (sign(beta[0]), sign(beta[self.n]));
        if sl == 0 || su == 0 || self.n == 0 {
            return Verdict::Unknown;
        }
        let (dmin, dmax) = beta
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), d| {
                (l.min(d), h.max(d))
            });
        let nf = self.n as f64;
        let markov = nf * nf * e;
        let slope = if dmin > 0.0 {
            dmin
        } else if dmax < 0.0 {
            -dmax
        } else {
            0.0
        };
        if nf / 2.0 * slope * (1.0 - 1e-12) > markov {
            if sl == su {
                Verdict::NoZero
            } else {
                Verdict::OneZero(sl)
            }
        } else {
            Verdict::Unknown
        }
    }

    /// The form `f` of a guard at the strip's lower edge (samples `lower`) made to
    /// hold for the same guard at its upper edge (samples `upper`) too: their
    /// difference is a polynomial of degree `N` whose values at the points are within
    /// `|c_upper - c_lower| + r_lower + r_upper`, so on the piece (and on each part of
    /// it) within the Lebesgue constant times the largest of those, which is added to
    /// the bound `E`. One form per kind of guard then decides both edges: the edges'
    /// values differ by about the strip's width (`1e-10` relative for the default
    /// tolerance), and half the forms, verdicts and subdivisions are spared. `None`
    /// when a difference is not finite.
    fn both_edges<const C: usize>(
        &self,
        mut f: Form<C>,
        lower: &[Ball],
        upper: &[Ball],
    ) -> Option<Form<C>> {
        let worst = lower
            .iter()
            .zip(upper)
            .map(|(a, b)| (b.c - a.c).abs() * (1.0 + 2.0 * f64::EPSILON) + a.r + b.r)
            .fold(0.0f64, f64::max);
        let e = (f.e + self.tables.lebesgue * worst) * (1.0 + 4.0 * f64::EPSILON);
        f.e = e;
        e.is_finite().then_some(f)
    }

    /// The verdict on an interval from a guard's values at its Chebyshev points.
    #[cfg(test)]
    fn verdict(&self, vals: &[Ball]) -> Verdict {
        self.form::<LARGE>(vals)
            .map_or(Verdict::Unknown, |f| self.decide(&f))
    }

    /// Narrows the single zero of guard `g` in `[x1, x2]` (sign `s1` at `x1`) to a
    /// bracket of relative width `target` (or as narrow as the balls decide): the zero
    /// of the balls' centres by the Illinois method, confirmed by the balls' signs at
    /// the ends of a bracket of that width around it; by bisection on the balls when
    /// that fails.
    fn narrow(
        &self,
        piece: &Piece,
        sampled: &Sampled,
        g: usize,
        (mut lo, mut hi): (f64, f64),
        s1: i8,
        target: f64,
    ) -> (f64, f64) {
        let at = |x: f64| self.approx(sampled, x, g);
        let width = |lo: f64, hi: f64| piece.speed(hi) - piece.speed(lo);
        let half = 0.5 * (piece.b - piece.a);
        let (flo, fhi) = (at(lo).c, at(hi).c);
        if half > 0.0 && flo.signum() as i8 == s1 && fhi.signum() as i8 == -s1 {
            // Relative to the lowest speed of the part, so the bracket is narrow
            // enough wherever the zero lies in it.
            let tol = 0.45 * target * piece.speed(lo) / half;
            let r = illinois(|x| Some(at(x).c), (lo, flo), (hi, fhi), tol, 0.0, 60);
            // Where the balls are too wide to decide at that distance, a wider
            // bracket (each four times the last) is tried while it is a small part of
            // the interval; the bisection below narrows what is confirmed further.
            let mut t = tol;
            while r.is_finite() && 8.0 * t < hi - lo {
                let (a, b) = ((r - t).max(lo), (r + t).min(hi));
                let a_ok = a == lo || at(a).sign() == s1;
                if a_ok && a < b && (b == hi || at(b).sign() == -s1) {
                    (lo, hi) = (a, b);
                    break;
                }
                t *= 4.0;
            }
        }
        for _ in 0..200 {
            if width(lo, hi) <= target * piece.speed(hi) {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let sm = at(mid).sign();
            if sm == s1 {
                lo = mid;
            } else if sm == -s1 {
                hi = mid;
            } else {
                // The ball holds zero at the middle: try the quarter points.
                let (q1, q3) = (0.5 * (lo + mid), 0.5 * (mid + hi));
                let mut moved = false;
                for q in [q1, q3] {
                    if q <= lo || q >= hi {
                        continue;
                    }
                    let sq = at(q).sign();
                    if sq == s1 {
                        lo = q;
                        moved = true;
                    } else if sq == -s1 {
                        hi = q;
                        moved = true;
                    }
                }
                if !moved {
                    break;
                }
            }
        }
        (lo, hi)
    }

    /// Covers `[-1, 1]` of the piece with certified parts, brackets narrower than
    /// `bracket_rel` (relative to their upper speed) and parts left undecided, in
    /// order. Each zero of a guard is narrowed to a quarter of `bracket_rel`; a narrow
    /// part where a root stays inside the strip (between the zeros of the guards at
    /// its two edges) joins the brackets beside it; brackets that touch are merged,
    /// and a merged bracket wider than `bracket_rel` is left to the exclusion.
    ///
    /// The two edges' guards of one kind are first decided on one shared form
    /// ([`Guard::both_edges`]); where that leaves a part undecided (the widening, the
    /// strip's width times the guard's largest values on the piece, can swamp a guard
    /// that is small on part of it), each guard is decided on its own form instead.
    pub fn cover(&self, piece: &Piece, bracket_rel: f64) -> Vec<Part> {
        let mut s = spare::take(&SPARE);
        let parts = self.cover_in(piece, bracket_rel, &mut s);
        spare::give(&SPARE, s);
        parts
    }

    /// [`Guard::cover`] in the buffers `s`.
    fn cover_in(&self, piece: &Piece, bracket_rel: f64, s: &mut Scratch) -> Vec<Part> {
        // One evaluation first: a guard too noisy at the piece's middle (the middle
        // point, nearest zero) is noisy on most of it.
        let points = &self.tables.points;
        let middle = points.len() / 2;
        let first = self.values(piece, points[middle], s);
        if first
            .iter()
            .any(|b| !(b.r.is_finite() && b.r <= NOISY * b.c.abs()))
        {
            return vec![Part::Undecided(-1.0, 1.0)];
        }
        let sampled = self.sample(piece, (middle, first), s);
        let small = self.n < SMALL;
        let shared = if small {
            self.cover_forms::<2, SMALL>(piece, &sampled, bracket_rel, s)
        } else {
            self.cover_forms::<2, LARGE>(piece, &sampled, bracket_rel, s)
        };
        if shared.iter().all(|p| !matches!(p, Part::Undecided(..))) {
            return shared;
        }
        if small {
            self.cover_forms::<4, SMALL>(piece, &sampled, bracket_rel, s)
        } else {
            self.cover_forms::<4, LARGE>(piece, &sampled, bracket_rel, s)
        }
    }

    /// The four guards at the Chebyshev points of degree `N`, those at point `known.0`
    /// given (`known.1`).
    fn sample(&self, piece: &Piece, known: (usize, [Ball; 4]), s: &mut Scratch) -> Sampled {
        let mut sampled = Sampled {
            vals: std::array::from_fn(|_| Vec::with_capacity(self.n + 1)),
        };
        for (i, &t) in self.tables.points.iter().enumerate() {
            let g = if i == known.0 {
                known.1
            } else {
                self.values(piece, t, s)
            };
            for (v, gi) in sampled.vals.iter_mut().zip(g) {
                v.push(gi);
            }
        }
        sampled
    }

    /// [`Guard::cover`] from the samples with `K` forms: `K = 2`, one per kind of
    /// guard for both strip edges, or `K = 4`, one per guard; each form holds up to `C`
    /// coefficients.
    fn cover_forms<const K: usize, const C: usize>(
        &self,
        piece: &Piece,
        sampled: &Sampled,
        bracket_rel: f64,
        s: &mut Scratch,
    ) -> Vec<Part> {
        let mut out = Vec::new();
        // The guards form `g` decides.
        let guards = |g: usize| {
            if K == 2 {
                [Some(g), Some(g + 2)]
            } else {
                [Some(g), None]
            }
        };
        // The forms on the whole piece from the samples; on a part, by subdivision. A
        // guard without zero on an interval has none on its parts: its form is
        // dropped (`None`) there.
        let mut root: [Option<Form<C>>; K] = [None; K];
        for (g, r) in root.iter_mut().enumerate() {
            let lower = &sampled.vals[g];
            let f = self.form(lower);
            let f = if K == 2 {
                f.and_then(|f| self.both_edges(f, lower, &sampled.vals[g + 2]))
            } else {
                f
            };
            let Some(f) = f else {
                out.push(Part::Undecided(-1.0, 1.0));
                return out;
            };
            *r = Some(f);
        }
        let mut stack = vec![(-1.0, 1.0, 0usize, root)];
        while let Some((x1, x2, depth, forms)) = stack.pop() {
            // The Bernstein form is in t (x = xc + h t): its first coefficient is at x1.
            let verdicts: [Verdict; K] = std::array::from_fn(|g| {
                forms[g]
                    .as_ref()
                    .map_or(Verdict::NoZero, |f| self.decide(f))
            });
            let speed_width = piece.speed(x2) - piece.speed(x1);
            let finest = speed_width <= FINEST * piece.speed(x2) || depth >= MAX_DEPTH;
            if verdicts.contains(&Verdict::Unknown) {
                if finest || forms.iter().flatten().any(Form::<C>::noisy) {
                    out.push(Part::Undecided(x1, x2));
                } else {
                    // Split at the geometric middle of the speeds: the guards behave
                    // like powers of the speed, so both halves get equal ratios.
                    let (v1, v2) = (piece.speed(x1), piece.speed(x2));
                    let geometric = piece.coordinate((v1 * v2).sqrt());
                    let u = if v1 > 0.0 && v2 > 2.0 * v1 && x1 < geometric && geometric < x2 {
                        (geometric - x1) / (x2 - x1)
                    } else {
                        0.5
                    };
                    let xm = x1 + u * (x2 - x1);
                    let (mut left, mut right) = ([None; K], [None; K]);
                    for g in 0..K {
                        if let Some(f) = &forms[g]
                            && verdicts[g] != Verdict::NoZero
                        {
                            let (l, r) = f.split(u);
                            (left[g], right[g]) = (Some(l), Some(r));
                        }
                    }
                    stack.push((xm, x2, depth + 1, right));
                    stack.push((x1, xm, depth + 1, left));
                }
                continue;
            }
            // Each zero narrowed; brackets merged where they overlap.
            let mut brackets: Vec<(f64, f64)> = Vec::new();
            // A verdict of one zero holds for every guard the form decides (a shared
            // form's bound covers both edges), with the same sign at `x1`: each
            // guard's zero is narrowed.
            let zeros = verdicts.iter().enumerate().flat_map(|(g, v)| match *v {
                Verdict::OneZero(s1) => guards(g).map(|h| h.map(|h| (h, s1))),
                _ => [None, None],
            });
            for (g, s1) in zeros.flatten() {
                // The guards at the strip's two edges have their zeros close
                // together: a bracket of the other edge's, or that bracket widened by
                // 0.3 of the bracket width on each side, whose ends have this guard's
                // signs holds its single zero too.
                let at = |x: f64| self.approx(sampled, x, g).sign();
                let half = 0.5 * (piece.b - piece.a);
                let near = brackets.iter().find_map(|&(b1, b2)| {
                    let w = 0.3 * bracket_rel * piece.speed(b1) / half;
                    [(b1, b2), ((b1 - w).max(x1), (b2 + w).min(x2))]
                        .into_iter()
                        .find(|&(c1, c2)| at(c1) == s1 && at(c2) == -s1)
                });
                if let Some(b) = near {
                    brackets.push(b);
                    continue;
                }
                brackets.push(self.narrow(piece, sampled, g, (x1, x2), s1, 0.25 * bracket_rel));
            }
            brackets.sort_by(|p, q| p.0.total_cmp(&q.0));
            let mut merged: Vec<(f64, f64)> = Vec::new();
            for b in brackets {
                match merged.last_mut() {
                    Some(last) if b.0 <= last.1 => last.1 = last.1.max(b.1),
                    _ => merged.push(b),
                }
            }
            let mut at = x1;
            for (b1, b2) in merged {
                if b1 > at {
                    out.push(Part::Certified(at, b1, None));
                }
                out.push(Part::Bracket(b1.max(at), b2));
                at = b2;
            }
            if at < x2 {
                out.push(Part::Certified(at, x2, None));
            }
        }
        // The parts where no guard vanishes (`Certified` without a count so far):
        // touching ones merged, as no root enters or leaves the strip across their
        // union, and each union certified at once.
        let mut done: Vec<Part> = Vec::with_capacity(out.len());
        let mut run: Option<(f64, f64)> = None;
        for p in out {
            match (p, run) {
                (Part::Certified(a, b, None), Some((r1, r2))) if a == r2 => run = Some((r1, b)),
                (Part::Certified(a, b, None), _) => {
                    if let Some(r) = run {
                        self.certify(piece, r, bracket_rel, s, &mut done);
                    }
                    run = Some((a, b));
                }
                (p, _) => {
                    if let Some(r) = run.take() {
                        self.certify(piece, r, bracket_rel, s, &mut done);
                    }
                    done.push(p);
                }
            }
        }
        if let Some(r) = run {
            self.certify(piece, r, bracket_rel, s, &mut done);
        }
        merge_brackets(piece, done, bracket_rel)
    }

    /// A part where no guard vanishes: certified when the strip is empty at its middle.
    /// Otherwise a root stays inside the strip over the part (between the zeros of the
    /// guards at the strip's two edges, say, as it crosses): a narrow part is then a
    /// bracket (its count is decided at its ends), a wide one is left to the exclusion.
    fn certify(
        &self,
        piece: &Piece,
        (x1, x2): (f64, f64),
        bracket_rel: f64,
        s: &mut Scratch,
        out: &mut Vec<Part>,
    ) {
        if let Some(count) = self.strip_empty(piece, 0.5 * (x1 + x2), s) {
            out.push(Part::Certified(x1, x2, Some(count)));
        } else if piece.speed(x2) - piece.speed(x1) <= bracket_rel * piece.speed(x2) {
            out.push(Part::Bracket(x1, x2));
        } else {
            out.push(Part::Undecided(x1, x2));
        }
    }
}

/// `ω²` of the pair `±iω` where the polynomial with coefficients `a` (descending
/// centres, degree `m >= 2`) has its Hurwitz determinant `Δ_(m-1)` at zero: `B / A`
/// from the Routh array's row `A s² + B` (for a quartic, `a3 / a1`); `None` when a
/// pivot above that row is zero or the ratio is not positive and finite. Computed on
/// the centres (radii dropped: floating point, as the narrowing), in `rows`.
fn pair_frequency(a: &[Ball], rows: &mut [Vec<Ball>; 2]) -> Option<f64> {
    let m = a.len().checked_sub(1)?;
    if m < 2 {
        return None;
    }
    let centres = |rows: &mut [Vec<Ball>; 2]| {
        for r in rows.iter_mut().flatten() {
            r.r = 0.0;
        }
    };
    routh_rows(a, rows);
    centres(rows);
    // Rows `s^m` and `s^(m-1)` first; after `m - 3` steps the second is `s^2`'s.
    let row = if m == 2 {
        &rows[0]
    } else {
        for _ in 0..m - 3 {
            routh_step(rows)?;
            centres(rows);
        }
        &rows[1]
    };
    let w2 = row.get(1).map_or(0.0, |b| b.c) / row.first()?.c;
    (w2.is_finite() && w2 > 0.0).then_some(w2)
}

/// The first two rows of the Routh array of the polynomial `a` (descending): the even
/// and the odd coefficients.
fn routh_rows(a: &[Ball], rows: &mut [Vec<Ball>; 2]) {
    let [r0, r1] = rows;
    r0.clear();
    r1.clear();
    r0.extend(a.iter().step_by(2).copied());
    r1.extend(a.iter().skip(1).step_by(2).copied());
}

/// One step of the Routh array: the next row `r0[j + 1] - (r0[0] / r1[0]) r1[j + 1]`,
/// in place in `r0` (each entry read before it is written), then the rows swapped;
/// `None` when the second row is empty or its lead holds zero.
fn routh_step(rows: &mut [Vec<Ball>; 2]) -> Option<()> {
    let [r0, r1] = rows;
    let f = r0[0].div(*r1.first()?)?;
    let len = r0.len().saturating_sub(1);
    for j in 0..len {
        let b = r1.get(j + 1).copied().unwrap_or(Ball::exact(0.0));
        r0[j] = r0[j + 1] - f * b;
    }
    r0.truncate(len);
    std::mem::swap(r0, r1);
    Some(())
}

/// Touching brackets merged; a merged bracket wider than `bracket_rel` becomes
/// undecided.
fn merge_brackets(piece: &Piece, parts: Vec<Part>, bracket_rel: f64) -> Vec<Part> {
    let mut out: Vec<Part> = Vec::with_capacity(parts.len());
    for p in parts {
        match (out.last_mut(), p) {
            (Some(Part::Bracket(_, hi)), Part::Bracket(_, b)) => *hi = b,
            (_, p) => out.push(p),
        }
    }
    for p in &mut out {
        if let Part::Bracket(a, b) = *p
            && piece.speed(b) - piece.speed(a) > bracket_rel * piece.speed(b)
        {
            *p = Part::Undecided(a, b);
        }
    }
    out
}

/// Reused buffers.
#[derive(Default)]
struct Scratch {
    basis: Vec<f64>,
    coef: Vec<Ball>,
    /// Coefficients' centres ([`Guard::on_line`]).
    centres: Vec<f64>,
    h: Vec<Ball>,
    rows: [Vec<Ball>; 2],
}

thread_local! {
    /// The buffers [`Guard::cover`] and [`Guard::crossing`] hand back.
    static SPARE: RefCell<Option<Scratch>> = const { RefCell::new(None) };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn balls(c: &[Complex<f64>]) -> Vec<Ball> {
        c.iter()
            .map(|z| Ball::new(z.re, 1e-15 * (1.0 + z.norm())))
            .collect()
    }

    #[test]
    fn hurwitz_determinant_is_orlandos_product() {
        // Δ_{m-1} = (-1)^(m(m-1)/2) Π_{i<j} (μ_i + μ_j) for a monic polynomial: degrees
        // 2 to 4 by the expansions, 5 by elimination.
        let sets: [&[Complex<f64>]; 4] = [
            &[Complex::new(-0.7, 2.0), Complex::new(-0.7, -2.0)],
            &[
                Complex::new(-1.0, 2.0),
                Complex::new(-1.0, -2.0),
                Complex::new(-0.5, 0.0),
            ],
            &[
                Complex::new(-0.1, 1.0),
                Complex::new(-0.1, -1.0),
                Complex::new(-2.0, 0.0),
                Complex::new(-0.3, 0.0),
                Complex::new(0.2, 0.0),
            ],
            &[
                Complex::new(0.05, 3.0),
                Complex::new(0.05, -3.0),
                Complex::new(-1.0, 0.5),
                Complex::new(-1.0, -0.5),
            ],
        ];
        let mut c = Vec::new();
        let mut h = Vec::new();
        for roots in sets {
            expand(roots, &mut c);
            let g = hurwitz(&balls(&c), &mut h);
            let m = roots.len();
            let mut want = Complex::new(1.0, 0.0);
            for i in 0..m {
                for j in i + 1..m {
                    want *= roots[i] + roots[j];
                }
            }
            let sign = if (m * (m - 1) / 2) % 2 == 0 {
                1.0
            } else {
                -1.0
            };
            assert!(
                (g.c - sign * want.re).abs() <= g.r + 1e-12 && g.r < 1e-9,
                "{g:?} against {want}"
            );
        }
    }

    #[test]
    fn the_shift_moves_every_root_by_sigma() {
        // Q with roots z, shifted by σ: P(s) = Q(s + σ) has the roots z - σ (Vieta on
        // both sides, independently).
        let z = [
            Complex::new(-0.3, 2.0),
            Complex::new(-0.3, -2.0),
            Complex::new(1.5, 0.0),
            Complex::new(-4.0, 0.0),
            Complex::new(0.25, 0.0),
        ];
        let sigma = 0.7;
        let mut c = Vec::new();
        expand(&z, &mut c);
        let mut b: Vec<Ball> = c.iter().map(|q| Ball::exact(q.re)).collect();
        shift(&mut b, Ball::exact(sigma));
        let moved: Vec<Complex<f64>> = z.iter().map(|r| r - sigma).collect();
        expand(&moved, &mut c);
        for (got, want) in b.iter().zip(&c) {
            assert!((got.c - want.re).abs() <= got.r + 1e-12, "{got:?} {want}");
            assert!(got.r < 1e-12, "{got:?}");
        }
    }

    #[test]
    fn the_guard_from_balls_matches_the_guard_from_eigenvalues() {
        // The same piece, its guard taken both ways: the guard values agree within
        // their radii at points across it, and the balls' radii (rigorous, from the
        // matrices) are the smaller.
        let a = |v: f64| {
            DMatrix::from_row_slice(
                4,
                4,
                &[
                    0.0,
                    0.0,
                    1.0,
                    0.0, //
                    0.0,
                    0.0,
                    0.0,
                    1.0, //
                    -4.0,
                    1.0,
                    -0.2 * (v - 2.0),
                    0.1, //
                    1.0,
                    -9.0 + v,
                    0.05,
                    -0.3,
                ],
            )
        };
        let piece = super::super::piece::test_piece(a, (1.0, 4.0), (0, 2));
        let mut f = |v: f64| Ok(a(v));
        let (light, usable) = Piece::light(
            &mut f,
            (1.0, 4.0),
            (0, 2),
            crate::analysis::options::Tolerance::default(),
            &mut crate::analysis::kernel::Work::new(),
        )
        .expect("light piece");
        assert!(usable);
        let (Made::Ready(by_eig), Made::Ready(by_balls)) =
            (Guard::of(&piece), Guard::of_coefficients(&light))
        else {
            panic!("guards");
        };
        let mut s = Scratch::default();
        for x in [-0.9, -0.3, 0.0, 0.45, 0.8] {
            let (g1, g2) = (
                by_eig.values(&piece, x, &mut s),
                by_balls.values(&light, x, &mut s),
            );
            for (p, q) in g1.iter().zip(&g2) {
                assert!((p.c - q.c).abs() <= p.r + q.r, "{x}: {p:?} {q:?}");
                assert!(q.r <= p.r, "{x}: {p:?} {q:?}");
            }
        }
    }

    #[test]
    fn a_pair_on_the_axis_has_the_routh_auxiliary_frequency() {
        // (s² + ω²) times a stable factor, degrees 2 to 5: ω² from the row A s² + B.
        let w = 1.7f64;
        let mut rows = [Vec::new(), Vec::new()];
        for other in [
            vec![],
            vec![Complex::new(-0.5, 0.0)],
            vec![Complex::new(-1.0, 2.0), Complex::new(-1.0, -2.0)],
            vec![
                Complex::new(-0.3, 0.0),
                Complex::new(-2.0, 1.0),
                Complex::new(-2.0, -1.0),
            ],
        ] {
            let mut roots = vec![Complex::new(0.0, w), Complex::new(0.0, -w)];
            roots.extend(other);
            let mut c = Vec::new();
            expand(&roots, &mut c);
            let w2 = pair_frequency(&balls(&c), &mut rows).expect("frequency");
            assert!((w2 - w * w).abs() < 1e-12, "{} roots: {w2}", roots.len());
        }
        // Real roots 1 and -2: the ratio is negative, no pair.
        let mut c = Vec::new();
        expand(&[Complex::new(1.0, 0.0), Complex::new(-2.0, 0.0)], &mut c);
        assert!(pair_frequency(&balls(&c), &mut rows).is_none());
    }

    #[test]
    fn routh_counts_roots_in_the_right_half_plane() {
        let mut rows = [Vec::new(), Vec::new()];
        let mut c = Vec::new();
        for (roots, want) in [
            (vec![Complex::new(-1.0, 0.0), Complex::new(-2.0, 0.0)], 0),
            (
                vec![
                    Complex::new(0.5, 1.0),
                    Complex::new(0.5, -1.0),
                    Complex::new(-3.0, 0.0),
                ],
                2,
            ),
            (
                vec![
                    Complex::new(1.0, 0.0),
                    Complex::new(-0.2, 4.0),
                    Complex::new(-0.2, -4.0),
                    Complex::new(-2.0, 0.0),
                ],
                1,
            ),
        ] {
            expand(&roots, &mut c);
            assert_eq!(
                Guard::routh_count(&balls(&c), &mut rows),
                Some(want),
                "{roots:?}"
            );
        }
        // A root on the axis, or a pair symmetric about the origin (Routh's singular
        // case), leaves the count undecided.
        expand(
            &[
                Complex::new(1.0, 0.0),
                Complex::new(-1.0, 0.0),
                Complex::new(-3.0, 0.0),
            ],
            &mut c,
        );
        assert_eq!(Guard::routh_count(&balls(&c), &mut rows), None);
        expand(&[Complex::new(0.0, 1.0), Complex::new(0.0, -1.0)], &mut c);
        assert_eq!(Guard::routh_count(&balls(&c), &mut rows), None);
    }

    /// A guard of degree 6 with no coefficients (only its tables are used), and its
    /// tables.
    fn degree_six() -> (Guard, Rc<Tables>) {
        let t = Tables::of(6).unwrap();
        let guard = Guard {
            m: 2,
            d: 7,
            n: 6,
            coef: [Vec::new(), Vec::new()],
            err: [Vec::new(), Vec::new()],
            tables: t.clone(),
        };
        (guard, t)
    }

    #[test]
    fn bernstein_verdicts() {
        let (guard, t) = degree_six();
        let n = guard.n;
        let at = |f: &dyn Fn(f64) -> f64, r: f64| -> Vec<Ball> {
            t.points.iter().map(|&x| Ball::new(f(x), r)).collect()
        };
        // A positive polynomial, a simple zero (decreasing through 0.3), a double zero.
        let v = guard.verdict(&at(&|x| 1.5 + x * x * x - 0.2 * x, 1e-12));
        assert_eq!(v, Verdict::NoZero);
        let v = guard.verdict(&at(&|x| (0.3 - x) * (2.0 + x * x), 1e-12));
        assert_eq!(v, Verdict::OneZero(1));
        let v = guard.verdict(&at(&|x| (x - 0.3) * (x - 0.3), 1e-12));
        assert_eq!(v, Verdict::Unknown);
        // Radii as large as the values decide nothing.
        let v = guard.verdict(&at(&|x| 1.5 + x, 3.0));
        assert_eq!(v, Verdict::Unknown);
        // Subdivision: two simple zeros (-0.5 rising, 0.3 falling; a maximum at
        // -0.1255 between) undecided on the whole; after a split at x = -0.3 the
        // first is alone on the left, and splitting the right part at x = 0 leaves a
        // part without zero and one with the second. The parts' end coefficients are
        // the polynomial's values there.
        let f = |x: f64| (x + 0.5) * (x - 0.3) * (x - 3.0);
        let whole = guard.form::<LARGE>(&at(&f, 1e-13)).unwrap();
        assert_eq!(guard.decide(&whole), Verdict::Unknown);
        let (left, right) = whole.split(0.35);
        assert_eq!(guard.decide(&left), Verdict::OneZero(-1));
        assert_eq!(guard.decide(&right), Verdict::Unknown);
        let (middle, last) = right.split(0.3 / 1.3);
        assert_eq!(guard.decide(&middle), Verdict::NoZero);
        assert_eq!(guard.decide(&last), Verdict::OneZero(1));
        for (got, want) in [
            (left.beta[0], f(-1.0)),
            (left.beta[n], f(-0.3)),
            (right.beta[0], f(-0.3)),
            (middle.beta[n], f(0.0)),
            (last.beta[n], f(1.0)),
        ] {
            assert!((got - want).abs() <= 1e-12, "{got} against {want}");
        }
        assert!(last.e > right.e && right.e > whole.e && last.e < 1e-11);
        // A coefficient that is not finite, or one that overflows when subdivided,
        // decides nothing (min and max would skip a NaN).
        let nan = Form::<LARGE> {
            beta: Coefs::of(&[1.0, f64::NAN, 1.0, 1.0, 1.0, 1.0, 1.0]),
            e: 0.0,
        };
        assert_eq!(guard.decide(&nan), Verdict::Unknown);
        let huge = Form::<LARGE> {
            beta: Coefs::of(&[1.7e308, -1.7e308, 1.7e308, 1.0, 1.0, 1.0, 1.0]),
            e: 0.0,
        };
        let (l, r) = huge.split(0.5);
        assert!(l.e.is_infinite() && r.e.is_infinite());
        assert_eq!(guard.decide(&l), Verdict::Unknown);
        // Interpolation between the samples reproduces the polynomial.
        let sampled = Sampled {
            vals: std::array::from_fn(|g| at(&|x| x.powi(g as i32 + 2) - 0.1, 0.0)),
        };
        for x in [-0.93, -0.2, 0.0, 0.41, 0.999] {
            for g in 0..4 {
                let bg = guard.approx(&sampled, x, g);
                let want = x.powi(g as i32 + 2) - 0.1;
                assert!(
                    (bg.c - want).abs() <= bg.r.max(1e-14) && bg.r < 1e-13,
                    "{bg:?}"
                );
            }
        }
    }

    #[test]
    fn one_form_holds_for_the_guards_at_both_edges() {
        // Two edges' guards of one kind, 1e-9 (1 + x^5) apart: the lower edge's form,
        // widened, is within its bound of the upper edge's guard everywhere (which the
        // lower edge's bound alone is not), and decides the single zero of both.
        let (guard, t) = degree_six();
        let lower = |x: f64| (x - 0.3) * (2.0 + x * x);
        let upper = |x: f64| lower(x) + 1e-9 * (1.0 + x.powi(5));
        let at = |f: &dyn Fn(f64) -> f64| -> Vec<Ball> {
            t.points.iter().map(|&x| Ball::new(f(x), 1e-14)).collect()
        };
        let (lo, up) = (at(&lower), at(&upper));
        let alone = guard.form::<LARGE>(&lo).unwrap();
        let both = guard.both_edges(alone, &lo, &up).unwrap();
        assert!(
            both.e > alone.e + 2e-9 && both.e < 1e-8,
            "{} {}",
            alone.e,
            both.e
        );
        let p = |x: f64| -> f64 {
            let u = (x + 1.0) / 2.0;
            (0..=guard.n)
                .map(|k| both.beta[k] * bernstein(guard.n, k, u))
                .sum()
        };
        let grid = (0..=200).map(|i| -1.0 + i as f64 / 100.0);
        for x in grid.clone() {
            assert!((upper(x) - p(x)).abs() <= both.e, "{x}");
            assert!((lower(x) - p(x)).abs() <= both.e, "{x}");
        }
        assert!(grid.clone().any(|x| (upper(x) - p(x)).abs() > alone.e));
        assert_eq!(guard.decide(&both), Verdict::OneZero(-1));
        // A difference that is not finite decides nothing.
        let mut bad = up.clone();
        bad[3] = Ball::new(f64::INFINITY, 0.0);
        assert!(guard.both_edges(alone, &lo, &bad).is_none());
    }

    #[test]
    fn a_guard_small_beside_a_wide_strip_is_decided_edge_by_edge() {
        // x'' + c(v) x' + x = 0, c = -0.0005 + 0.01 (v - 2)^2: the roots' real part
        // -c/2 peaks at 2.5e-4 at v = 2, below the strip of a 1e-3 relative threshold
        // (from about 7e-4 to 2.8e-3), so g1 = c + 2σ at the lower edge dips to about
        // 9e-4 there, less than the edges' difference 2 (σ2 - σ1). The shared forms
        // cannot decide around v = 2; the forms per edge certify the whole piece stable.
        let a = |v: f64| {
            let c = -0.0005 + 0.01 * (v - 2.0) * (v - 2.0);
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -c])
        };
        let mut f = |v: f64| Ok(a(v));
        let (light, usable) = Piece::light(
            &mut f,
            (1.0, 3.0),
            (0, 2),
            crate::analysis::options::Tolerance::Relative(1e-3),
            &mut crate::analysis::kernel::Work::new(),
        )
        .expect("light piece");
        assert!(usable);
        let Made::Ready(g) = Guard::of_coefficients(&light) else {
            panic!("guard");
        };
        let mut s = Scratch::default();
        let at = g.values(&light, g.tables.points[0], &mut s);
        let sampled = g.sample(&light, (0, at), &mut s);
        let shared = g.cover_forms::<2, LARGE>(&light, &sampled, 1e-6, &mut s);
        assert!(
            shared.iter().any(|p| matches!(p, Part::Undecided(..))),
            "{shared:?}"
        );
        assert_eq!(
            g.cover(&light, 1e-6),
            vec![Part::Certified(-1.0, 1.0, Some(0))]
        );
    }

    #[test]
    fn a_single_zero_is_narrowed_to_a_bracket_that_holds_it() {
        let (guard, t) = degree_six();
        // Speeds 1 to 3 (x = v - 2); the zero at x = 0.3, v = 2.3; sign -1 at x = -1.
        let piece = Piece {
            a: 1.0,
            b: 3.0,
            x: Vec::new(),
            c: Vec::new(),
            w: Vec::new(),
            coefficients: Vec::new(),
            pending: Vec::new(),
            roots: Vec::new(),
            strip: (0.0, 0.0),
            omega: 1.0,
            marginal: false,
            evaluations: 0,
            matrices: None,
            scale: 1.0,
            jlo: 0,
        };
        let f = |x: f64| (x - 0.3) * (2.0 + x * x);
        for (radius, target) in [(1e-14, 1e-6), (1e-14, 1e-12), (1e-4, 1e-6)] {
            let sampled = Sampled {
                vals: std::array::from_fn(|_| {
                    t.points.iter().map(|&x| Ball::new(f(x), radius)).collect()
                }),
            };
            let (lo, hi) = guard.narrow(&piece, &sampled, 0, (-1.0, 1.0), -1, target);
            assert!(lo < 0.3 && 0.3 < hi, "{radius}: [{lo}, {hi}]");
            let width = piece.speed(hi) - piece.speed(lo);
            if radius < 1e-10 {
                // The balls decide down to the target (or to a few ulps of x).
                assert!(width <= target * piece.speed(hi) + 1e-15, "{width}");
            } else {
                // Radii of 1e-4 leave about 5e-5 of x undecided around the zero.
                assert!(width < 1e-3 && width > target * piece.speed(hi), "{width}");
            }
        }
    }
}
