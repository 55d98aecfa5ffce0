//! Certified stability over a speed range: every crossing of the stability threshold,
//! by exclusion instead of sampling.
//!
//! # Method
//!
//! The coefficients of the characteristic polynomial `p(s, v) = det(s I - A(v))` are
//! Laurent polynomials in the speed with exponents in a range `(jlo, jhi)` that the
//! generator reads off the symbolic matrices ([`LinearModel::speed_degrees`] in the
//! `kane` crate). On a piece `[a, b]` of the speed range, `D = jhi - jlo + 1` values
//! of `p(s, ·)` at Chebyshev nodes, each the product `Π (s - μ_i)` over the eigenvalues
//! there, determine `p(s, v)` at every speed of the piece exactly (Lagrange
//! interpolation of `(v / b)^(-jlo) p`). A root crosses the threshold line
//! `Re s = σ` (the verdict's threshold of [`Tolerance`]) at some speed of an interval
//! only if the interpolant vanishes somewhere on that line for some speed of the
//! interval. These tests decide that:
//!
//! * **The guard** (`guard.rs`), tried first on wide pieces: a root reaches the line
//!   only where the shifted polynomial's constant term or its Hurwitz determinant
//!   `Δ_(m-1)` (Orlando's product of the pairwise sums of its roots) vanishes. Both are
//!   polynomials in the speed, evaluated from the nodes' coefficients in
//!   midpoint-radius arithmetic (every rounding carried), at both edges of the
//!   threshold strip. The nodes' coefficients come first from the node matrices
//!   themselves (`berkowitz.rs`, no eigenvalues, each entry within `256 ε` of itself
//!   and of the spectral scale); only
//!   where the guard on them leaves part of a piece undecided are the node
//!   eigenvalues computed, and the guard tried again on their coefficients with the
//!   eigenvalues' allowance. Bernstein coefficients of their
//!   interpolants on an interval prove "no zero" or "exactly one simple zero", which
//!   is located (Illinois on the balls' centres, confirmed by their signs) to a
//!   bracket. One dimension only, no frequencies.
//! * **The root inclusion** (`include.rs`, with `coefficients.rs` and `product.rs`),
//!   where the guard cannot decide (its balls too wide: the Hurwitz determinant of a
//!   stiff polynomial loses its digits to cancellation), on standard pieces: from
//!   approximations of the roots, Weierstrass's corrections and Gerschgorin's theorem
//!   prove that no root enters the threshold strip over an interval of speeds, `n`
//!   evaluations per interval and none over frequencies.
//! * **The exclusion** (`exclude.rs`), where the inclusion keeps failing (at its
//!   floor, the eigenvalues' allowance against an interpolation that cancels many
//!   decades): the test bounds how much the interpolant can
//!   vary over a box of speeds and frequencies and excludes the box when its value at
//!   the centre is larger. The frequencies of a speed interval are swept upwards by
//!   boxes whose widths follow the test's margin (wider after a box excluded with
//!   room to spare, narrower after one that failed on its frequency terms); boxes
//!   that fail on their speed terms, or at the noise floor, are left to the halves of
//!   the speed interval, until every frequency is excluded or the interval is
//!   narrower than [`StabilityOptions::bracket_rel`].
//!   Frequencies beyond a bound from the nodes' eigenvalues need no boxes: there the
//!   leading term dominates.
//! * **The eigenvector test** (`perturb.rs`), where the exclusion reaches its floor
//!   (two slow, nearly equal roots near the threshold, whose product cancels): on the
//!   parts it left uncertified and on its runs of more than four brackets, a
//!   perturbation bound on the eigen-decomposition at a part's centre (the scaled
//!   state matrix known on the piece from the node matrices) proves that no root
//!   reaches the threshold anywhere on the part, or narrows the run to brackets.
//!
//! Either way a part ends *certified* (the number of roots above the threshold is
//! constant there) or as a *bracket* narrower than [`StabilityOptions::bracket_rel`].
//!
//! Where the guard on the node balls decides a whole piece, its certified parts carry
//! their Routh counts and each bracket between two different counts is narrowed on the
//! guard itself, on the threshold line of the bracket's middle speed, to
//! [`StabilityOptions::rel_tol`] (the same zero as either route's margin, to the same
//! accuracy), with the crossing root `σ + iω` from the guard's Routh array, and the
//! counts at the range's ends are the guard's too: no eigenvalues at all
//! ([`Stability::max_real`] computes the ends' spectra on demand). Elsewhere the roots
//! above the threshold are counted by the eigenvalues at every bracket's ends, and each
//! change of the count is narrowed by the ITP root finder on the continuous margin of
//! the chosen [`Route`], to [`StabilityOptions::rel_tol`].
//!
//! # What is certified, and what is not
//!
//! The guard on the node matrices' own polynomials assumes only that the model
//! evaluates each entry to within `256 ε` of its value plus `256 ε` of the matrix's
//! spectral scale. The
//! guard on eigenvalues, the inclusion and the exclusion are evaluated in floating
//! point with allowances for rounding and for an eigenvalue error of `1e-12` times the
//! spectral scale; between nodes, the
//! threshold is assumed to stay within a factor 2 of its range at the nodes. A check
//! speed per piece confirms the interpolation (the declared degrees) to `1e-6`
//! relative; a wrong claim is the typed [`AnalysisError::SpeedDegrees`]. The
//! eigenvector test assumes in addition that the state matrix's entries have their
//! exponents of the speed in the same range (the generator's bound guarantees it) and
//! allows `256 ε` relative for the rounding of each node matrix's entries; both are
//! checked at the check speed against the series' own error bound (a piece that
//! fails goes without the test).
//!
//! A conservative system has roots *on* the imaginary axis over whole ranges of speed
//! (a rolling disc above its critical speed), which no bound on moduli separates from
//! the threshold line. Such pieces (roots within `1e-8` of the line at two nodes or
//! more), parts that exhaust [`StabilityOptions::max_boxes`] and then
//! [`StabilityOptions::max_eigen_tests`], and whole
//! ranges of models without degrees are scanned by sampling instead
//! ([`StabilityOptions::fallback_samples`] per range): the [`Stability`] lists them in
//! [`Stability::uncertified`], and the crossings found there have no certified
//! bracket.
//!
//! [`LinearModel::speed_degrees`]: https://docs.rs/kane

