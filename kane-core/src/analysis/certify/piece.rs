//! One piece of the speed range: the characteristic polynomial at Chebyshev nodes,
//! from which it is known at every speed of the piece by Lagrange interpolation; as
//! balls of its coefficients from the node matrices ([`Piece::light`]), or as the
//! eigenvalues there ([`Piece::complete`]).

use nalgebra::{Complex, DMatrix};

use super::super::error::{AnalysisError, Result};
use super::super::kernel::Work;
use super::super::options::Tolerance;
use super::ball::Ball;
use super::berkowitz;

/// Largest number of interpolation nodes (a degree range wider than 200).
pub(super) const MAX_NODES: usize = 201;

/// A root within this fraction of a node's spectral scale of zero, at every node and at
/// the check speed, is a structural zero root (an ignorable coordinate's double zero
/// root, say) and is divided out.
const ZERO_ROOT: f64 = 1e-7;

/// The interpolation nodes a piece of the exponent range `(jlo, jhi)` takes.
pub(super) fn node_count((jlo, jhi): (i32, i32)) -> usize {
    usize::try_from(jhi - jlo)
        .unwrap_or(usize::MAX)
        .saturating_add(1)
}

/// The roots within [`ZERO_ROOT`] of the spectral scale `scale` of zero.
pub(super) fn zero_roots(roots: &[Complex<f64>], scale: f64) -> usize {
    roots
        .iter()
        .filter(|z| z.norm() <= ZERO_ROOT * scale)
        .count()
}

/// A root whose real part (normalised) is this small at two nodes or more makes the
/// piece marginal: a conservative system's roots on the imaginary axis (real parts of
/// rounding size), which no exclusion by moduli can separate from the threshold line
/// just beside them. A slow but damped root (real part well above rounding, however
/// small against the spectral scale) is not marginal: the exclusion resolves it.
const MARGINAL: f64 = 1e-12;

/// The check speed's coordinate, `2 - √5` (the golden section of `[-1, 1]`, off the
/// nodes).
const X_CHECK: f64 = 2.0 * 0.381_966_011_250_105_1 - 1.0;

/// Allowance, relative to each entry, for the rounding of a state matrix as the model
/// evaluates it (`256 ε`, tens of operations per entry).
pub(super) const EVALUATION: f64 = 256.0 * f64::EPSILON;

/// Agreement required at the check speed between the interpolated characteristic
/// polynomial and the one from that speed's eigenvalues, relative to the size of the
/// interpolation's terms.
const CHECK: f64 = 1e-6;

/// The interpolation data of one piece `[a, b]` of the speed range.
///
/// With `jlo <= 0 <= jhi` the exponent range of the speed in the coefficients of the
/// characteristic polynomial `p(s, v)`, `q(s, v) = (v / b)^(-jlo) p(s, v)` is a
/// polynomial of degree `D - 1 = jhi - jlo` in `v` with the same roots in `s`, so
/// `q(s, v) = Σ_k ℓ_k(x) q(s, v_k)` exactly, with `x = (v - mid) / half` and `ℓ_k` the
/// Lagrange basis on the `D` Chebyshev nodes `x_k`; `q(s, v_k) = W_k Π_i (s - ν_ki)`
/// with `W_k = (v_k / b)^(-jlo)` and `ν_ki` the eigenvalues at `v_k`.
/// Everything in `s` is normalised by the largest spectral scale `scale` of the
/// nodes.
pub(super) struct Piece {
    /// Lower end of the piece.
    pub a: f64,
    /// Upper end.
    pub b: f64,
    /// Nodes in `[-1, 1]`.
    pub x: Vec<f64>,
    /// `1 / Π_{j≠k} (x_k - x_j)`.
    pub c: Vec<f64>,
    /// `W_k`.
    pub w: Vec<f64>,
    /// The eigenvalues at each node, structural zeros divided out, normalised (empty
    /// until [`Piece::complete`]).
    pub roots: Vec<Vec<Complex<f64>>>,
    /// The characteristic polynomials at the nodes as balls, normalised, descending
    /// (set by [`Piece::light`]; empty otherwise).
    pub coefficients: Vec<Vec<Ball>>,
    /// Eigenvalues and spectral scales at the nodes and the check speed, computed
    /// with the matrices where no balls are taken, for [`Piece::complete`].
    pub pending: Vec<(Vec<Complex<f64>>, f64)>,
    /// The real parts (normalised) over which the verdict's threshold ranges.
    pub strip: (f64, f64),
    /// Beyond this modulus (normalised) no root lies at any speed of the piece.
    pub omega: f64,
    /// Roots on the threshold line at two nodes or more (see [`MARGINAL`]).
    pub marginal: bool,
    /// Matrices evaluated.
    pub evaluations: usize,
    /// The state matrices at the nodes, and the check coordinate with the matrix
    /// there, for the test by eigenvectors (`perturb.rs`, which checks its series
    /// against the latter); `None` in a piece built by hand for a test.
    pub matrices: Option<(Vec<DMatrix<f64>>, f64, DMatrix<f64>)>,
    /// The largest spectral scale of the nodes (what `roots`, `strip` and `omega` are
    /// normalised by).
    pub scale: f64,
    /// The lowest exponent of the speed (`W(v) = (v / b)^(-jlo)`).
    pub jlo: i32,
}

