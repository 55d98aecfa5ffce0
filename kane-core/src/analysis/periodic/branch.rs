//! Pseudo-arclength continuation of the branch of periodic orbits born at a Hopf
//! point, through folds, with the stability of every orbit.
//!
//! The first two orbits are solved at fixed small amplitudes (`eps` and `2 eps` in
//! the chosen component, the parameter free): at the Hopf point itself the orbit
//! degenerates into the equilibrium and the shooting matrix is singular. From there
//! each step predicts along the unit tangent of the branch (the null vector of the
//! shooting Jacobian, signed to continue the previous one) in unknowns scaled by
//! their size at the first orbit, and corrects by Newton on the pseudo-arclength
//! condition. The step grows by half after a correction of at most six iterations
//! and halves after a failure; a prediction whose residual is far off (`1e-2` of the
//! orbit's size) or a corrector that needs more than two fresh Jacobians counts as a
//! failure, since a shorter step costs less than either.

use super::shoot::{Border, Solved, newton, unknowns_of};
use super::{Flow, Hopf, Orbit, OrbitError, OrbitOptions, OrbitSpec};
use nalgebra::{DMatrix, DVector};

/// Options of [`continue_from_hopf`].
#[derive(Clone, Debug, PartialEq)]
pub struct BranchOptions {
    /// The orbit computations.
    pub orbit: OrbitOptions,
    /// The component whose value at the section measures the amplitude (a
    /// displacement, say: at a velocity section it is the turning point).
    pub amplitude: usize,
    /// The amplitude of the first orbit.
    pub first_amplitude: f64,
    /// The first arclength step, in scaled unknowns (default 0.02): the parameter is
    /// scaled by its value at the Hopf point, the period by the first orbit's, each
    /// state by its share of the reference amplitude (the bound when there is one,
    /// else 100 times the first amplitude).
    pub step: f64,
    /// Bounds of the step (default `1e-4` and 0.1).
    pub min_step: f64,
    /// See `min_step`.
    pub max_step: f64,
    /// Stop when the parameter leaves `[lo, hi]`.
    pub range: (f64, f64),
    /// Stop when `peak[component]` exceeds this (flange contact at large amplitude).
    pub bound: Option<(usize, f64)>,
    /// At most this many orbits (default 200).
    pub max_points: usize,
}

impl BranchOptions {
    /// Defaults for a branch measured in `amplitude` from `eps`, in `range`.
    pub fn new(amplitude: usize, eps: f64, range: (f64, f64)) -> Self {
        BranchOptions {
            orbit: OrbitOptions::default(),
            amplitude,
            first_amplitude: eps,
            step: 0.02,
            min_step: 1e-4,
            max_step: 0.1,
            range,
            bound: None,
            max_points: 200,
        }
    }
}

/// Sub- or supercritical.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HopfType {
    /// The small orbits exist on the side where the equilibrium is stable, and are
    /// unstable: a finite disturbance can reach a large orbit below the Hopf point.
    Subcritical,
    /// The small orbits exist on the side where the equilibrium is unstable, and are
    /// stable.
    Supercritical,
}

/// One orbit of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// The orbit.
    pub orbit: Orbit,
    /// `dp/ds` of the unit tangent there (its sign changes at a fold).
    pub dp_ds: f64,
    /// The arclength from the first orbit, in scaled unknowns.
    pub s: f64,
    /// The unknowns and the unit tangent (scaled), to refine a fold from here, and
    /// the residual's Jacobian (the chord for the next orbit).
    y: DVector<f64>,
    tangent: DVector<f64>,
    jacobian: DMatrix<f64>,
}

/// Why the continuation stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum BranchEnd {
    /// The parameter left the range.
    Range,
    /// The amplitude bound was reached.
    Bound,
    /// The point budget was used.
    Points,
    /// A step failed at the smallest step size.
    Failed(OrbitError),
}

/// The branch from a Hopf point.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// The Hopf point it starts from.
    pub hopf: Hopf,
    /// Its type, from the side the first orbits lie on.
    pub kind: HopfType,
    /// The orbits, in order along the branch.
    pub points: Vec<BranchPoint>,
    /// The parameters of the folds (where `dp/ds` changes sign), each refined by a
    /// parabola through the three orbits around it.
    pub folds: Vec<f64>,
    /// For each fold, the index of the orbit after it.
    fold_after: Vec<usize>,
    /// Why it stopped.
    pub end: BranchEnd,
}

impl Branch {
    /// The lowest parameter at which the branch has a stable orbit (the nonlinear
    /// critical speed, for a branch of hunting orbits), refined to a fold where the
    /// stable part ends at one.
    pub fn lowest_stable(&self) -> Option<f64> {
        let mut best: Option<f64> = None;
        let mut take = |p: f64| best = Some(best.map_or(p, |b: f64| b.min(p)));
        for (k, pt) in self.points.iter().enumerate() {
            if pt.orbit.stable {
                take(pt.orbit.p);
            }
            // A change of stability at a fold between this orbit and the one before:
            // the stable part reaches down to the fold.
            if k > 0 && pt.orbit.stable != self.points[k - 1].orbit.stable {
                for (f, &after) in self.folds.iter().zip(&self.fold_after) {
                    if after == k {
                        take(*f);
                    }
                }
            }
        }
        best
    }
}

