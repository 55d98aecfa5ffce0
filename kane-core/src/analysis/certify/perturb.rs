//! Certifying parts of a piece from the eigen-decomposition at their centres, where
//! the exclusion by the characteristic polynomial reaches its floor.
//!
//! The exclusion works on `Π (s - ν_i)`, which cannot tell two slow, nearly equal
//! roots (one per wheelset, say) near the threshold from one root on it: the product
//! cancels. The eigenvectors keep the roots apart. With `W(x) = (v / b)^(-jlo)` as in
//! [`Piece`], the scaled state matrix `P(x) = W(x) A(v(x))` is a polynomial of degree
//! `D - 1` in the piece's coordinate (its entries' exponents of the speed lie in the
//! declared range; checked at the piece's check speed), so it is known on the whole
//! piece from the state matrices at the nodes, here as a Chebyshev series `Σ c_m
//! T_m(x)`. Its roots are the state matrix's times `W > 0`: the same on either side of
//! the (scaled) threshold.
//!
//! On a part with centre `xc` and half-width `h`, `t = x - xc`:
//!
//! ```text
//! P(x) = Pc + t P'(xc) + E(t),   |E(t)| <= h^2/2 |P''(xc)| + h^3/6 Σ_m |c_m| max|T_m'''|
//! ```
//!
//! elementwise (plus rounding allowances). With an approximate eigen-decomposition of
//! `Pc` (complex Schur form, eigenvectors `X` by back-substitution, `Y = X^-1` as
//! computed), `Λ` its eigenvalues, `R = Pc X - X Λ`, `Z = Y X - I`, `G = Y P'(xc) X`
//! and `Λt = Λ + t diag(G)` (each root's first-order drift, kept exactly):
//!
//! ```text
//! Y (P(x) - s I) X = (I + Z + K (Λt - s I)^-1) (Λt - s I),
//! K = t off(G) - t Z diag(G) + Y R + Y E(t) X.
//! ```
//!
//! For `s` with its real part in the threshold strip, `|λ_i + t g_i - s| >= μ_i`, the
//! distance of `Re λ_i` to the strip less `h |Re g_i|`. If every `μ_i > 0` and the
//! spectral radius of `N = |Z| + K̄ diag(1 / μ)` (with `K̄ >= |K|` elementwise, from
//! the bounds above) is below one, `I + Z + K (Λt - s I)^-1` is regular, so is
//! `P(x) - s I`: no root is on the threshold at any speed of the part, and the count
//! above it is constant there. The spectral radius is bounded by the Collatz-Wielandt
//! quotient `max_i (N d)_i / d_i` of a positive vector `d` from a few power steps,
//! which is also the diagonal scaling that makes the test second order in the
//! couplings between roots.
//!
//! The bound is in floating point with allowances for the rounding of every product;
//! the computed eigen-decomposition needs no allowance (any regular `X` will do, its
//! errors are in `R` and `Z`). Structural zero roots (a state whose column or row is
//! zero at every node, an ignorable coordinate) are deflated first.

use nalgebra::{Complex, DMatrix};

use super::exclude::{Kind, Segment, modulus as abs, push_segment};
use super::piece::{EVALUATION, Piece};

/// Power steps towards the Perron vector of `N`.
const POWER_STEPS: usize = 60;

/// A test passes when its bound is below this (room for the rounding of the quotient).
const PASS: f64 = 0.999;

/// The Chebyshev series of the scaled state matrix over one piece, on the states that
/// are not structural zeros.
pub(super) struct Series {
    /// States kept (a state whose column or row is zero at every node is deflated).
    keep: Vec<usize>,
    /// `c_m`, `m = 0 .. D - 1`, on the kept states.
    coeffs: Vec<DMatrix<f64>>,
    /// Bounds on the rounding errors of `P`, `P'` and `P''` summed at any point of
    /// the piece (the transform's and the sums' rounding, with the derivatives'
    /// largest values on `[-1, 1]`), elementwise.
    errors: [DMatrix<f64>; 3],
    /// `Σ_m (|c_m| + error) max_[-1,1] |T_m'''|`.
    third: DMatrix<f64>,
}