impl Piece {
    /// The speed at `x` (exactly the piece's ends at `x = ±1`).
    pub fn speed(&self, x: f64) -> f64 {
        if x == -1.0 {
            return self.a;
        }
        if x == 1.0 {
            return self.b;
        }
        let (mid, half) = ((self.a + self.b) / 2.0, (self.b - self.a) / 2.0);
        mid + half * x
    }

    /// The coordinate `x` of a speed (the inverse of [`Piece::speed`]).
    pub fn coordinate(&self, v: f64) -> f64 {
        let (mid, half) = ((self.a + self.b) / 2.0, (self.b - self.a) / 2.0);
        (v - mid) / half
    }

    /// `ℓ_k(x)` for every node.
    pub fn basis(&self, x: f64, out: &mut Vec<f64>) {
        out.clear();
        for k in 0..self.x.len() {
            let mut p = self.c[k];
            for (j, xj) in self.x.iter().enumerate() {
                if j != k {
                    p *= x - xj;
                }
            }
            out.push(p);
        }
    }

    /// Builds the piece `[a, b]`: eigenvalues at the nodes and at a check speed, the
    /// structural zeros, the tail bound, and the check that the interpolation of the
    /// characteristic polynomial holds at the check speed (else the declared degrees
    /// are wrong: [`AnalysisError::SpeedDegrees`]).
    #[cfg(test)]
    pub fn build(
        state_at: &mut dyn FnMut(f64) -> Result<DMatrix<f64>>,
        (a, b): (f64, f64),
        (jlo, jhi): (i32, i32),
        tolerance: Tolerance,
        work: &mut Work,
    ) -> Result<Piece> {
        let mut piece = Piece::nodes(state_at, (a, b), (jlo, jhi), tolerance, work, None)?;
        piece.complete(work, (jlo, jhi))?;
        Ok(piece)
    }

    /// The piece without eigenvalues: the node matrices, their spectral scales, the
    /// threshold strip, and the characteristic polynomials at the nodes as balls
    /// ([`Piece::coefficients`], by `berkowitz.rs`) with the check of the interpolation
    /// on them; [`Piece::complete`] adds the rest. With `false` when the balls cannot
    /// be used: a node polynomial whose constant term holds zero (a structural zero root,
    /// or one too close to call), or not finite.
    pub fn light(
        state_at: &mut dyn FnMut(f64) -> Result<DMatrix<f64>>,
        (a, b): (f64, f64),
        (jlo, jhi): (i32, i32),
        tolerance: Tolerance,
        work: &mut Work,
    ) -> Result<(Piece, bool)> {
        let mut balls = Vec::new();
        let mut piece = Piece::nodes(
            state_at,
            (a, b),
            (jlo, jhi),
            tolerance,
            work,
            Some(&mut balls),
        )?;
        let Some(check) = balls.pop() else {
            return Ok((piece, false));
        };
        let coefficients = balls;
        let n = check.len() - 1;
        let usable = coefficients
            .iter()
            .chain([&check])
            .all(|c| c.iter().all(|b| b.c.is_finite() && b.r.is_finite()) && c[n].excludes_zero());
        if !usable {
            return Ok((piece, false));
        }
        piece.verify_coefficients(X_CHECK, &coefficients, &check, (jlo, jhi))?;
        piece.coefficients = coefficients;
        Ok((piece, true))
    }

