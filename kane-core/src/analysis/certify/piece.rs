//! One piece of the speed range: the characteristic polynomial's values at Chebyshev
//! nodes (as the eigenvalues there), from which it is known at every speed of the
//! piece by Lagrange interpolation.

use nalgebra::{Complex, DMatrix};

use super::super::error::{AnalysisError, Result};
use super::super::kernel::Work;
use super::super::options::Tolerance;

/// Largest number of interpolation nodes (a degree range wider than 200).
pub(super) const MAX_NODES: usize = 201;

/// A root within this fraction of a node's spectral scale of zero, at every node and at
/// the check speed, is a structural zero root (an ignorable coordinate's double zero
/// root, say) and is divided out.
const ZERO_ROOT: f64 = 1e-7;

/// A root whose real part (normalised) is this small at two nodes or more makes the
/// piece marginal: a conservative system's roots on the imaginary axis (real parts of
/// rounding size), which no exclusion by moduli can separate from the threshold line
/// just beside them. A slow but damped root (real part well above rounding, however
/// small against the spectral scale) is not marginal: the exclusion resolves it.
const MARGINAL: f64 = 1e-12;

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
    /// The eigenvalues at each node, structural zeros divided out, normalised.
    pub roots: Vec<Vec<Complex<f64>>>,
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
    pub fn build(
        state_at: &mut dyn FnMut(f64) -> Result<DMatrix<f64>>,
        (a, b): (f64, f64),
        (jlo, jhi): (i32, i32),
        tolerance: Tolerance,
        work: &mut Work,
    ) -> Result<Piece> {
        let d = usize::try_from(jhi - jlo)
            .unwrap_or(usize::MAX)
            .saturating_add(1);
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
            roots: Vec::with_capacity(d),
            strip: (0.0, 0.0),
            omega: 0.0,
            marginal: false,
            evaluations: 0,
            matrices: None,
            scale: 1.0,
            jlo,
        };
        // Raw eigenvalues and spectral scales at the nodes, then at the check speed.
        let x_check = 2.0 * 0.381_966_011_250_105_1 - 1.0;
        let mut raw: Vec<(Vec<Complex<f64>>, f64)> = Vec::with_capacity(d + 1);
        let mut mats = Vec::with_capacity(d + 1);
        for &xk in piece.x.iter().chain([&x_check]) {
            let v = piece.speed(xk);
            let m = state_at(v)?;
            piece.evaluations += 1;
            let mut ev = Vec::new();
            let scale = work.eigenvalues(&m, &mut ev)?;
            raw.push((ev, scale));
            mats.push(m);
        }
        let scale = raw.iter().map(|r| r.1).fold(0.0, f64::max);
        let scale = if scale > 0.0 { scale } else { 1.0 };
        piece.scale = scale;
        // The verdict's threshold over the piece (between nodes the spectral scale is
        // assumed to stay within a factor 2 of the nodes' range).
        let thresholds: Vec<f64> = raw.iter().map(|r| tolerance.threshold(r.1)).collect();
        let (tmin, tmax) = thresholds
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(l, h), t| (l.min(*t), h.max(*t)));
        piece.strip = match tolerance {
            Tolerance::Absolute(_) => (tmin / scale, tmax / scale),
            Tolerance::Relative(_) => (tmin / 2.0 / scale, tmax * 2.0 / scale),
        };
        // Structural zero roots: as many as every speed has.
        let zeros = raw
            .iter()
            .map(|(ev, s)| ev.iter().filter(|z| z.norm() <= ZERO_ROOT * s).count())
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
        piece.roots = deflated;
        piece.w = piece
            .x
            .iter()
            .map(|&xk| piece.weight(piece.speed(xk)))
            .collect();
        let near_line = piece
            .roots
            .iter()
            .filter(|r| r.iter().any(|z| z.re.abs() <= MARGINAL))
            .count();
        piece.marginal = near_line >= 2;
        // The tail: for |s| >= omega, |q(s, v)| >= |s|^m ((a/b)^(-jlo) - Λ (e^(Σ|ν|/|s|) - 1))
        // > 0 with a factor 4 to spare (Λ bounds the Lebesgue function of the nodes).
        let lebesgue = 2.0 / std::f64::consts::PI * ((d + 1) as f64).ln() + 1.0;
        let least = (a / b).powi(-jlo);
        let sum = piece
            .roots
            .iter()
            .map(|r| r.iter().map(|z| z.norm()).sum::<f64>())
            .fold(0.0, f64::max);
        let largest = piece
            .roots
            .iter()
            .flatten()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        piece.omega = (sum / (1.0 + least / (4.0 * lebesgue)).ln())
            .max(2.0 * largest)
            .max(4.0 * piece.strip.1)
            .max(f64::MIN_POSITIVE);
        if !piece.omega.is_finite() {
            return Err(AnalysisError::NotFinite {
                what: format!("eigenvalue bound over the speeds [{a}, {b}]"),
            });
        }
        piece.verify(
            x_check,
            piece.weight(piece.speed(x_check)),
            &check,
            (jlo, jhi),
        )?;
        piece.matrices = mats.pop().map(|m| (mats, x_check, m));
        Ok(piece)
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
                return Err(AnalysisError::SpeedDegrees {
                    lo: degrees.0,
                    hi: degrees.1,
                    speed: self.speed(x),
                });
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