/// `max_[-1,1] |T_m^(k)| = T_m^(k)(1)` for `k = 0 .. 3`: `1`, `m^2`,
/// `m^2 (m^2 - 1) / 3`, `m^2 (m^2 - 1) (m^2 - 4) / 15`.
fn derivative_bounds(m: usize) -> [f64; 4] {
    let m2 = (m * m) as f64;
    let second = m2 * (m2 - 1.0) / 3.0;
    [1.0, m2, second, second * (m2 - 4.0) / 5.0]
}

/// Machine epsilon.
const EPS: f64 = f64::EPSILON;

impl Series {
    /// The series from the piece's node matrices; `None` when the piece holds none,
    /// nothing is left after deflation, or the series misses the matrix at the check
    /// speed by more than its own error bound (the entries are then not Laurent
    /// polynomials in the declared range, or rounded worse than allowed).
    pub fn of(piece: &Piece) -> Option<Series> {
        let (mats, x_check, at_check) = piece.matrices.as_ref()?;
        let n = mats.first()?.nrows();
        let d = mats.len();
        let keep = deflate(mats, n);
        if keep.is_empty() {
            return None;
        }
        let r = keep.len();
        let pick =
            |a: &DMatrix<f64>, w: f64| DMatrix::from_fn(r, r, |i, j| w * a[(keep[i], keep[j])]);
        let scaled: Vec<DMatrix<f64>> = mats
            .iter()
            .zip(&piece.w)
            .map(|(a, &w)| pick(a, w))
            .collect();
        let mut coeffs = Vec::with_capacity(d);
        let theta: Vec<f64> = (0..d)
            .map(|k| (2 * k + 1) as f64 * std::f64::consts::PI / (2 * d) as f64)
            .collect();
        for m in 0..d {
            let mut c = DMatrix::zeros(r, r);
            for (k, p) in scaled.iter().enumerate() {
                add_scaled(&mut c, (m as f64 * theta[k]).cos(), p);
            }
            let f = if m == 0 { 1.0 } else { 2.0 } / d as f64;
            c *= f;
            coeffs.push(c);
        }
        let mut abs_sum = DMatrix::zeros(r, r);
        for p in &scaled {
            abs_sum += p.abs();
        }
        // The transform's rounding (sums of D terms, cosines of arguments up to D π);
        // an allowance of EVALUATION relative for each node matrix's own rounding, and
        // the rounding of its weight W_k (a power |jlo|); the node's speed off its
        // abscissa by `dx`, which moves the matrix by at most `dx Σ m^2 |c_m|`.
        let relative = EVALUATION + f64::from(piece.jlo.unsigned_abs() + 4) * EPS;
        let moduli: Vec<DMatrix<f64>> = coeffs.iter().map(|c| c.abs()).collect();
        let mut slope = DMatrix::zeros(r, r);
        for (m, c) in moduli.iter().enumerate() {
            slope += c * derivative_bounds(m)[1];
        }
        let (mid, half) = ((piece.a + piece.b) / 2.0, (piece.b - piece.a) / 2.0);
        let dx = 4.0 * EPS * (mid.abs() / half + 2.0);
        let coeff_error = abs_sum * (((6 * d + 8) as f64 * EPS + relative) * 2.0 / d as f64)
            + &slope * (2.0 * dx);
        let mut third = DMatrix::zeros(r, r);
        let mut errors: [DMatrix<f64>; 3] = std::array::from_fn(|_| DMatrix::zeros(r, r));
        for (m, c) in moduli.iter().enumerate() {
            let [b0, b1, b2, b3] = derivative_bounds(m);
            third += (c + &coeff_error) * b3;
            // The recurrence's rounding grows with m (relative 4 m^2 ε at most for
            // these orders), the sum's with D.
            let rel = (4 * m * m + 2 * d + 8) as f64 * EPS;
            for (error, bound) in errors.iter_mut().zip([b0, b1, b2]) {
                *error += (c * rel + &coeff_error) * bound;
            }
        }
        let series = Series {
            keep,
            coeffs,
            errors,
            third,
        };
        // The check speed: within sixteen times the bound, or the series is not used.
        let w = piece.weight(piece.speed(*x_check));
        let [value, ..] = series.at(*x_check);
        let slack = &slope * dx;
        for i in 0..r {
            for j in 0..r {
                let direct = w * at_check[(series.keep[i], series.keep[j])];
                let allowed = 16.0
                    * (series.errors[0][(i, j)] + relative * direct.abs() + slack[(i, j)])
                    + f64::MIN_POSITIVE;
                if (value[(i, j)] - direct).abs().partial_cmp(&allowed)
                    != Some(std::cmp::Ordering::Less)
                {
                    return None;
                }
            }
        }
        Some(series)
    }