mod ball;
mod berkowitz;
mod coefficients;
mod exclude;
mod guard;
mod include;
mod perturb;
mod piece;
mod product;

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};

use super::error::{AnalysisError, Result};
use super::kernel::Work;
use super::modes::max_real_part;
use super::options::{CriticalSpeedOptions, Crossing, Direction, Tolerance};
use super::routh::critical_speed_routh;
use super::search::{Sample, itp};
use exclude::{Kind, Segment, exclude, push, push_segment};
use guard::{Guard, Made, Part};
use piece::Piece;

/// Which margin narrows a change of the verdict (stable to unstable or back), where the
/// guard has not narrowed it already (see the module docs: on a piece the guard on
/// balls decides, both routes give its crossing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Route {
    /// The largest real part of the eigenvalues, as [`critical_speed`](super::critical_speed).
    Eigenvalues,
    /// The Routh pivots of the characteristic polynomial, as [`critical_speed_routh`].
    Routh,
}

/// Options of [`stability`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityOptions {
    /// The stability threshold on real parts (default `Relative(1e-10)`, as the
    /// critical-speed searches).
    pub tolerance: Tolerance,
    /// Each crossing is narrowed until its bracket is narrower than `rel_tol` times its
    /// upper end (default `1e-10`).
    pub rel_tol: f64,
    /// The exclusion stops splitting a speed interval narrower than `bracket_rel` times
    /// its upper end (default `1e-6`): the width of the certified brackets.
    pub bracket_rel: f64,
    /// Root-finding steps at most per crossing (default 200).
    pub max_bisections: usize,
    /// Exclusion boxes at most per call (default 2 000 000), shared equally among the
    /// pieces still to do; a piece that runs out of its share is sampled from there
    /// on and reported uncertified.
    pub max_boxes: usize,
    /// Tests of the root inclusion at most per part the guard leaves undecided
    /// (default 4 096; 0 turns the inclusion off); what is left then goes to the
    /// exclusion.
    pub max_inclusion_tests: usize,
    /// Tests of the eigenvector bound at most per range the exclusion leaves
    /// undecided (default 8 192); what is left then is sampled and reported
    /// uncertified.
    pub max_eigen_tests: usize,
    /// Samples per uncertified range, geometrically spaced (default 400).
    pub fallback_samples: usize,
    /// The margin that narrows changes of the verdict (default eigenvalues).
    pub route: Route,
}

impl Default for StabilityOptions {
    fn default() -> StabilityOptions {
        StabilityOptions {
            tolerance: Tolerance::default(),
            rel_tol: 1e-10,
            bracket_rel: 1e-6,
            max_bisections: 200,
            max_boxes: 2_000_000,
            max_inclusion_tests: 4096,
            max_eigen_tests: 8192,
            fallback_samples: 400,
            route: Route::Eigenvalues,
        }
    }
}

impl StabilityOptions {
    fn search(&self, samples: usize) -> CriticalSpeedOptions {
        CriticalSpeedOptions {
            samples,
            tolerance: self.tolerance,
            rel_tol: self.rel_tol,
            max_bisections: self.max_bisections,
        }
    }

    fn validate(&self, lo: f64, hi: f64) -> Result<()> {
        self.search(2).validate(lo, hi)?;
        let bad = |what: String| Err(AnalysisError::InvalidOption { what });
        if !(self.bracket_rel.is_finite() && self.bracket_rel > 0.0 && self.bracket_rel < 1.0) {
            return bad(format!(
                "bracket_rel must be in (0, 1), got {}",
                self.bracket_rel
            ));
        }
        if self.fallback_samples < 2 {
            return bad(format!(
                "fallback_samples must be at least 2, got {}",
                self.fallback_samples
            ));
        }
        Ok(())
    }
}

/// A crossing of the threshold by one or more roots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Change {
    /// Where, which way (more roots above the threshold: [`Direction::BecomesUnstable`]),
    /// the frequency and the crossing root.
    pub crossing: Crossing,
    /// Roots above the threshold just below and just above the crossing.
    pub unstable_roots: (usize, usize),
    /// The bracket certified to contain every crossing near this one (narrower than
    /// [`StabilityOptions::bracket_rel`]); `None` when found by sampling an
    /// uncertified range.
    pub certified_bracket: Option<(f64, f64)>,
}

impl Change {
    /// True when the system is stable below and unstable above.
    pub fn destabilises(&self) -> bool {
        self.unstable_roots.0 == 0 && self.unstable_roots.1 > 0
    }