/// The unit null vector of the `(m+1) x (m+2)` Jacobian in scaled unknowns, signed
/// to agree with `previous`.
fn tangent(jac: &DMatrix<f64>, w: &DVector<f64>, previous: &DVector<f64>) -> Option<DVector<f64>> {
    let rows = jac.nrows();
    let cols = jac.ncols();
    // Scaled Jacobian: d R / d (W Y) = J W^-1.
    let mut a = DMatrix::zeros(cols, cols);
    for r in 0..rows {
        for c in 0..cols {
            a[(r, c)] = jac[(r, c)] / w[c];
        }
    }
    for c in 0..cols {
        a[(rows, c)] = previous[c];
    }
    let mut b = DVector::zeros(cols);
    b[rows] = 1.0;
    let t = a.col_piv_qr().solve(&b)?;
    let n = t.norm();
    (n.is_finite() && n > 0.0).then(|| t / n)
}

/// Continue the branch of periodic orbits born at `hopf`.
///
/// # Errors
/// The first two orbits' failures ([`OrbitError`]); later failures end the branch
/// ([`BranchEnd::Failed`]).
pub fn continue_from_hopf(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    hopf: &Hopf,
    opts: &BranchOptions,
) -> Result<Branch, OrbitError> {
    spec.check()?;
    let free = spec.free();
    let m = free.len();
    let Some(k_amp) = free.iter().position(|&i| i == opts.amplitude) else {
        return Err(OrbitError::BadSpec {
            what: format!(
                "the amplitude component {} is not a periodic component other than the section",
                opts.amplitude
            ),
        });
    };
    let eps = opts.first_amplitude;
    let first = |flow: &mut _, a: f64| -> Result<Solved, OrbitError> {
        let (x, period) = hopf.guess(spec, opts.amplitude, a)?;
        let y = unknowns_of(&free, &x, period, hopf.p);
        newton(
            flow,
            spec,
            y,
            &Border::FixedUnknown(k_amp),
            &opts.orbit,
            None,
        )
    };
    let s1 = first(flow, eps)?;
    let s2 = match first(flow, 2.0 * eps) {
        Ok(s) => s,
        Err(_) => {
            // Start the second from the first, scaled.
            let mut y = s1.y.clone();
            for k in 0..m {
                let i = free[k];
                y[k] = spec.base[i] + 2.0 * (y[k] - spec.base[i]);
            }
            newton(
                flow,
                spec,
                y,
                &Border::FixedUnknown(k_amp),
                &opts.orbit,
                Some(&s1.jacobian),
            )?
        }
    };
    // Scales: each state by its share of the reference amplitude at the first orbit.
    let reference = opts.bound.map_or(100.0 * eps.abs(), |b| b.1.abs());
    let amp = s2.orbit.peak[opts.amplitude].max(1e-300);
    let mut w = DVector::zeros(m + 2);
    for k in 0..m {
        let i = free[k];
        let size = s2.orbit.peak[i] / amp * reference;
        w[k] = 1.0 / size.max(1e-12 * reference.max(1e-300));
    }
    w[m] = 1.0 / s2.orbit.period;
    w[m + 1] = 1.0 / hopf.p.abs().max(1e-12);
    let grows_p = s2.orbit.p > hopf.p;
    let kind = if grows_p == hopf.destabilising {
        HopfType::Supercritical
    } else {
        HopfType::Subcritical
    };
    let secant = (&s2.y - &s1.y).component_mul(&w);
    let secant = secant.clone() / secant.norm().max(1e-300);
    let mut t = tangent(&s2.jacobian, &w, &secant).unwrap_or(secant);
    let s12 = (&s2.y - &s1.y).component_mul(&w).norm();
    let mut points = vec![
        BranchPoint {
            orbit: s1.orbit.clone(),
            dp_ds: t[m + 1],
            s: 0.0,
            y: s1.y.clone(),
            tangent: t.clone(),
            jacobian: s1.jacobian.clone(),
        },
        BranchPoint {
            orbit: s2.orbit.clone(),
            dp_ds: t[m + 1],
            s: s12,
            y: s2.y.clone(),
            tangent: t.clone(),
            jacobian: s2.jacobian.clone(),
        },
    ];
    let mut y = s2.y.clone();
    let mut ds = opts.step;
    let end;
    loop {
        let last = &points[points.len() - 1].orbit;
        if last.p < opts.range.0 || last.p > opts.range.1 {
            end = BranchEnd::Range;
            break;
        }
        if let Some((c, b)) = opts.bound
            && last.peak.get(c).is_some_and(|v| *v > b)
        {
            end = BranchEnd::Bound;
            break;
        }
        if points.len() >= opts.max_points {
            end = BranchEnd::Points;
            break;
        }
        // Predict in scaled unknowns, correct on the arclength condition.
        let step = DVector::from_iterator(m + 2, (0..m + 2).map(|k| t[k] * ds / w[k]));
        let predicted = &y + step;
        let raw_tangent = t.component_mul(&w);
        let border = Border::Arclength {
            predicted: predicted.clone(),
            tangent: raw_tangent,
        };
        let chord = &points[points.len() - 1].jacobian;
        match newton(flow, spec, predicted, &border, &opts.orbit, Some(chord)) {
            Ok(s) => {
                let nt = tangent(&s.jacobian, &w, &t).unwrap_or_else(|| {
                    let d = (&s.y - &y).component_mul(&w);
                    d.clone() / d.norm().max(1e-300)
                });
                // A turn of more than about 35 degrees in one step: the corrector
                // may have jumped to another part of the branch; halve and retry. A
                // turn that persists down to small steps is a corner of the branch
                // (an orbit grazing the kink of a piecewise force, such as flange
                // contact), which is accepted.
                if nt.dot(&t) < 0.8 && ds > 16.0 * opts.min_step {
                    ds *= 0.5;
                    if ds < opts.min_step {
                        end = BranchEnd::Failed(OrbitError::NotConverged {
                            p: s.orbit.p,
                            iterations: s.orbit.iterations,
                            residual: f64::NAN,
                        });
                        break;
                    }
                    continue;
                }
                let easy = s.orbit.iterations <= 6;
                let arc = points[points.len() - 1].s + (&s.y - &y).component_mul(&w).norm();
                y = s.y;
                t = nt;
                points.push(BranchPoint {
                    orbit: s.orbit,
                    dp_ds: t[m + 1],
                    s: arc,
                    y: y.clone(),
                    tangent: t.clone(),
                    jacobian: s.jacobian,
                });
                if easy {
                    ds = (ds * 1.5).min(opts.max_step);
                }
            }
            Err(e) => {
                ds *= 0.5;
                if ds < opts.min_step {
                    end = BranchEnd::Failed(e);
                    break;
                }
            }
        }
    }
    let (folds, fold_after) = folds(flow, spec, &w, &points, &opts.orbit);
    Ok(Branch {
        hopf: hopf.clone(),
        kind,
        points,
        folds,
        fold_after,
        end,
    })
}

