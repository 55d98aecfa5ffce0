//! Options and result of the critical-speed searches.

use nalgebra::Complex;

use super::error::{AnalysisError, Result};

/// How close to the imaginary axis a root may be and still count as not growing.
///
/// A root counts as unstable when its real part exceeds the threshold `σ`. The
/// threshold guards against rounding: a conservative system (a rolling disc above its
/// critical speed, a gyroscopically stabilised top) is only *marginally* stable, its
/// roots purely imaginary, and their computed real parts are noise of order
/// `ε ·` [`spectral_scale`](super::spectral_scale) of either sign.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// `σ = r · spectral_scale(A)`, re-evaluated at every speed. The default, `1e-10`,
    /// is about `10^6` times the rounding noise of the real parts of a well-conditioned
    /// eigenvalue; it shifts the reported crossing from the zero crossing of the margin
    /// by `σ / (dg/dv)`, about `1e-10` relative for a transversal crossing.
    Relative(f64),
    /// `σ` itself, in the units of the eigenvalues (1/s for a time-domain model).
    Absolute(f64),
}

impl Default for Tolerance {
    fn default() -> Tolerance {
        Tolerance::Relative(1e-10)
    }
}

impl Tolerance {
    /// The threshold `σ` for a matrix of the given spectral scale.
    pub fn threshold(&self, spectral_scale: f64) -> f64 {
        match *self {
            Tolerance::Relative(r) => r * spectral_scale,
            Tolerance::Absolute(a) => a,
        }
    }

    fn validate(&self) -> Result<()> {
        let (name, x) = match *self {
            Tolerance::Relative(r) => ("relative", r),
            Tolerance::Absolute(a) => ("absolute", a),
        };
        if x.is_finite() && x >= 0.0 {
            Ok(())
        } else {
            Err(AnalysisError::InvalidOption {
                what: format!("{name} stability tolerance must be finite and >= 0, got {x}"),
            })
        }
    }
}

/// Options of [`critical_speed`](super::critical_speed) and
/// [`critical_speed_routh`](super::critical_speed_routh).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalSpeedOptions {
    /// Number of equally spaced speeds scanned in `[lo, hi]`, both ends included
    /// (at least 2; default 16). The scan stops at the first sample whose verdict
    /// differs from the verdict at `lo`, so a crossing near `lo` costs few samples. A
    /// window of the other verdict that lies strictly between two samples is found
    /// only when the stability margin hints at it (see
    /// [`critical_speed`](super::critical_speed)); otherwise it is missed, and the
    /// search reports the next change it sees (or [`AnalysisError::NoCrossing`]). Use
    /// more samples for a model with narrow windows of stability or instability.
    pub samples: usize,
    /// The stability threshold on real parts (default `Relative(1e-10)`).
    pub tolerance: Tolerance,
    /// The root finder stops when the bracket is narrower than `rel_tol` times its
    /// upper end (default `1e-10`; values below machine epsilon stop at adjacent
    /// floats).
    pub rel_tol: f64,
    /// Root-finding steps at most before [`AnalysisError::NotConverged`] (default
    /// 200). The ITP root finder takes at most one step more than bisection would:
    /// `log2(spacing / (rel_tol · speed)) + 1` steps for a sample spacing `spacing`,
    /// about 35 with the defaults, and usually 5 to 8 on a smooth margin; when the
    /// Routh route's deciding pivot changes it restarts (at most twice), so about three
    /// times that at worst.
    pub max_bisections: usize,
}

impl Default for CriticalSpeedOptions {
    fn default() -> CriticalSpeedOptions {
        CriticalSpeedOptions {
            samples: 16,
            tolerance: Tolerance::default(),
            rel_tol: 1e-10,
            max_bisections: 200,
        }
    }
}

impl CriticalSpeedOptions {
    /// Checks the options and the interval `[lo, hi]`.
    pub(crate) fn validate(&self, lo: f64, hi: f64) -> Result<()> {
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(AnalysisError::BadInterval { lo, hi });
        }
        if lo <= 0.0 {
            return Err(AnalysisError::NonPositiveSpeed { speed: lo });
        }
        if hi <= lo {
            return Err(AnalysisError::BadInterval { lo, hi });
        }
        if self.samples < 2 {
            return Err(AnalysisError::InvalidOption {
                what: format!("samples must be at least 2, got {}", self.samples),
            });
        }
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0) {
            return Err(AnalysisError::InvalidOption {
                what: format!("rel_tol must be finite and > 0, got {}", self.rel_tol),
            });
        }
        self.tolerance.validate()
    }
}

/// Which way stability changes at a crossing, as the speed increases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Stable below the critical speed, unstable above (flutter, hunting, a weave).
    BecomesUnstable,
    /// Unstable below the critical speed, stable above (self-stability of a bicycle
    /// or a rolling disc, a sleeping top).
    BecomesStable,
}

/// A change of stability found by a critical-speed search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// The critical speed: the midpoint of the final bracket.
    pub speed: f64,
    /// The final bracket `(lower, upper)` of the change of verdict, narrower than
    /// `rel_tol` times `upper`.
    pub bracket: (f64, f64),
    /// Which way stability changes.
    pub direction: Direction,
    /// Frequency in hertz of the critical root, `|Im λ| / 2π`: 0 when a real root
    /// crosses (a divergence), positive at a Hopf (flutter) crossing.
    pub frequency_hz: f64,
    /// The critical root `λ` at the unstable end of the bracket (of a pair, the one
    /// with `Im λ ≥ 0`), on the threshold line: `Re λ ≈ σ`.
    pub eigenvalue: Complex<f64>,
}