    /// True when the system is unstable below and stable above.
    pub fn stabilises(&self) -> bool {
        self.unstable_roots.0 > 0 && self.unstable_roots.1 == 0
    }
}

/// A range of speeds between crossings, with its number of roots above the threshold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// Lower end (a crossing, or the range's lower end).
    pub from: f64,
    /// Upper end.
    pub to: f64,
    /// Roots above the threshold (0: stable).
    pub unstable_roots: usize,
}

impl Window {
    /// True when no root is above the threshold.
    pub fn is_stable(&self) -> bool {
        self.unstable_roots == 0
    }
}

/// Stability over a speed range: every crossing, the windows between them, and what
/// is certified.
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// Lower end of the range.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Every change of the number of roots above the threshold, by speed.
    pub changes: Vec<Change>,
    /// The windows between the changes, covering `[lo, hi]`.
    pub windows: Vec<Window>,
    /// Ranges scanned by sampling only (empty when all of `[lo, hi]` is certified).
    pub uncertified: Vec<(f64, f64)>,
    /// Brackets where the exclusion reached its floor (a root within rounding of the
    /// threshold line, or cancellation in the interpolation beyond what the eigenvalues'
    /// accuracy resolves) but the counts at both ends and at eight speeds inside agree:
    /// no change is reported there, and none is certified absent.
    pub unresolved: Vec<(f64, f64)>,
    /// The state matrices at `lo` and at `hi`, for [`Stability::max_real`].
    ends: (DMatrix<f64>, DMatrix<f64>),
    /// State matrices evaluated.
    pub evaluations: usize,
    /// Exclusion boxes tested.
    pub boxes: usize,
    /// Intervals of speed tested by the root inclusion.
    pub inclusion_tests: usize,
    /// Parts tested by the eigenvector perturbation bound, where the exclusion reached
    /// its floor.
    pub eigen_tests: usize,
}

impl Stability {
    /// True when every speed of the range is certified.
    pub fn certified(&self) -> bool {
        self.uncertified.is_empty()
    }

    /// The critical speed: the first crossing from stable to unstable
    /// ([`AnalysisError::NoCrossing`] when there is none).
    pub fn critical_speed(&self) -> Result<Crossing> {
        self.changes
            .iter()
            .find(|c| c.destabilises())
            .map(|c| c.crossing)
            .ok_or_else(|| self.no_crossing())
    }

    /// The first change of the verdict, either way, as the sampled searches report it
    /// ([`AnalysisError::NoCrossing`] when there is none).
    pub fn first_change(&self) -> Result<Crossing> {
        self.changes
            .iter()
            .find(|c| c.destabilises() || c.stabilises())
            .map(|c| c.crossing)
            .ok_or_else(|| self.no_crossing())
    }

    /// The stable windows.
    pub fn stable_windows(&self) -> impl Iterator<Item = &Window> {
        self.windows.iter().filter(|w| w.is_stable())
    }

    /// The largest real part of the eigenvalues at `lo` and at `hi`, computed on
    /// demand from the state matrices there (the analysis itself needs no eigenvalues
    /// at the range's ends where the guard counts the roots).
    pub fn max_real(&self) -> Result<(f64, f64)> {
        Ok((max_real_part(&self.ends.0)?, max_real_part(&self.ends.1)?))
    }

    fn no_crossing(&self) -> AnalysisError {
        let (max_real_lo, max_real_hi) = self.max_real().unwrap_or((f64::NAN, f64::NAN));
        AnalysisError::NoCrossing {
            lo: self.lo,
            hi: self.hi,
            max_real_lo,
            max_real_hi,
        }
    }
}

/// Roots above the threshold at one speed, and the real part of the `k`-th largest.
struct Count {
    above: usize,
    /// Real parts minus the threshold, descending.
    margins: Vec<f64>,
    /// The eigenvalues, by real part descending.
    roots: Vec<Complex<f64>>,
}

impl Count {
    /// A count the guard certified, without eigenvalues.
    fn bare(above: usize) -> Count {
        Count {
            above,
            margins: Vec::new(),
            roots: Vec::new(),
        }
    }

    /// The `k`-th largest root (1-based), of a pair the member with `Im >= 0`.
    fn root(&self, k: usize) -> Complex<f64> {
        let z = self
            .roots
            .get(k.saturating_sub(1))
            .copied()
            .unwrap_or_default();
        if z.im < 0.0 {
            // The pair's other member has the same real part and sits next to it.
            self.roots
                .iter()
                .find(|w| {
                    (w.re - z.re).abs() <= 1e-12 * z.norm()
                        && (w.im + z.im).abs() <= 1e-12 * z.norm()
                })
                .copied()
                .unwrap_or(z.conj())
        } else {
            z
        }
    }
}

/// The eigenvalues of a state matrix and its spectral scale.
type Spectrum = (Vec<Complex<f64>>, f64);

struct Run<'a> {
    state_at: &'a mut dyn FnMut(f64) -> Result<DMatrix<f64>>,
    work: Work,
    opts: StabilityOptions,
    evaluations: usize,
}

impl Drop for Run<'_> {
    /// The workspace handed back for the thread's next call.
    fn drop(&mut self) {
        std::mem::take(&mut self.work).give();
    }
}