    /// The node matrices (and the check speed's), the nodes' weights, the spectral
    /// scale and the strip: what both [`Piece::build`] and [`Piece::light`] need; with
    /// `balls`, the node polynomials (then the check speed's) as balls, normalised,
    /// when the guard is tried at the matrices' size (else left empty).
    fn nodes(
        state_at: &mut dyn FnMut(f64) -> Result<DMatrix<f64>>,
        (a, b): (f64, f64),
        (jlo, jhi): (i32, i32),
        tolerance: Tolerance,
        work: &mut Work,
        mut balls: Option<&mut Vec<Vec<Ball>>>,
    ) -> Result<Piece> {
        let d = node_count((jlo, jhi));
        if d > MAX_NODES {
            return Err(AnalysisError::InvalidOption {
                what: format!(
                    "speed degrees ({jlo}, {jhi}) need {d} interpolation nodes, more than {MAX_NODES}"
                ),
            });
        }
        let x: Vec<f64> = (0..d)
            .map(|k| ((2 * k + 1) as f64 * std::f64::consts::PI / (2 * d) as f64).cos())
            .collect();
        let c: Vec<f64> = (0..d)
            .map(|k| {
                let p: f64 = (0..d).filter(|&j| j != k).map(|j| x[k] - x[j]).product();
                1.0 / p
            })
            .collect();
        let mut piece = Piece {
            a,
            b,
            x,
            c,
            w: Vec::with_capacity(d),
            roots: Vec::new(),
            coefficients: Vec::new(),
            pending: Vec::new(),
            strip: (0.0, 0.0),
            omega: 0.0,
            marginal: false,
            evaluations: 0,
            matrices: None,
            scale: 1.0,
            jlo,
        };
        // The matrices and spectral scales at the nodes, then at the check speed.
        let mut scales = Vec::with_capacity(d + 1);
        let mut mats: Vec<DMatrix<f64>> = Vec::with_capacity(d + 1);
        let mut scratch = berkowitz::Scratch::take();
        let mut exact = true;
        for &xk in piece.x.iter().chain([&X_CHECK]) {
            let m = state_at(piece.speed(xk))?;
            piece.evaluations += 1;
            if let Some(first) = mats.first() {
                super::super::check::shape(&m, first.nrows(), first.ncols(), "state matrix")?;
            }
            if let Some(out) = balls.as_deref_mut()
                && super::guard::tried(m.nrows(), d)
            {
                let scale = work.load(&m, "state matrix")?;
                scales.push(scale);
                // Balancing is an exact similarity unless an entry passed through
                // the subnormal range; then the balls are not taken.
                exact &= berkowitz::exactly_scaled(m.as_slice(), work.balanced());
                let mut c = Vec::with_capacity(m.nrows() + 1);
                let floor = EVALUATION * scale;
                berkowitz::charpoly(
                    work.balanced(),
                    m.nrows(),
                    (EVALUATION, floor),
                    &mut scratch,
                    &mut c,
                );
                out.push(c);
            } else {
                // No guard on balls at this size: the eigenvalues now (the scale is
                // theirs), kept for `complete`.
                let mut ev = Vec::new();
                let scale = work.eigenvalues(&m, &mut ev)?;
                scales.push(scale);
                piece.pending.push((ev, scale));
            }
            mats.push(m);
        }
        scratch.give();
        let scale = scales.iter().copied().fold(0.0, f64::max);
        piece.scale = if scale > 0.0 { scale } else { 1.0 };
        if !exact && let Some(out) = balls.as_deref_mut() {
            out.clear();
        }
        // The balls normalised: coefficient j times (1 / scale)^j, the quotient's
        // rounding in the ball.
        if let Some(out) = balls {
            let q = 1.0 / piece.scale;
            let f = Ball::new(q, f64::EPSILON * q);
            for c in out.iter_mut() {
                let mut power = Ball::exact(1.0);
                for (j, cj) in c.iter_mut().enumerate() {
                    if j > 0 {
                        power = power * f;
                    }
                    *cj = *cj * power;
                }
            }
        }
        // The verdict's threshold over the piece (between nodes the spectral scale is
        // assumed to stay within a factor 2 of the nodes' range).
        let (tmin, tmax) = scales
            .iter()
            .map(|&s| tolerance.threshold(s))
            .fold((f64::INFINITY, 0.0f64), |(l, h), t| (l.min(t), h.max(t)));
        piece.strip = match tolerance {
            Tolerance::Absolute(_) => (tmin / piece.scale, tmax / piece.scale),
            Tolerance::Relative(_) => (tmin / 2.0 / piece.scale, tmax * 2.0 / piece.scale),
        };
        piece.w = piece
            .x
            .iter()
            .map(|&xk| piece.weight(piece.speed(xk)))
            .collect();
        piece.matrices = mats.pop().map(|m| (mats, X_CHECK, m));
        Ok(piece)
    }

