//! Bracketing a change of a boolean verdict on a grid, then bisecting it.

use super::error::{AnalysisError, Result};
use super::options::CriticalSpeedOptions;

/// The final bracket of a change of the verdict `unstable(v)`.
pub(crate) struct Bracket {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// The verdict at `lo` (the opposite holds at `hi`).
    pub unstable_lo: bool,
}

impl Bracket {
    /// The midpoint.
    pub fn mid(&self) -> f64 {
        self.lo + (self.hi - self.lo) / 2.0
    }

    /// The end where the verdict is *stable*.
    pub fn stable_end(&self) -> f64 {
        if self.unstable_lo { self.hi } else { self.lo }
    }

    /// The end where the verdict is *unstable*.
    pub fn unstable_end(&self) -> f64 {
        if self.unstable_lo { self.lo } else { self.hi }
    }
}

/// The `i`-th of `samples` equally spaced speeds in `[lo, hi]`, ends exact.
fn sample(lo: f64, hi: f64, i: usize, samples: usize) -> f64 {
    if i + 1 == samples {
        hi
    } else {
        lo + (hi - lo) * (i as f64 / (samples - 1) as f64)
    }
}

/// Scans the grid of `opts.samples` speeds from `lo` upwards for the first interval
/// where `unstable` changes value, then bisects that interval to `opts.rel_tol`.
/// `None` when the verdict is the same at every sample. `opts` and the interval must
/// have been validated.
pub(crate) fn first_change(
    lo: f64,
    hi: f64,
    opts: &CriticalSpeedOptions,
    unstable: &mut dyn FnMut(f64) -> Result<bool>,
) -> Result<Option<Bracket>> {
    let mut a = lo;
    let ua = unstable(a)?;
    let mut b = None;
    for i in 1..opts.samples {
        let v = sample(lo, hi, i, opts.samples);
        if unstable(v)? != ua {
            b = Some(v);
            break;
        }
        a = v;
    }
    let Some(mut b) = b else {
        return Ok(None);
    };
    for _ in 0..opts.max_bisections {
        if b - a <= opts.rel_tol * b {
            return Ok(Some(Bracket {
                lo: a,
                hi: b,
                unstable_lo: ua,
            }));
        }
        let m = a + (b - a) / 2.0;
        if m <= a || m >= b {
            // Adjacent floats: as narrow as a bracket gets.
            return Ok(Some(Bracket {
                lo: a,
                hi: b,
                unstable_lo: ua,
            }));
        }
        if unstable(m)? == ua {
            a = m;
        } else {
            b = m;
        }
    }
    Err(not_converged(opts.max_bisections, a, b))
}

fn not_converged(steps: usize, a: f64, b: f64) -> AnalysisError {
    AnalysisError::NotConverged {
        what: format!("bisection of the critical speed stopped after {steps} steps at [{a}, {b}]"),
    }
}

/// Bisects `bracket` further, to adjacent floats (at most 128 steps).
pub(crate) fn refine(
    bracket: &Bracket,
    unstable: &mut dyn FnMut(f64) -> Result<bool>,
) -> Result<Bracket> {
    let (mut a, mut b) = (bracket.lo, bracket.hi);
    for _ in 0..128 {
        let m = a + (b - a) / 2.0;
        if m <= a || m >= b {
            return Ok(Bracket {
                lo: a,
                hi: b,
                unstable_lo: bracket.unstable_lo,
            });
        }
        if unstable(m)? == bracket.unstable_lo {
            a = m;
        } else {
            b = m;
        }
    }
    Err(not_converged(128, a, b))
}