impl Run<'_> {
    fn matrix(&mut self, v: f64) -> Result<DMatrix<f64>> {
        self.evaluations += 1;
        (self.state_at)(v)
    }

    fn count(&mut self, v: f64) -> Result<Count> {
        let a = self.matrix(v)?;
        self.count_of(&a)
    }

    /// The count of the state matrix `a`.
    fn count_of(&mut self, a: &DMatrix<f64>) -> Result<Count> {
        let (roots, scale) = self.spectrum(a)?;
        Ok(self.count_from(roots, scale))
    }

    /// The eigenvalues of `a` and its spectral scale.
    fn spectrum(&mut self, a: &DMatrix<f64>) -> Result<Spectrum> {
        let mut roots = Vec::new();
        let scale = self.work.eigenvalues(a, &mut roots)?;
        Ok((roots, scale))
    }

    /// The count of the eigenvalues `roots` of a matrix of spectral scale `scale`.
    fn count_from(&self, mut roots: Vec<Complex<f64>>, scale: f64) -> Count {
        roots.sort_by(|p, q| q.re.total_cmp(&p.re).then(q.im.total_cmp(&p.im)));
        let sigma = self.opts.tolerance.threshold(scale);
        let margins: Vec<f64> = roots.iter().map(|z| z.re - sigma).collect();
        let above = margins.iter().filter(|m| **m > 0.0).count();
        Count {
            above,
            margins,
            roots,
        }
    }

    /// The change between `x` (count `cx`) and `y` (count `cy`), narrowed.
    fn refine(&mut self, (x, cx): (f64, &Count), (y, cy): (f64, &Count)) -> Result<Crossing> {
        let (nx, ny) = (cx.above, cy.above);
        let verdict = (nx == 0) != (ny == 0);
        if verdict && self.opts.route == Route::Routh {
            let opts = self.opts.search(2);
            let f = &mut *self.state_at;
            let evals = &mut self.evaluations;
            let counted = |v: f64| {
                *evals += 1;
                f(v)
            };
            return critical_speed_routh(counted, x, y, &opts);
        }
        // A change of the verdict: the margin of the leading root, as
        // `critical_speed` narrows it (from the counts at the ends, not evaluated
        // again). A change of count among unstable roots: the margin of the k-th
        // largest root.
        let k = if verdict { 1 } else { nx.max(ny) };
        let unstable_lo = nx >= k;
        let sample = |c: &Count| Sample {
            unstable: c.above >= k,
            margin: c.margins.get(k - 1).copied().unwrap_or(0.0),
            kind: 0,
        };
        let (sx, sy) = (sample(cx), sample(cy));
        let opts = self.opts.search(2);
        let mut last: Option<(f64, Complex<f64>)> = None;
        let bracket = {
            let mut f = |v: f64| -> Result<Sample> {
                let c = self.count(v)?;
                if c.above >= k {
                    last = Some((v, c.root(k)));
                }
                Ok(sample(&c))
            };
            let (mut lo, mut hi) = ((x, sx.signed()), (y, sy.signed()));
            // On a narrow bracket the secant root of the smooth margin is accurate to
            // second order: two evaluations a target width apart around it usually
            // end the search (otherwise they still narrow the bracket).
            if hi.0 - lo.0 <= SECANT * hi.0 && hi.0 - lo.0 > opts.rel_tol * hi.0 {
                let root = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
                let delta = 0.4 * opts.rel_tol * hi.0;
                for v in [root - delta, root + delta] {
                    if !(v > lo.0 && v < hi.0) {
                        continue;
                    }
                    let sv = f(v)?;
                    if sv.unstable == unstable_lo {
                        lo = (v, sv.signed());
                    } else {
                        hi = (v, sv.signed());
                    }
                }
            }
            itp(lo, hi, None, unstable_lo, &opts, &mut f)?
        };
        let end = bracket.unstable_end();
        let eigenvalue = match last {
            Some((v, z)) if v == end => z,
            _ if end == x => cx.root(k),
            _ if end == y => cy.root(k),
            _ => self.count(end)?.root(k),
        };
        Ok(crossing((bracket.lo, bracket.hi), (nx, ny), eigenvalue))
    }
}

/// The crossing narrowed to `(lo, hi)`, from `nx` roots above the threshold to `ny`,
/// by the root `eigenvalue`.
fn crossing((lo, hi): (f64, f64), (nx, ny): (usize, usize), eigenvalue: Complex<f64>) -> Crossing {
    Crossing {
        speed: lo + (hi - lo) / 2.0,
        bracket: (lo, hi),
        direction: if ny > nx {
            Direction::BecomesUnstable
        } else {
            Direction::BecomesStable
        },
        frequency_hz: eigenvalue.im.abs() / (2.0 * PI),
        eigenvalue,
    }
}

/// Brackets narrower than this (relative) are first tried at their margin's secant
/// root (see [`Run::refine`]).
const SECANT: f64 = 1e-5;

/// The pieces the exclusion works on: decades across the interpolated polynomial's
/// degree, `(b / a)^(jhi - jlo) <= 10^4`, and a ratio `b / a` of at most 8.
const STANDARD: (f64, f64) = (4.0, 8.0);

/// The guard's first, wide pieces: `10^12` across the degree, ratio at most `10^3`.
const WIDE: (f64, f64) = (12.0, 1e3);