    /// `P(xc)`, `P'(xc)` and `P''(xc)`, to within [`Series::errors`].
    fn at(&self, xc: f64) -> [DMatrix<f64>; 3] {
        let r = self.keep.len();
        let d = self.coeffs.len();
        // T_m and its first two derivatives by the recurrence
        // T_(m+1)^(k) = 2 x T_m^(k) + 2 k T_m^(k-1) - T_(m-1)^(k).
        let mut t = vec![[0.0f64; 3]; d];
        for m in 0..d {
            t[m] = match m {
                0 => [1.0, 0.0, 0.0],
                1 => [xc, 1.0, 0.0],
                _ => {
                    let (p, q) = (t[m - 1], t[m - 2]);
                    [
                        2.0 * xc * p[0] - q[0],
                        2.0 * xc * p[1] + 2.0 * p[0] - q[1],
                        2.0 * xc * p[2] + 4.0 * p[1] - q[2],
                    ]
                }
            };
        }
        let mut out: [DMatrix<f64>; 3] = std::array::from_fn(|_| DMatrix::zeros(r, r));
        for (m, c) in self.coeffs.iter().enumerate() {
            for (k, value) in out.iter_mut().enumerate() {
                add_scaled(value, t[m][k], c);
            }
        }
        out
    }
}

/// `acc += a m`, elementwise.
fn add_scaled(acc: &mut DMatrix<f64>, a: f64, m: &DMatrix<f64>) {
    for (x, y) in acc.as_mut_slice().iter_mut().zip(m.as_slice()) {
        *x += a * y;
    }
}

/// The states that are not structural zeros: repeatedly drops a state whose column
/// (or row) among the kept states is zero in every node matrix. Such a state is a root
/// at zero at every speed, `det(s I - A) = s det(s I - A')`, never above a threshold
/// that is not negative.
fn deflate(mats: &[DMatrix<f64>], n: usize) -> Vec<usize> {
    let mut keep: Vec<usize> = (0..n).collect();
    loop {
        let zero = |j: usize, column: bool| {
            mats.iter().all(|a| {
                keep.iter().all(|&i| {
                    if column {
                        a[(i, j)] == 0.0
                    } else {
                        a[(j, i)] == 0.0
                    }
                })
            })
        };
        match keep.iter().position(|&j| zero(j, true) || zero(j, false)) {
            Some(p) => {
                keep.remove(p);
            }
            None => return keep,
        }
    }
}

/// The complex Schur form from the real one (`Q T Q^T`, `T` quasi-triangular): each
/// 2 x 2 block is made triangular by a complex rotation (as MATLAB's `rsf2csf`).
fn complex_schur(
    q: DMatrix<f64>,
    t: DMatrix<f64>,
) -> (DMatrix<Complex<f64>>, DMatrix<Complex<f64>>) {
    let n = t.nrows();
    let mut u = q.map(|x| Complex::new(x, 0.0));
    let mut t = t.map(|x| Complex::new(x, 0.0));
    for m in (1..n).rev() {
        let k = m - 1;
        let c = t[(m, k)];
        if c == Complex::new(0.0, 0.0) {
            continue;
        }
        // An eigenvalue of the block less T(m, m).
        let (a, b, d) = (t[(k, k)], t[(k, m)], t[(m, m)]);
        let half = (a - d) * 0.5;
        // The root of the discriminant on the side of `half`, without cancellation.
        let root = (half * half + b * c).sqrt();
        let root = if (half.conj() * root).re < 0.0 {
            -root
        } else {
            root
        };
        let mu = half + root;
        let r = mu.norm().hypot(c.norm());
        if !(r > 0.0 && r.is_finite()) {
            continue;
        }
        let (cs, sn) = (mu / r, c / r);
        // Rows k, m from column k on by G = [[conj(cs), conj(sn)], [-sn, cs]].
        for j in k..n {
            let (x, y) = (t[(k, j)], t[(m, j)]);
            t[(k, j)] = cs.conj() * x + sn.conj() * y;
            t[(m, j)] = -sn * x + cs * y;
        }
        // Columns k, m of T (rows up to m) and of U by G^H.
        let rotate = |mat: &mut DMatrix<Complex<f64>>, rows: usize| {
            for i in 0..rows {
                let (x, y) = (mat[(i, k)], mat[(i, m)]);
                mat[(i, k)] = x * cs + y * sn;
                mat[(i, m)] = -x * sn.conj() + y * cs.conj();
            }
        };
        rotate(&mut t, m + 1);
        rotate(&mut u, n);
        t[(m, k)] = Complex::new(0.0, 0.0);
    }
    (u, t)
}