    /// The eigenvalues at the nodes and at the check speed, the structural zeros, the
    /// tail bound, and the check of the interpolation on the eigenvalues.
    pub fn complete(&mut self, work: &mut Work, (jlo, jhi): (i32, i32)) -> Result<()> {
        let Some((mats, x_check, at_check)) = self.matrices.as_ref() else {
            return Ok(());
        };
        let x_check = *x_check;
        let scale = self.scale;
        let mut raw = std::mem::take(&mut self.pending);
        if raw.len() != mats.len() + 1 {
            raw.clear();
            for m in mats.iter().chain([at_check]) {
                let mut ev = Vec::new();
                let s = work.eigenvalues(m, &mut ev)?;
                raw.push((ev, s));
            }
        }
        // Structural zero roots: as many as every speed has.
        let zeros = raw
            .iter()
            .map(|(ev, s)| zero_roots(ev, *s))
            .min()
            .unwrap_or(0);
        let mut deflated: Vec<Vec<Complex<f64>>> = raw
            .into_iter()
            .map(|(mut ev, _)| {
                ev.sort_by(|p, q| p.norm().total_cmp(&q.norm()));
                ev.drain(..zeros);
                ev.iter_mut().for_each(|z| *z /= scale);
                ev
            })
            .collect();
        let check = deflated.pop().unwrap_or_default();
        self.roots = deflated;
        let near_line = self
            .roots
            .iter()
            .filter(|r| r.iter().any(|z| z.re.abs() <= MARGINAL))
            .count();
        self.marginal = near_line >= 2;
        // The tail: for |s| >= omega, |q(s, v)| >= |s|^m ((a/b)^(-jlo) - Λ (e^(Σ|ν|/|s|) - 1))
        // > 0 with a factor 4 to spare (Λ bounds the Lebesgue function of the nodes).
        let (a, b) = (self.a, self.b);
        let d = self.x.len();
        let lebesgue = 2.0 / std::f64::consts::PI * ((d + 1) as f64).ln() + 1.0;
        let least = (a / b).powi(-jlo);
        let sum = self
            .roots
            .iter()
            .map(|r| r.iter().map(|z| z.norm()).sum::<f64>())
            .fold(0.0, f64::max);
        let largest = self
            .roots
            .iter()
            .flatten()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        self.omega = (sum / (1.0 + least / (4.0 * lebesgue)).ln())
            .max(2.0 * largest)
            .max(4.0 * self.strip.1)
            .max(f64::MIN_POSITIVE);
        if !self.omega.is_finite() {
            return Err(AnalysisError::NotFinite {
                what: format!("eigenvalue bound over the speeds [{a}, {b}]"),
            });
        }
        self.verify(
            x_check,
            self.weight(self.speed(x_check)),
            &check,
            (jlo, jhi),
        )
    }