/// The geometric pieces of `[lo, hi]`: ratio at most `10^(decades / (jhi - jlo))`
/// and at most `cap`.
fn pieces(lo: f64, hi: f64, (jlo, jhi): (i32, i32), (decades, cap): (f64, f64)) -> Vec<(f64, f64)> {
    let span = f64::from((jhi - jlo).max(1));
    let ratio = 10f64.powf(decades / span).min(cap);
    let n = ((hi / lo).ln() / ratio.ln()).ceil().max(1.0);
    let n = if n.is_finite() {
        n.min(1e6) as usize
    } else {
        1
    };
    let step = (hi / lo).powf(1.0 / n as f64);
    (0..n)
        .map(|i| {
            let a = if i == 0 { lo } else { lo * step.powi(i as i32) };
            let b = if i + 1 == n {
                hi
            } else {
                lo * step.powi(i as i32 + 1)
            };
            (a, b)
        })
        .collect()
}

/// Every crossing of the stability threshold by the roots of `x' = A(v) x`, `A(v) =
/// state_at(v)`, for speeds in `[lo, hi]`, certified where `degrees` (the exponent
/// range of the speed in the characteristic polynomial's coefficients, see the
/// module docs) is given; sampled (and reported uncertified) where it is not.
///
/// Errors: as [`critical_speed`](super::critical_speed) for the interval and options;
/// [`AnalysisError::SpeedDegrees`] when the declared degrees do not interpolate the
/// characteristic polynomial; errors of `state_at` and of the eigenvalue solver.
///
/// ```
/// use kane_core::analysis::{DMatrix, StabilityOptions, stability};
/// // x'' + (v - 1)(v - 2)(v - 3) x' + x = 0: unstable below 1 and between 2 and 3.
/// let a = |v: f64| {
///     let c = (v - 1.0) * (v - 2.0) * (v - 3.0);
///     Ok(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -c]))
/// };
/// let s = stability(a, Some((0, 3)), 0.5, 4.0, &StabilityOptions::default()).unwrap();
/// let speeds: Vec<f64> = s.changes.iter().map(|c| c.crossing.speed).collect();
/// assert_eq!(speeds.len(), 3);
/// for (got, want) in speeds.iter().zip([1.0, 2.0, 3.0]) {
///     assert!((got - want).abs() < 1e-8);
/// }
/// assert!(s.certified());
/// assert_eq!(s.critical_speed().unwrap().speed, speeds[1]);
/// assert_eq!(s.stable_windows().count(), 2);
/// ```
pub fn stability<F>(
    mut state_at: F,
    degrees: Option<(i32, i32)>,
    lo: f64,
    hi: f64,
    opts: &StabilityOptions,
) -> Result<Stability>
where
    F: FnMut(f64) -> Result<DMatrix<f64>>,
{
    opts.validate(lo, hi)?;
    let degrees = degrees.map(|(a, b)| (a.min(0), b.max(0)));
    let mut run = Run {
        state_at: &mut state_at,
        work: Work::take(),
        opts: *opts,
        evaluations: 0,
    };
    let mut spent = Spent::default();
    let mut segments: Vec<Segment> = Vec::new();
    let at_lo = run.matrix(lo)?;
    // The spectrum at `lo`, where the size alone rules out a guard (see
    // `guard_fits`); the assembly counts with it.
    let lo_spectrum = match degrees {
        Some(deg) if !guard::tried(at_lo.nrows(), piece::node_count(deg)) => {
            Some(run.spectrum(&at_lo)?)
        }
        _ => None,
    };
    match degrees {
        Some(deg) => {
            // The guard first, on wide pieces; what it leaves undecided is covered by
            // standard pieces, by the guard where it decides there and the exclusion
            // elsewhere.
            let mut parts: Vec<(f64, f64)> = Vec::new();
            let mut ranges: Vec<Range> = Vec::new();
            // A model whose guard degree is too high says so on its first piece; one
            // too large for a guard even with the roots at zero at `lo` divided out
            // gets no wide pieces.
            let mut usable = guard_fits(at_lo.nrows(), lo_spectrum.as_ref(), deg);
            for (a, b) in pieces(lo, hi, deg, WIDE) {
                let found: Vec<Range> = if usable {
                    let (piece, segs) = light_piece(&mut run, (a, b), deg)?;
                    match segs {
                        Some(segs) => {
                            let mut from = piece.a;
                            segs.into_iter()
                                .map(|s| {
                                    let r = (from, s.hi, Some(s));
                                    from = s.hi;
                                    r
                                })
                                .collect()
                        }
                        None => {
                            let (parts, ok) = guard_parts(&piece, opts.bracket_rel);
                            usable = ok;
                            parts
                                .unwrap_or_else(|| vec![Part::Undecided(-1.0, 1.0)])
                                .into_iter()
                                .map(|p| {
                                    let (x1, x2) = p.ends();
                                    let seg = p.kind().map(|kind| Segment {
                                        hi: piece.speed(x2),
                                        kind,
                                        count: None,
                                        change: None,
                                    });
                                    (piece.speed(x1), piece.speed(x2), seg)
                                })
                                .collect()
                        }
                    }
                } else {
                    vec![(a, b, None)]
                };
                for r in found {
                    // Adjacent undecided ranges merged: they get the same standard
                    // pieces as a range never tried by the guard.
                    match ranges.last_mut() {
                        Some(last) if last.2.is_none() && r.2.is_none() => last.1 = r.1,
                        _ => ranges.push(r),
                    }
                }
            }
            for (a, b, seg) in &ranges {
                if seg.is_none() {
                    parts.extend(pieces(*a, *b, deg, STANDARD));
                }
            }
            let count = parts.len();
            let mut next = parts.into_iter().enumerate().peekable();
            for (_, b, seg) in ranges {
                if let Some(seg) = seg {
                    push(&mut segments, seg);
                    continue;
                }
                while let Some(&(i, (pa, pb))) = next.peek() {
                    if pa >= b {
                        break;
                    }
                    next.next();
                    let (piece, segs) = light_piece(&mut run, (pa, pb), deg)?;
                    if let Some(segs) = segs {
                        for s in segs {
                            push(&mut segments, s);
                        }
                        continue;
                    }
                    // Each piece gets an equal share of what is left, so one piece that
                    // cannot be decided leaves the others certified.
                    let share = (opts.max_boxes - spent.boxes) / (count - i);
                    let mut budget = share;
                    let segs = cover(&piece, opts, &mut budget, &mut spent);
                    spent.boxes += share - budget;
                    for s in segs {
                        push_segment(&mut segments, s.hi, s.kind);
                    }
                }
            }
        }
        None => push_segment(&mut segments, hi, Kind::Uncertified),
    }
    assemble(&mut run, (lo, at_lo, lo_spectrum), hi, &segments, spent)
}