/// The unit upper triangular `U` with `U_ij = -Σ_(i<k<=j) A_ik U_kj / den(i, j)`
/// above the diagonal: the eigenvectors of a triangular `A` (with `den = A_ii - A_jj`),
/// or the inverse of a unit upper triangular `A` (with `den = 1`).
fn unit_upper(
    a: &DMatrix<Complex<f64>>,
    den: impl Fn(usize, usize) -> Complex<f64>,
) -> DMatrix<Complex<f64>> {
    let n = a.nrows();
    let mut u = DMatrix::<Complex<f64>>::identity(n, n);
    for j in 0..n {
        for i in (0..j).rev() {
            let mut s = Complex::new(0.0, 0.0);
            for k in i + 1..=j {
                s += a[(i, k)] * u[(k, j)];
            }
            u[(i, j)] = -s / den(i, j);
        }
    }
    u
}

/// Eigenvectors `X`, eigenvalues `Λ` and `Y ≈ X^-1`.
type Decomposition = (
    DMatrix<Complex<f64>>,
    Vec<Complex<f64>>,
    DMatrix<Complex<f64>>,
);

/// An approximate eigen-decomposition `X`, `Λ`, `Y ≈ X^-1` of a real matrix, from its
/// complex Schur form; `None` if it does not converge or is not finite.
fn decompose(p: &DMatrix<f64>) -> Option<Decomposition> {
    let n = p.nrows();
    let (q, t) = nalgebra::linalg::Schur::try_new(p.clone(), EPS, 100 * n.max(1))?.unpack();
    let (q, t) = complex_schur(q, t);
    let lambda: Vec<Complex<f64>> = (0..n).map(|i| t[(i, i)]).collect();
    let big = t.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let smin = (EPS * big).max(f64::MIN_POSITIVE);
    // Eigenvectors of the triangular factor (unit diagonal), and their inverse.
    let v = unit_upper(&t, |i, j| {
        let den = t[(i, i)] - t[(j, j)];
        if den.norm() < smin {
            Complex::new(smin, 0.0)
        } else {
            den
        }
    });
    let w = unit_upper(&v, |_, _| Complex::new(1.0, 0.0));
    let x = &q * &v;
    let y = &w * q.adjoint();
    let finite = |m: &DMatrix<Complex<f64>>| m.iter().all(|z| z.re.is_finite() && z.im.is_finite());
    (finite(&x) && finite(&y) && lambda.iter().all(|z| z.re.is_finite() && z.im.is_finite()))
        .then_some((x, lambda, y))
}

/// The Collatz-Wielandt bound `max_i (N d)_i / d_i >= ρ(N)` for the nonnegative `N`,
/// with `d` from a few power steps on `N + r I` (`r` the last quotient: the shift
/// makes the steps converge where `N` alone cycles, as a coupled pair of roots does,
/// `[[0, a], [b, 0]]`), kept positive.
fn spectral_radius_bound(nm: &DMatrix<f64>) -> f64 {
    let n = nm.nrows();
    let mut d = vec![1.0; n];
    let mut nd = vec![0.0; n];
    let product = |d: &[f64], nd: &mut [f64]| {
        for (i, out) in nd.iter_mut().enumerate() {
            *out = (0..n).map(|j| nm[(i, j)] * d[j]).sum::<f64>();
        }
    };
    let quotient = |d: &[f64], nd: &[f64]| {
        nd.iter()
            .zip(d)
            .map(|(x, di)| x / di)
            .fold(
                0.0,
                |a: f64, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
            )
    };
    for _ in 0..POWER_STEPS {
        product(&d, &mut nd);
        let r = quotient(&d, &nd);
        let top = nd
            .iter()
            .zip(&d)
            .fold(0.0, |a: f64, (x, di)| a.max(x + r * di));
        if !(top.is_finite() && top > 0.0) {
            break;
        }
        for (di, x) in d.iter_mut().zip(&nd) {
            *di = (x + r * *di) / top + 1e-12;
        }
    }
    product(&d, &mut nd);
    quotient(&d, &nd) * (1.0 + (n + 4) as f64 * EPS)
}