    /// Checks the interpolation of the node polynomials' balls against the check
    /// speed's, coefficient by coefficient (as [`Piece::verify`] on values).
    fn verify_coefficients(
        &self,
        x: f64,
        nodes: &[Vec<Ball>],
        at: &[Ball],
        degrees: (i32, i32),
    ) -> Result<()> {
        let mut basis = Vec::new();
        self.basis(x, &mut basis);
        let weight = self.weight(self.speed(x));
        for (j, direct) in at.iter().enumerate() {
            let (mut f, mut size, mut r) = (0.0, 0.0, 0.0);
            for ((l, w), c) in basis.iter().zip(&self.w).zip(nodes) {
                f += l * w * c[j].c;
                size += (l * w * c[j].c).abs();
                r += (l * w).abs() * c[j].r;
            }
            // Not `diff > bound`: a NaN is wrong too; a coefficient zero at every
            // node and at the check speed is right.
            let bound = CHECK * (size + (weight * direct.c).abs()) + r + weight * direct.r;
            let wrong = !matches!(
                (f - weight * direct.c).abs().partial_cmp(&bound),
                Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
            );
            if wrong {
                return Err(self.wrong_degrees(x, degrees));
            }
        }
        Ok(())
    }

    /// The error for declared degrees that do not interpolate at the coordinate `x`.
    fn wrong_degrees(&self, x: f64, (lo, hi): (i32, i32)) -> AnalysisError {
        AnalysisError::SpeedDegrees {
            lo,
            hi,
            speed: self.speed(x),
        }
    }

    /// `W(v) = (v / b)^(-jlo)`.
    pub fn weight(&self, v: f64) -> f64 {
        (v / self.b).powi(-self.jlo)
    }

    /// The interpolated `q(s, v)` and the size of its terms, `Σ_k |ℓ_k| W_k |Π|`.
    fn interpolate(&self, basis: &[f64], s: Complex<f64>) -> (Complex<f64>, f64) {
        let mut f = Complex::new(0.0, 0.0);
        let mut size = 0.0;
        for ((l, w), roots) in basis.iter().zip(&self.w).zip(&self.roots) {
            let p: Complex<f64> = roots.iter().map(|z| s - z).product();
            f += p * (l * w);
            size += (l * w).abs() * p.norm();
        }
        (f, size)
    }

    /// Checks the interpolation against the eigenvalues at the check speed, at a few
    /// points of the threshold line.
    fn verify(
        &self,
        x: f64,
        weight: f64,
        roots: &[Complex<f64>],
        degrees: (i32, i32),
    ) -> Result<()> {
        let mut basis = Vec::new();
        self.basis(x, &mut basis);
        let line = (self.strip.0 + self.strip.1) / 2.0;
        let big = roots.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for omega in [0.0, 0.3 * big, big, 1.7 * big + 1.0] {
            let s = Complex::new(line + 0.5 * big + 0.1, omega);
            let (f, size) = self.interpolate(&basis, s);
            let direct: Complex<f64> =
                roots.iter().map(|z| s - z).product::<Complex<f64>>() * weight;
            let wrong = roots.len() != self.roots.first().map_or(0, Vec::len)
                || (f - direct)
                    .norm()
                    .partial_cmp(&(CHECK * (size + direct.norm())))
                    != Some(std::cmp::Ordering::Less);
            if wrong {
                return Err(self.wrong_degrees(x, degrees));
            }
        }
        Ok(())
    }
}

/// A piece of `state_at` on `[a, b]` with the default threshold, for tests.
#[cfg(test)]
pub(super) fn test_piece(
    mut state_at: impl FnMut(f64) -> DMatrix<f64>,
    (a, b): (f64, f64),
    degrees: (i32, i32),
) -> Piece {
    let mut f = |v: f64| Ok(state_at(v));
    Piece::build(
        &mut f,
        (a, b),
        degrees,
        Tolerance::default(),
        &mut Work::new(),
    )
    .expect("piece")
}