/// False when the model's wide pieces cannot have a guard ([`guard::tried`]): its
/// degree is too high for the size of the state matrix at `lo` less its roots at zero
/// (structural zeros, which every piece divides out, are at zero there too). A root
/// near zero over part of the range only could cost a wide piece its guard, never a
/// certificate: the standard pieces still try the guard with their own count. The
/// spectrum at `lo` (eigenvalues and scale) is taken only where the size `n` alone
/// is too high; without it the guard fits.
fn guard_fits(n: usize, spectrum: Option<&Spectrum>, deg: (i32, i32)) -> bool {
    spectrum.is_none_or(|(roots, scale)| {
        guard::tried(n - piece::zero_roots(roots, *scale), piece::node_count(deg))
    })
}

/// A range the guard's wide pieces left: its ends (speeds) and, where decided, its
/// segment.
type Range = (f64, f64, Option<Segment>);

/// The piece `[a, b]`, with its guard's segments when the guard on the node
/// polynomials' balls ([`Piece::light`]) decides all of it: no eigenvalue is computed
/// at its nodes then, and the certified parts carry their counts, the brackets between
/// different counts their changes ([`guard_changes`]). Otherwise the piece is
/// completed (eigenvalues at its nodes) and `None` returned.
fn light_piece(
    run: &mut Run<'_>,
    (a, b): (f64, f64),
    deg: (i32, i32),
) -> Result<(Piece, Option<Vec<Segment>>)> {
    let (mut piece, light) =
        Piece::light(run.state_at, (a, b), deg, run.opts.tolerance, &mut run.work)?;
    run.evaluations += piece.evaluations;
    if light && let Made::Ready(g) = Guard::of_coefficients(&piece) {
        let parts = g.cover(&piece, run.opts.bracket_rel);
        if parts.iter().all(|p| p.kind().is_some()) {
            let segs = guard_changes(run, &piece, &g, &parts)?;
            return Ok((piece, Some(segs)));
        }
    }
    piece.coefficients.clear();
    piece.complete(&mut run.work, deg)?;
    Ok((piece, None))
}

/// The segments of a piece the guard on balls decided: each certified part with its
/// count; each bracket between two certified parts of different counts with its
/// change, narrowed on the guard at the verdict's threshold line of a speed inside
/// it ([`Guard::crossing`]: `g0` for a change by one root, `g1` by a pair), with the
/// crossing root `σ + iω` on that line (`ω` from the guard's Routh array). A bracket
/// where any of that fails keeps no change, and [`assemble`] narrows it on the
/// matrices as before.
fn guard_changes(
    run: &mut Run<'_>,
    piece: &Piece,
    guard: &Guard,
    parts: &[Part],
) -> Result<Vec<Segment>> {
    let mut out: Vec<Segment> = Vec::with_capacity(parts.len());
    let count = |p: Option<&Part>| match p {
        Some(Part::Certified(_, _, c)) => *c,
        _ => None,
    };
    for (i, p) in parts.iter().enumerate() {
        let (x1, x2) = p.ends();
        let mut seg = Segment {
            hi: piece.speed(x2),
            kind: p.kind().unwrap_or(Kind::Uncertified),
            count: count(Some(p)),
            change: None,
        };
        let sides = (
            count(i.checked_sub(1).and_then(|j| parts.get(j))),
            count(parts.get(i + 1)),
        );
        if let (Part::Bracket(..), (Some(nx), Some(ny))) = (p, sides)
            && nx != ny
        {
            seg.change = guard_change(run, piece, guard, (x1, x2), (nx, ny))?;
        }
        out.push(seg);
    }
    Ok(out)
}