/// `P X` for a real `P`, as two real products.
fn real_times(p: &DMatrix<f64>, x: &DMatrix<Complex<f64>>) -> DMatrix<Complex<f64>> {
    let re = p * x.map(|z| z.re);
    let im = p * x.map(|z| z.im);
    re.zip_map(&im, Complex::new)
}

/// The elementwise moduli of a complex matrix.
fn modulus(m: &DMatrix<Complex<f64>>) -> DMatrix<f64> {
    m.map(abs)
}

/// The test on the part `[x1, x2]` of the piece: the bound on the spectral radius
/// (below [`PASS`]: no root crosses the threshold there), infinite when a root is on
/// the strip at the centre or the decomposition fails.
fn test(piece: &Piece, series: &Series, (x1, x2): (f64, f64)) -> f64 {
    // Half-width about the rounded centre, rounded up.
    let xc = (x1 + x2) / 2.0;
    let h = (x2 - xc).max(xc - x1) * (1.0 + 2.0 * EPS);
    let [p0, p1, p2] = series.at(xc);
    let [e0, e1, e2] = &series.errors;
    let Some((x, lambda, y)) = decompose(&p0) else {
        return f64::INFINITY;
    };
    let n = p0.nrows();
    let c2 = 4.0 * (n + 4) as f64 * EPS;
    // The threshold strip of P over the part: W(x) times the state matrix's.
    let (w1, w2) = (piece.weight(piece.speed(x1)), piece.weight(piece.speed(x2)));
    let (wlo, whi) = (w1.min(w2), w1.max(w2));
    let strip = (
        piece.strip.0 * piece.scale * wlo,
        piece.strip.1 * piece.scale * whi,
    );
    let g = &y * real_times(&p1, &x);
    let mut mu = Vec::with_capacity(n);
    for (i, l) in lambda.iter().enumerate() {
        let dist = if l.re < strip.0 {
            strip.0 - l.re
        } else if l.re > strip.1 {
            l.re - strip.1
        } else {
            0.0
        };
        let drift = h * g[(i, i)].re.abs();
        // Less the rounding of the distance and the drift.
        let m = dist - drift - 4.0 * EPS * (l.re.abs() + strip.1.abs() + drift);
        if m.is_nan() || m <= 0.0 {
            return f64::INFINITY;
        }
        mu.push(m);
    }
    let (ay, ax) = (modulus(&y), modulus(&x));
    // Z and R with their rounding.
    let mut z = &y * &x;
    for i in 0..n {
        z[(i, i)] -= Complex::new(1.0, 0.0);
    }
    let ayax = &ay * &ax;
    let zb = modulus(&z) + &ayax * c2;
    let mut res = real_times(&p0, &x);
    for j in 0..n {
        for i in 0..n {
            res[(i, j)] -= x[(i, j)] * lambda[j];
        }
    }
    // E's bound, plus the errors of Pc and P' (Pc's error is a perturbation of the
    // matrix decomposed; P''s enters with t), plus G's rounding.
    let ebar = e0
        + (e1 + p1.abs() * c2) * h
        + (p2.abs() + e2) * (h * h / 2.0)
        + &series.third * (h * h * h / 6.0);
    let mut ax_lam = ax.clone();
    for (j, l) in lambda.iter().enumerate() {
        ax_lam.column_mut(j).scale_mut(l.norm());
    }
    let m1 = modulus(&res) + (p0.abs() * &ax + ax_lam) * c2 + ebar * &ax;
    let mut kbar = (&ay * m1) * (1.0 + c2);
    for j in 0..n {
        let gj = abs(g[(j, j)]);
        for i in 0..n {
            let off = if i == j { 0.0 } else { abs(g[(i, j)]) };
            kbar[(i, j)] += h * (off + zb[(i, j)] * gj);
        }
    }
    let nm = DMatrix::from_fn(n, n, |i, j| zb[(i, j)] + kbar[(i, j)] / mu[j]);
    if !nm.iter().all(|v| v.is_finite()) {
        return f64::INFINITY;
    }
    spectral_radius_bound(&nm)
}