/// The orbit at arclength `sigma` from a branch point along its tangent, with the
/// branch's tangent there.
fn along(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    w: &DVector<f64>,
    from: &BranchPoint,
    sigma: f64,
    opts: &OrbitOptions,
) -> Result<(Solved, DVector<f64>), OrbitError> {
    let n = w.len();
    let predicted =
        &from.y + DVector::from_iterator(n, (0..n).map(|k| from.tangent[k] * sigma / w[k]));
    let border = Border::Arclength {
        predicted: predicted.clone(),
        tangent: from.tangent.component_mul(w),
    };
    let s = newton(flow, spec, predicted, &border, opts, Some(&from.jacobian))?;
    let t = tangent(&s.jacobian, w, &from.tangent).ok_or(OrbitError::Singular { p: s.orbit.p })?;
    Ok((s, t))
}

/// Folds: where `dp/ds` changes sign between two orbits, located by the Illinois
/// method on `dp/ds` along the arclength from the first of them (each evaluation an
/// orbit of the branch), to `|dp/ds| < 1e-6` (the tangent is no more accurate than
/// the monodromy's integration), an arclength bracket a thousandth of the step's, or
/// 30 orbits; the parameter of the orbit with the smallest `|dp/ds|`. Near a fold
/// `p` is stationary in the arclength, so its error is of the order of the square of
/// the remaining distance: below `1e-7` of the parameter here.
fn folds(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    w: &DVector<f64>,
    points: &[BranchPoint],
    opts: &OrbitOptions,
) -> (Vec<f64>, Vec<usize>) {
    let mut out = Vec::new();
    let mut after = Vec::new();
    for k in 1..points.len() {
        let (ga, gb) = (points[k - 1].dp_ds, points[k].dp_ds);
        if ga == 0.0 || gb == 0.0 || (ga < 0.0) == (gb < 0.0) {
            continue;
        }
        let from = &points[k - 1];
        let mut best = if ga.abs() < gb.abs() {
            (ga.abs(), from.orbit.p)
        } else {
            (gb.abs(), points[k].orbit.p)
        };
        let span = points[k].s - from.s;
        crate::analysis::illinois::illinois(
            |c| {
                let (s, t) = along(flow, spec, w, from, c, opts).ok()?;
                let g = t[t.len() - 1];
                if g.abs() < best.0 {
                    best = (g.abs(), s.orbit.p);
                }
                Some(g)
            },
            (0.0, ga),
            (span, gb),
            1e-3 * span.abs(),
            1e-6,
            30,
        );
        out.push(best.1);
        after.push(k);
    }
    (out, after)
}