/// The change of a guard's bracket `[x1, x2]` from `nx` roots above the threshold to
/// `ny` (see [`guard_changes`]); `None` where the guard does not narrow it.
fn guard_change(
    run: &mut Run<'_>,
    piece: &Piece,
    guard: &Guard,
    (x1, x2): (f64, f64),
    (nx, ny): (usize, usize),
) -> Result<Option<Change>> {
    let kind = match nx.abs_diff(ny) {
        1 => 0,
        2 => 1,
        _ => return Ok(None),
    };
    let (va, vb) = (piece.speed(x1), piece.speed(x2));
    let sigma = match run.opts.tolerance {
        Tolerance::Absolute(t) => t,
        Tolerance::Relative(_) => {
            let m = run.matrix(0.5 * (va + vb))?;
            let scale = run.work.load(&m, "state matrix")?;
            run.opts.tolerance.threshold(scale)
        }
    };
    let line = sigma / piece.scale;
    if !(line >= piece.strip.0 && line <= piece.strip.1) {
        return Ok(None);
    }
    let Some(((lo, hi), omega)) = guard.crossing(piece, (x1, x2), kind, line, run.opts.rel_tol)
    else {
        return Ok(None);
    };
    let (lo, hi) = (piece.speed(lo), piece.speed(hi));
    // The crossing root: on the line, at the guard's frequency.
    let eigenvalue = Complex::new(sigma, omega * piece.scale);
    Ok(Some(Change {
        crossing: crossing((lo, hi), (nx, ny), eigenvalue),
        unstable_roots: (nx, ny),
        certified_bracket: Some((va, vb)),
    }))
}

/// The guard's parts of a piece, `None` when the guard is not tried there (a marginal
/// piece, or a guard degree above the limit); and false when no piece of the model
/// can have a guard (its degree is too high).
fn guard_parts(piece: &Piece, bracket_rel: f64) -> (Option<Vec<Part>>, bool) {
    if piece.marginal {
        return (None, true);
    }
    match Guard::of(piece) {
        // No root at all: nothing crosses.
        Made::NoRoots => (Some(vec![Part::Certified(-1.0, 1.0, None)]), true),
        Made::TooHigh => (None, false),
        Made::Ready(g) => (Some(g.cover(piece, bracket_rel)), true),
    }
}

/// Tests spent on one call, by kind.
#[derive(Clone, Copy, Default)]
struct Spent {
    /// Exclusion boxes.
    boxes: usize,
    /// Root-inclusion tests.
    inclusions: usize,
    /// Eigenvector tests.
    eigen_tests: usize,
}

/// The piece divided into certified parts, brackets and uncertified parts: by the
/// one-dimensional guard where it decides, by the root inclusion where it does not,
/// by the exclusion where the inclusion reaches its floor.
fn cover(
    piece: &Piece,
    opts: &StabilityOptions,
    budget: &mut usize,
    spent: &mut Spent,
) -> Vec<Segment> {
    let bracket_rel = opts.bracket_rel;
    let parts = guard_parts(piece, bracket_rel)
        .0
        .unwrap_or_else(|| vec![Part::Undecided(-1.0, 1.0)]);
    // Built when first needed; `None` inside when the piece cannot have it.
    let mut inclusion: Option<Option<coefficients::Coefficients>> = None;
    let mut out: Vec<Segment> = Vec::new();
    let mut excluded = |out: &mut Vec<Segment>, part: (f64, f64)| {
        for s in exclude(piece, part, bracket_rel, budget) {
            push_segment(out, s.hi, s.kind);
        }
    };
    for part in parts {
        if let Some(kind) = part.kind() {
            push_segment(&mut out, piece.speed(part.ends().1), kind);
            continue;
        }
        // (A piece without roots has its guard's verdict, certified, above.)
        let built = if piece.marginal {
            None
        } else {
            inclusion
                .get_or_insert_with(|| coefficients::Coefficients::of(piece))
                .as_ref()
        };
        let Some(inc) = built else {
            excluded(&mut out, part.ends());
            continue;
        };
        let (found, n) = include::sweep(
            piece,
            inc,
            part.ends(),
            bracket_rel,
            opts.max_inclusion_tests,
        );
        spent.inclusions += n;
        let mut from = part.ends().0;
        for (x, kind) in found {
            if kind == Kind::Uncertified {
                excluded(&mut out, (from, x));
            } else {
                push_segment(&mut out, piece.speed(x), kind);
            }
            from = x;
        }
    }
    rescue(piece, out, opts, &mut spent.eigen_tests)
}

/// The parts of a piece (not marginal) where the exclusion reached its floor, tried
/// again by the test on eigenvectors (`perturb.rs`), which keeps apart the nearly
/// equal slow roots that defeat the exclusion: the uncertified parts, and runs of
/// brackets wider than [`RUN`] brackets.
fn rescue(
    piece: &Piece,
    segments: Vec<Segment>,
    opts: &StabilityOptions,
    tests: &mut usize,
) -> Vec<Segment> {
    let bracket_rel = opts.bracket_rel;
    if piece.marginal {
        return segments;
    }
    // Built when first needed; `None` inside when the piece cannot have it.
    let mut series: Option<Option<perturb::Series>> = None;
    let mut out: Vec<Segment> = Vec::new();
    let mut from = piece.a;
    for s in segments {
        let run = s.kind == Kind::Bracket && s.hi - from > RUN * bracket_rel * s.hi;
        let again = run || s.kind == Kind::Uncertified;
        let built = if again {
            series
                .get_or_insert_with(|| perturb::Series::of(piece))
                .as_ref()
        } else {
            None
        };
        if let Some(series) = built {
            let part = (
                piece.coordinate(from).max(-1.0),
                piece.coordinate(s.hi).min(1.0),
            );
            let (found, n) = perturb::sweep(piece, series, part, bracket_rel, opts.max_eigen_tests);
            *tests += n;
            if found.is_empty() {
                // Nothing to sweep (a part rounded to nothing): the segment as it was.
                push_segment(&mut out, s.hi, s.kind);
            }
            for f in found {
                // What the sweep leaves uncertified stays what it was.
                let kind = if f.kind == Kind::Uncertified {
                    s.kind
                } else {
                    f.kind
                };
                push_segment(&mut out, f.hi, kind);
            }
            // The sweep ends at the part's end in piece coordinates: the segment's
            // own end (a speed) closes it exactly.
            if let Some(last) = out.last_mut() {
                last.hi = s.hi;
            }
        } else {
            push_segment(&mut out, s.hi, s.kind);
        }
        from = s.hi;
    }
    out
}