/// Divides the part `[x1, x2]` of the piece into certified parts and brackets
/// narrower than `bracket_rel` times their upper end, by the test above, swept
/// upwards with steps that follow its bound; what is left when `max_tests` tests are
/// spent is uncertified. Returns the segments and the tests made.
pub(super) fn sweep(
    piece: &Piece,
    series: &Series,
    (x1, x2): (f64, f64),
    bracket_rel: f64,
    max_tests: usize,
) -> (Vec<Segment>, usize) {
    let mut out = Vec::new();
    let mut x = x1;
    let mut step = x2 - x1;
    let mut tests = 0;
    while x < x2 {
        if tests >= max_tests {
            push_segment(&mut out, piece.speed(x2), Kind::Uncertified);
            break;
        }
        // A part is never narrower than a bracket: `v2 - v1 = bracket_rel v2`.
        // (At least a few ulps, should rounding put the bracket's end at `x`.)
        let narrowest = piece
            .coordinate(piece.speed(x) / (1.0 - bracket_rel))
            .max(x + 8.0 * EPS)
            .min(x2);
        let mut hi = (x + step).max(narrowest).min(x2);
        // A sliver left at the end joins this part, unless the part is a bracket
        // (which must stay one: the sliver then comes next, as a bracket too).
        if hi > narrowest && x2 - hi <= 1e-3 * (hi - x) {
            hi = x2;
        }
        let at_floor = hi <= narrowest;
        tests += 1;
        let r = test(piece, series, (x, hi));
        if r < PASS {
            push_segment(&mut out, piece.speed(hi), Kind::Certified);
            step = (hi - x) * (0.7 / r).clamp(1.0, 2.0);
            x = hi;
        } else if at_floor {
            push_segment(&mut out, piece.speed(hi), Kind::Bracket);
            step = 2.0 * (hi - x);
            x = hi;
        } else {
            let shrink = if r.is_finite() {
                (0.7 / r).clamp(0.125, 0.5)
            } else {
                0.5
            };
            step = (hi - x) * shrink;
        }
    }
    (out, tests)
}

#[cfg(test)]
mod tests {
    use super::super::piece::test_piece;
    use super::*;

    /// Two oscillators with roots `a(v) ± i` and `a(v) + δ ± i`, `a(v) = k (v - 2)`,
    /// made non-normal by a fixed similarity: nearly equal roots that cross the
    /// imaginary axis at `v = 2` and `v = 2 - δ / k`.
    const K: f64 = 1e-3;

    fn pair(v: f64, delta: f64) -> DMatrix<f64> {
        let a1 = K * (v - 2.0);
        let a2 = a1 + delta;
        #[rustfmt::skip]
        let d = DMatrix::from_row_slice(4, 4, &[
            a1, -1.0, 0.0, 0.0,
            1.0, a1, 0.0, 0.0,
            0.0, 0.0, a2, -1.0,
            0.0, 0.0, 1.0, a2,
        ]);
        #[rustfmt::skip]
        let s = DMatrix::from_row_slice(4, 4, &[
            1.0, 0.3, 0.2, 0.0,
            0.0, 1.0, 0.5, 0.1,
            0.2, 0.0, 1.0, 0.4,
            0.0, 0.1, 0.0, 1.0,
        ]);
        let si = s.clone().try_inverse().expect("regular");
        &s * d * si
    }

    fn piece_of(delta: f64, range: (f64, f64)) -> Piece {
        test_piece(|v| pair(v, delta), range, (0, 4))
    }