/// A run of brackets wider than this many brackets is tried again by [`rescue`].
const RUN: f64 = 4.0;

/// Counts at the segments' ends, the changes inside brackets and uncertified ranges,
/// and the windows; with the tests spent on the segments.
fn assemble(
    run: &mut Run<'_>,
    (lo, at_lo, lo_spectrum): (f64, DMatrix<f64>, Option<Spectrum>),
    hi: f64,
    segments: &[Segment],
    spent: Spent,
) -> Result<Stability> {
    let mut changes: Vec<Change> = Vec::new();
    let mut uncertified: Vec<(f64, f64)> = Vec::new();
    let mut unresolved = Vec::new();
    // The guard's count at `lo` where it certified the first segment; the
    // eigenvalues there otherwise (computed already where the model is too large
    // for a guard).
    let ends = (at_lo, run.matrix(hi)?);
    let first = match (segments.first().and_then(|s| s.count), lo_spectrum) {
        (Some(c), _) => Count::bare(c),
        (None, Some((roots, scale))) => run.count_from(roots, scale),
        (None, None) => run.count_of(&ends.0)?,
    };
    let mut at = (lo, first);
    for (i, seg) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        let end = if last { hi } else { seg.hi };
        // What the guard certified: a count over the segment, or a change across it
        // from the count at its start; then no eigenvalue at its end (but at `hi`).
        let known = match (seg.count, &seg.change) {
            (Some(c), None) if c == at.1.above => Some((c, None)),
            (_, Some(ch)) if ch.unstable_roots.0 == at.1.above => {
                Some((ch.unstable_roots.1, Some(*ch)))
            }
            _ => None,
        };
        if let Some((c, change)) = known {
            changes.extend(change);
            at = (end, Count::bare(c));
            continue;
        }
        let cy = if last {
            run.count_of(&ends.1)?
        } else {
            run.count(end)?
        };
        if at.1.roots.is_empty() {
            at.1 = run.count(at.0)?;
        }
        match seg.kind {
            Kind::Certified if cy.above == at.1.above => {}
            Kind::Certified | Kind::Uncertified => {
                // A certified interval whose ends disagree (rounding defeated the
                // certificate) is sampled like an uncertified one.
                uncertified.push((at.0, end));
                let n = run.opts.fallback_samples;
                let mut prev = (at.0, run.count(at.0)?);
                for j in 1..n {
                    let v = if j + 1 == n {
                        end
                    } else {
                        at.0 * (end / at.0).powf(j as f64 / (n - 1) as f64)
                    };
                    let c = if j + 1 == n {
                        run.count(end)?
                    } else {
                        run.count(v)?
                    };
                    if c.above != prev.1.above {
                        let crossing = run.refine((prev.0, &prev.1), (v, &c))?;
                        changes.push(Change {
                            crossing,
                            unstable_roots: (prev.1.above, c.above),
                            certified_bracket: None,
                        });
                    }
                    prev = (v, c);
                }
            }
            Kind::Bracket => {
                if cy.above != at.1.above {
                    let crossing = run.refine((at.0, &at.1), (end, &cy))?;
                    changes.push(Change {
                        crossing,
                        unstable_roots: (at.1.above, cy.above),
                        certified_bracket: Some((at.0, end)),
                    });
                } else {
                    // Look inside for two changes closer than the bracket.
                    let mut prev = (at.0, run.count(at.0)?);
                    let mut found = false;
                    for j in 1..=9 {
                        let v = if j == 9 {
                            end
                        } else {
                            at.0 + (end - at.0) * (j as f64 / 9.0)
                        };
                        let c = run.count(v)?;
                        if c.above != prev.1.above {
                            found = true;
                            let crossing = run.refine((prev.0, &prev.1), (v, &c))?;
                            changes.push(Change {
                                crossing,
                                unstable_roots: (prev.1.above, c.above),
                                certified_bracket: Some((at.0, end)),
                            });
                        }
                        prev = (v, c);
                    }
                    if !found {
                        unresolved.push((at.0, end));
                    }
                }
            }
        }
        at = (end, cy);
    }
    // Windows between the changes.
    let mut windows = Vec::with_capacity(changes.len() + 1);
    let mut from = lo;
    let mut count = changes.first().map_or(at.1.above, |c| c.unstable_roots.0);
    for c in &changes {
        windows.push(Window {
            from,
            to: c.crossing.speed,
            unstable_roots: count,
        });
        from = c.crossing.speed;
        count = c.unstable_roots.1;
    }
    windows.push(Window {
        from,
        to: hi,
        unstable_roots: count,
    });
    Ok(Stability {
        lo,
        hi,
        changes,
        windows,
        uncertified,
        unresolved,
        ends,
        evaluations: run.evaluations,
        boxes: spent.boxes,
        inclusion_tests: spent.inclusions,
        eigen_tests: spent.eigen_tests,
    })
}