    #[test]
    fn nearly_equal_roots_are_certified_apart_from_their_crossings() {
        let delta = 1e-7;
        let crossings = [2.0 - delta / K, 2.0];
        let piece = piece_of(delta, (1.5, 3.0));
        let series = Series::of(&piece).expect("series");
        let bracket_rel = 1e-6;
        let (segments, tests) = sweep(&piece, &series, (-1.0, 1.0), bracket_rel, 8192);
        assert!(tests < 8192, "{tests}");
        let mut from = piece.a;
        let mut bracketed = 0.0;
        for s in &segments {
            let inside: Vec<_> = crossings
                .iter()
                .filter(|&&c| c > from && c <= s.hi)
                .collect();
            match s.kind {
                Kind::Certified => assert!(inside.is_empty(), "[{from}, {}] {inside:?}", s.hi),
                Kind::Bracket => bracketed += s.hi - from,
                Kind::Uncertified => panic!("uncertified [{from}, {}]", s.hi),
            }
            from = s.hi;
        }
        assert_eq!(from, piece.b);
        // Each crossing in a bracket, and the brackets few: at most a few bracket
        // widths around each crossing.
        for c in crossings {
            let mut from = piece.a;
            let covering = segments.iter().find(|s| {
                let hit = c > from && c <= s.hi;
                from = s.hi;
                hit
            });
            assert_eq!(covering.map(|s| s.kind), Some(Kind::Bracket), "{c}");
        }
        assert!(bracketed <= 16.0 * bracket_rel * piece.b, "{bracketed}");
    }

    #[test]
    fn a_root_on_the_threshold_at_the_centre_fails_the_test() {
        let piece = piece_of(0.0, (1.5, 2.5));
        let series = Series::of(&piece).expect("series");
        // The centre of the part is v = 2, where both pairs are on the axis.
        let x = piece.coordinate(2.0);
        assert_eq!(test(&piece, &series, (x - 1e-3, x + 1e-3)), f64::INFINITY);
        // Away from it the same width passes.
        let y = piece.coordinate(2.3);
        assert!(test(&piece, &series, (y - 1e-3, y + 1e-3)) < PASS);
    }

    #[test]
    fn the_collatz_wielandt_quotient_bounds_the_spectral_radius() {
        // ρ = 1 (eigenvalues ±1), badly scaled: the quotient of the all-ones vector is
        // 100, the power steps bring it near 1.
        let m = DMatrix::from_row_slice(2, 2, &[0.0, 100.0, 0.01, 0.0]);
        let r = spectral_radius_bound(&m);
        assert!((1.0..1.01).contains(&r), "{r}");
        let m = DMatrix::from_row_slice(3, 3, &[0.5, 0.1, 0.0, 0.2, 0.3, 0.1, 0.0, 0.4, 0.2]);
        let rho = m
            .clone()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let r = spectral_radius_bound(&m);
        assert!(r >= rho && r <= rho * 1.01, "{r} {rho}");
    }

    #[test]
    fn the_decomposition_has_small_residuals() {
        let a = pair(2.3, 1e-7);
        let (x, lambda, y) = decompose(&a).expect("decomposition");
        let ac = a.map(|v| Complex::new(v, 0.0));
        let res = &ac * &x - &x * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(lambda));
        let z = &y * &x - DMatrix::identity(4, 4);
        assert!(res.iter().all(|v| v.norm() < 1e-12), "{res}");
        assert!(z.iter().all(|v| v.norm() < 1e-9), "{z}");
    }

    #[test]
    fn entries_outside_the_declared_range_disable_the_series() {
        // Upper triangular: the characteristic polynomial (s - a)(s - d) is in the
        // declared range, the coupling v^5 is not.
        let f = |v: f64| {
            DMatrix::from_row_slice(2, 2, &[-1.0 - 0.1 * v, v.powi(5), 0.0, -2.0 + 0.1 * v])
        };
        // Declared wide enough, the same matrix gives a series.
        for (hi, usable) in [(2, false), (5, true)] {
            let piece = test_piece(f, (1.0, 2.0), (0, hi));
            assert_eq!(Series::of(&piece).is_some(), usable, "({hi})");
        }
    }

    #[test]
    fn structural_zero_states_are_deflated() {
        // State 0 is an ignorable coordinate: its column is zero.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, -1.0, 2.0, 0.0, 3.0, -4.0]);
        assert_eq!(deflate(&[a.clone(), a * 2.0], 3), vec![1, 2]);
    }
}
