//! Shooting: one orbit by Newton on the return map, bordered by one condition, and
//! its Floquet multipliers.

use super::{Flow, OrbitError, OrbitOptions, OrbitSpec};
use crate::analysis::ode::{Control, Observation, OdeOptions, integrate};
use crate::analysis::{Complex, eigenvalues};
use nalgebra::{DMatrix, DVector};

/// A periodic orbit.
#[derive(Clone, Debug, PartialEq)]
pub struct Orbit {
    /// The parameter.
    pub p: f64,
    /// The state at `t = 0` (on the section).
    pub x0: DVector<f64>,
    /// The period.
    pub period: f64,
    /// The largest `|x_i(t)|` over the orbit, per component (sampled at every step
    /// and three points inside it).
    pub peak: DVector<f64>,
    /// The smallest `x_i(t)` and the largest over the orbit, per component.
    pub range: Vec<(f64, f64)>,
    /// Floquet multipliers: the eigenvalues of the monodromy matrix on the periodic
    /// components, by modulus, largest first.
    pub multipliers: Vec<Complex<f64>>,
    /// `|μ - 1|` for the multiplier nearest 1 (the trivial one, zero in exact
    /// arithmetic).
    pub trivial_multiplier_error: f64,
    /// True when no multiplier lies outside the unit circle (beyond the tolerance).
    pub stable: bool,
    /// The final residual `max |x_P(T) - x_P(0)|` (absolute).
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The state after one period, the monodromy matrix and the orbit's extent.
pub struct Shot {
    /// `x(T)`.
    pub x_t: DVector<f64>,
    /// `Φ = d x(T) / d x(0)`.
    pub monodromy: DMatrix<f64>,
    /// `d x(T) / d p`, when integrated.
    pub sensitivity: Option<DVector<f64>>,
    /// `max |x_i|` over the orbit.
    pub peak: DVector<f64>,
    /// `(min x_i, max x_i)` over the orbit.
    pub range: Vec<(f64, f64)>,
}

impl Shot {
    /// The same shot without its monodromy.
    fn without_monodromy(&self) -> Shot {
        Shot {
            x_t: self.x_t.clone(),
            monodromy: DMatrix::zeros(0, 0),
            sensitivity: None,
            peak: self.peak.clone(),
            range: self.range.clone(),
        }
    }
}

/// The extent of an orbit in its first `n` components, sampled on the dense output
/// at every step's end and three points inside it.
struct Extent {
    peak: DVector<f64>,
    range: Vec<(f64, f64)>,
}

impl Extent {
    fn new(x0: &DVector<f64>) -> Extent {
        Extent {
            peak: x0.abs(),
            range: x0.iter().map(|v| (*v, *v)).collect(),
        }
    }

    fn observe(&mut self, o: Observation<'_, nalgebra::Dyn>) -> Control {
        if let Observation::Step(d) = o {
            let n = self.peak.len();
            for k in 1..=4 {
                let t = d.t0() + (d.t1() - d.t0()) * f64::from(k) / 4.0;
                for i in 0..n {
                    let z = d.component(t, i);
                    self.peak[i] = self.peak[i].max(z.abs());
                    self.range[i].0 = self.range[i].0.min(z);
                    self.range[i].1 = self.range[i].1.max(z);
                }
            }
        }
        Control::Continue
    }
}

/// Integrate `x' = f`, `Φ' = J Φ` from `(x0, I)` over `[0, T]`.
///
/// # Errors
/// [`OrbitError::Integration`].
pub fn flow_with_monodromy(
    flow: &mut impl Flow,
    p: f64,
    x0: &DVector<f64>,
    period: f64,
    opts: &OrbitOptions,
) -> Result<Shot, OrbitError> {
    let all: Vec<usize> = (0..x0.len()).collect();
    variational(flow, p, x0, period, opts, &all, false)
}

/// [`flow_with_monodromy`] for the columns `cols` of `Φ` only (the others are
/// returned zero), with the sensitivity `ψ = d x(T) / d p` as well when `with_p`
/// (`ψ' = J ψ + d f / d p`, the last by a forward difference at each stage):
/// integrated on the same steps as the orbit, so that it is free of the noise a
/// difference of two integrations would carry.
fn variational(
    flow: &mut impl Flow,
    p: f64,
    x0: &DVector<f64>,
    period: f64,
    opts: &OrbitOptions,
    cols: &[usize],
    with_p: bool,
) -> Result<Shot, OrbitError> {
    let n = x0.len();
    let k = cols.len();
    let nk = n * k;
    let extra = if with_p { n } else { 0 };
    let size = n + nk + extra;
    // The variational equations are linear: integrate `c Φ` with `c = atol / rtol`
    // (and `c p ψ`), so that the absolute tolerance on the entries of `Φ` (of order
    // one, from `I`) is `rtol` and the steps are chosen by the orbit's own accuracy,
    // not by `atol` on entries that start at zero.
    let ode = &opts.monodromy_ode;
    let c = if ode.rtol > 0.0 && ode.atol > 0.0 {
        (ode.atol / ode.rtol).min(1.0)
    } else {
        1.0
    };
    let h = 1e-7 * p.abs().max(1.0);
    let cp = c * p.abs().max(1.0);
    let mut z0 = DVector::zeros(size);
    z0.rows_mut(0, n).copy_from(x0);
    for (col, &j) in cols.iter().enumerate() {
        z0[n + col * n + j] = c;
    }
    let mut x = DVector::zeros(n);
    let f = |t: f64, z: &DVector<f64>| -> Result<DVector<f64>, String> {
        x.copy_from(&z.rows(0, n));
        let dx = flow.rhs(p, t, &x)?;
        let j = flow.jacobian(p, t, &x)?;
        let mut out = DVector::zeros(size);
        out.rows_mut(0, n).copy_from(&dx);
        let (zs, os) = (z.as_slice(), out.as_mut_slice());
        let phi = nalgebra::DMatrixView::from_slice(&zs[n..n + nk], n, k);
        let mut dphi = nalgebra::DMatrixViewMut::from_slice(&mut os[n..n + nk], n, k);
        dphi.gemm(1.0, &j, &phi, 0.0);
        if with_p {
            let fp = flow.rhs(p + h, t, &x)?;
            let psi = nalgebra::DVectorView::from_slice(&zs[n + nk..], n);
            let mut dpsi = nalgebra::DVectorViewMut::from_slice(&mut os[n + nk..], n);
            dpsi.gemv(1.0, &j, &psi, 0.0);
            dpsi.axpy(cp / h, &(fp - &dx), 1.0);
        }
        Ok(out)
    };
    let mut extent = Extent::new(x0);
    let out = integrate(f, 0.0, z0, period, ode, |_, _| [], |o| extent.observe(o))
        .map_err(|error| OrbitError::Integration { p, error })?;
    let zs = out.x.as_slice();
    let mut monodromy = DMatrix::zeros(n, n);
    for (col, &j) in cols.iter().enumerate() {
        for i in 0..n {
            monodromy[(i, j)] = zs[n + col * n + i] / c;
        }
    }
    Ok(Shot {
        x_t: out.x.rows(0, n).into_owned(),
        monodromy,
        sensitivity: with_p.then(|| DVector::from_column_slice(&zs[n + nk..]) / cp),
        peak: extent.peak,
        range: extent.range,
    })
}

/// One period without the monodromy (cheaper by the cost of the Jacobian at every
/// stage): the state, extent and range only.
fn plain_shot(
    flow: &mut impl Flow,
    p: f64,
    x0: &DVector<f64>,
    period: f64,
    ode: &OdeOptions,
) -> Result<Shot, OrbitError> {
    let mut extent = Extent::new(x0);
    let f = |t: f64, x: &DVector<f64>| flow.rhs(p, t, x);
    let out = integrate(
        f,
        0.0,
        x0.clone(),
        period,
        ode,
        |_, _| [],
        |o| extent.observe(o),
    )
    .map_err(|error| OrbitError::Integration { p, error })?;
    Ok(Shot {
        x_t: out.x,
        monodromy: DMatrix::zeros(0, 0),
        sensitivity: None,
        peak: extent.peak,
        range: extent.range,
    })
}

/// The extra condition that makes the shooting system square. The unknowns are
/// `Y = [x0 at the free components, T, p]`.
#[derive(Clone, Debug)]
pub(crate) enum Border {
    /// `p` held at its value.
    FixedParameter,
    /// `Y[index]` held at its value (an amplitude, on the Hopf branch's first point).
    FixedUnknown(usize),
    /// `tangent · (Y - predicted) = 0` (pseudo-arclength).
    Arclength {
        /// The predicted point.
        predicted: DVector<f64>,
        /// The unit tangent there.
        tangent: DVector<f64>,
    },
}

/// The full state from the unknowns (slaved components set from theirs).
pub(crate) fn state_of(spec: &OrbitSpec, free: &[usize], y: &DVector<f64>) -> DVector<f64> {
    let mut x = spec.base.clone();
    for (k, &i) in free.iter().enumerate() {
        x[i] = y[k];
    }
    for &(i, j, c) in &spec.slaved {
        x[i] = spec.base[i] + c * (x[j] - spec.base[j]);
    }
    x
}

/// `d x(T) / d x(0)` along the slaved initial states: each slaved component's column,
/// times its coefficient, added to its source's.
fn effective(spec: &OrbitSpec, monodromy: &DMatrix<f64>) -> DMatrix<f64> {
    let mut phi = monodromy.clone();
    for &(i, j, c) in &spec.slaved {
        let col = monodromy.column(i) * c;
        let mut target = phi.column_mut(j);
        target += col;
    }
    phi
}

/// The unknowns of a full state, period and parameter.
pub(crate) fn unknowns_of(free: &[usize], x: &DVector<f64>, period: f64, p: f64) -> DVector<f64> {
    let m = free.len();
    let mut y = DVector::zeros(m + 2);
    for (k, &i) in free.iter().enumerate() {
        y[k] = x[i];
    }
    y[m] = period;
    y[m + 1] = p;
    y
}

/// What Newton returns: the orbit and the Jacobian of the residual in the unknowns
/// (for the tangent of the branch).
pub(crate) struct Solved {
    pub orbit: Orbit,
    pub y: DVector<f64>,
    /// `d R / d Y`, `(m + 1) x (m + 2)`.
    pub jacobian: DMatrix<f64>,
}

/// The Jacobian of the residual in the unknowns from a shot with its monodromy:
/// `[Φ_PF - I_PF, f_P(x(T)), dR/dp]`, the last column from the shot's sensitivity
/// (left zero without one).
fn residual_jacobian(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    free: &[usize],
    shot: &Shot,
    period: f64,
    p: f64,
) -> Result<DMatrix<f64>, OrbitError> {
    let m = free.len();
    let mono = effective(spec, &shot.monodromy);
    let mut jac = DMatrix::zeros(m + 1, m + 2);
    let f_t = flow
        .rhs(p, period, &shot.x_t)
        .map_err(|e| OrbitError::Eigen { what: e })?;
    for (row, &i) in spec.periodic.iter().enumerate() {
        for (col, &j) in free.iter().enumerate() {
            jac[(row, col)] = mono[(i, j)] - if i == j { 1.0 } else { 0.0 };
        }
        jac[(row, m)] = f_t[i];
    }
    if let Some(psi) = &shot.sensitivity {
        for (row, &i) in spec.periodic.iter().enumerate() {
            jac[(row, m + 1)] = psi[i];
        }
    }
    Ok(jac)
}

/// Above this many times [`OrbitOptions::tolerance`], a residual is integrated with
/// the looser [`OrbitOptions::monodromy_ode`]: its integration error (about that
/// tolerance) is then far below the residual, so Newton's step is as good, for a
/// third of the steps.
const LOOSE_ABOVE: f64 = 1e5;

/// Below this many times [`OrbitOptions::tolerance`] a chord that contracts slowly is
/// kept: the residual is then within a few times the integration's own error.
const REFRESH_ABOVE: f64 = 1e2;

/// A predicted orbit of a branch whose scaled residual exceeds this is rejected at
/// once (the continuation halves its step): Newton from so far off needs fresh
/// Jacobians, each the cost of many orbits, and may not converge at all.
const MAX_PREDICTION: f64 = 1e-2;

/// Fresh Jacobians at most per corrector along a branch (besides the first).
const MAX_REFRESHES: usize = 2;

/// Newton on the shooting system bordered by `border`, from `y`. With `chord` (the
/// residual's Jacobian at a nearby orbit, the previous one of a branch), the
/// iterations reuse it, improved after each step by Broyden's rank-one update, and
/// integrate without the monodromy until the residual stops falling by half; then,
/// and at the solution (for the multipliers and the tangent), the monodromy is
/// integrated. While the residual is large it is integrated at the looser tolerance
/// of the monodromy (inexact Newton); convergence is only ever judged on a residual
/// integrated at [`OrbitOptions::ode`].
pub(crate) fn newton(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    mut y: DVector<f64>,
    border: &Border,
    opts: &OrbitOptions,
    chord: Option<&DMatrix<f64>>,
) -> Result<Solved, OrbitError> {
    spec.check()?;
    let free = spec.free();
    let m = free.len();
    let fixed = y.clone();
    let with_p = !matches!(border, Border::FixedParameter);
    let cols = spec.monodromy_columns();
    // The size of the initial guess off the equilibrium: a converged orbit much
    // smaller than it has collapsed onto the equilibrium (a trivial "orbit" of any
    // period).
    let start_size = free
        .iter()
        .enumerate()
        .map(|(k, &i)| (y[k] - spec.base[i]).abs())
        .fold(0.0, f64::max);
    let mut jac: Option<DMatrix<f64>> = chord.filter(|c| c.shape() == (m + 1, m + 2)).cloned();
    let mut fresh = false;
    // The last scaled residual (at either accuracy), and the last of each accuracy.
    let mut last = f64::INFINITY;
    let mut last_tight = f64::INFINITY;
    let mut last_loose = f64::INFINITY;
    // The residual shot at the current unknowns, kept when the chord is refreshed.
    let mut kept: Option<(Shot, bool)> = None;
    let mut refreshed = 0;
    // The previous unknowns and residual, for Broyden's update.
    let mut previous: Option<(DVector<f64>, DVector<f64>)> = None;
    for it in 0..=opts.max_iterations {
        let (period, p) = (y[m], y[m + 1]);
        if period.is_nan() || period <= 0.0 {
            return Err(OrbitError::Collapsed { p });
        }
        let x0 = state_of(spec, &free, &y);
        let tight = last <= LOOSE_ABOVE * opts.tolerance;
        let mut mono: Option<Shot> = None;
        if jac.is_none() {
            let m_shot = variational(flow, p, &x0, period, opts, &cols, with_p)?;
            jac = Some(residual_jacobian(flow, spec, &free, &m_shot, period, p)?);
            mono = Some(m_shot);
            fresh = true;
        }
        // The residual: tight from the accurate integration; loose from the shot
        // with the monodromy when there is one, else from a loose integration.
        let loose_mono = mono
            .as_ref()
            .filter(|_| !tight)
            .map(Shot::without_monodromy);
        let (shot, shot_tight) = match (kept.take(), loose_mono) {
            (Some((s, t)), _) if t || !tight => (s, t),
            (_, Some(s)) => (s, false),
            _ => {
                let ode = if tight {
                    &opts.ode
                } else {
                    &opts.monodromy_ode
                };
                (plain_shot(flow, p, &x0, period, ode)?, tight)
            }
        };
        let r: DVector<f64> =
            DVector::from_iterator(m + 1, spec.periodic.iter().map(|&i| shot.x_t[i] - x0[i]));
        let scale: f64 = spec
            .periodic
            .iter()
            .map(|&i| shot.peak[i])
            .fold(0.0, f64::max)
            .max(1e-300);
        let residual = r.amax();
        let scaled = residual / scale;
        let converged = shot_tight
            && (scaled < opts.tolerance
                || (it > 2 && scaled < 1e3 * opts.tolerance && scaled >= last_tight));
        if converged {
            let size = spec
                .periodic
                .iter()
                .map(|&i| shot.range[i].1 - shot.range[i].0)
                .fold(0.0, f64::max);
            if size <= 1e-6 * start_size || size == 0.0 {
                return Err(OrbitError::Collapsed { p });
            }
            let m_shot = match mono {
                Some(m) if fresh => m,
                _ => {
                    let m = variational(flow, p, &x0, period, opts, &cols, with_p)?;
                    jac = Some(residual_jacobian(flow, spec, &free, &m, period, p)?);
                    m
                }
            };
            let orbit = finish(
                spec,
                &shot,
                &m_shot.monodromy,
                &x0,
                period,
                p,
                residual,
                it,
                opts,
            )?;
            return Ok(Solved {
                orbit,
                y,
                jacobian: jac.unwrap_or_else(|| DMatrix::zeros(m + 1, m + 2)),
            });
        }
        if it == opts.max_iterations {
            return Err(OrbitError::NotConverged {
                p,
                iterations: it,
                residual: scaled,
            });
        }
        // A prediction along a branch this far off, or a corrector that needs more
        // than two fresh Jacobians, is better retried from a shorter step.
        let predicting = matches!(border, Border::Arclength { .. });
        if predicting && ((it == 0 && scaled > MAX_PREDICTION) || refreshed > MAX_REFRESHES) {
            return Err(OrbitError::NotConverged {
                p,
                iterations: it,
                residual: scaled,
            });
        }
        let before = if shot_tight { last_tight } else { last_loose };
        if !fresh && scaled > 0.5 * before && scaled > REFRESH_ABOVE * opts.tolerance {
            // The chord no longer contracts: the Jacobian here, next iteration, with
            // this residual kept. (Against the last residual of the same accuracy:
            // the first tight one after loose ones shows the loose integration's
            // error, not the chord's. Near the tight integration's own error a fresh
            // Jacobian cannot help.)
            jac = None;
            kept = Some((shot, shot_tight));
            previous = None;
            refreshed += 1;
            continue;
        }
        // Broyden's update of a chord with the secant of the last step.
        if let (false, Some(jm), Some((yp, rp))) = (fresh, jac.as_mut(), previous.as_ref()) {
            broyden(jm, &(&y - yp), &(&r - rp));
        }
        last = scaled;
        if shot_tight {
            last_tight = scaled;
        } else {
            last_loose = scaled;
        }
        let Some(jm) = &jac else {
            continue;
        };
        // The bordered system.
        let mut a = DMatrix::zeros(m + 2, m + 2);
        let mut b = DVector::zeros(m + 2);
        a.rows_mut(0, m + 1).copy_from(jm);
        b.rows_mut(0, m + 1).copy_from(&(-&r));
        match border {
            Border::FixedParameter => {
                a[(m + 1, m + 1)] = 1.0;
                b[m + 1] = fixed[m + 1] - y[m + 1];
            }
            Border::FixedUnknown(k) => {
                a[(m + 1, *k)] = 1.0;
                b[m + 1] = fixed[*k] - y[*k];
            }
            Border::Arclength { predicted, tangent } => {
                for c in 0..m + 2 {
                    a[(m + 1, c)] = tangent[c];
                }
                b[m + 1] = -tangent.dot(&(&y - predicted));
            }
        }
        let dy = a
            .col_piv_qr()
            .solve(&b)
            .filter(|d| d.iter().all(|v| v.is_finite()))
            .ok_or(OrbitError::Singular { p })?;
        // Keep the period positive: at most half of it per step.
        let cap = if dy[m] < -0.5 * y[m] {
            0.5 * y[m] / -dy[m]
        } else {
            1.0
        };
        previous = Some((y.clone(), r));
        y += dy * cap;
        fresh = false;
    }
    Err(OrbitError::NotConverged {
        p: y[m + 1],
        iterations: opts.max_iterations,
        residual: last,
    })
}

/// Broyden's ("good") rank-one update of `j` to the secant `j dy = dr`.
fn broyden(j: &mut DMatrix<f64>, dy: &DVector<f64>, dr: &DVector<f64>) {
    let dd = dy.norm_squared();
    if !(dd > 0.0 && dd.is_finite()) {
        return;
    }
    let miss = dr - &*j * dy;
    if miss.iter().all(|v| v.is_finite()) {
        j.ger(1.0 / dd, &miss, dy, 1.0);
    }
}

#[allow(clippy::too_many_arguments)]
fn finish(
    spec: &OrbitSpec,
    shot: &Shot,
    monodromy: &DMatrix<f64>,
    x0: &DVector<f64>,
    period: f64,
    p: f64,
    residual: f64,
    iterations: usize,
    opts: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    let k = spec.periodic.len();
    let mono = effective(spec, monodromy);
    let mut phi = DMatrix::zeros(k, k);
    for (r, &i) in spec.periodic.iter().enumerate() {
        for (c, &j) in spec.periodic.iter().enumerate() {
            phi[(r, c)] = mono[(i, j)];
        }
    }
    let mut mult = eigenvalues(&phi).map_err(|e| OrbitError::Eigen {
        what: e.to_string(),
    })?;
    mult.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    let trivial = mult
        .iter()
        .map(|m| (m - Complex::new(1.0, 0.0)).norm())
        .fold(f64::INFINITY, f64::min);
    // The trivial multiplier is on the unit circle; the others decide.
    let mut outside = mult
        .iter()
        .filter(|m| m.norm() > 1.0 + opts.multiplier_tolerance)
        .count();
    if trivial > opts.multiplier_tolerance && outside > 0 {
        // Not expected: the orbit is inaccurate; count as computed.
        outside = outside.max(1);
    }
    Ok(Orbit {
        p,
        x0: x0.clone(),
        period,
        peak: shot.peak.clone(),
        range: shot.range.clone(),
        multipliers: mult,
        trivial_multiplier_error: trivial,
        stable: outside == 0,
        residual,
        iterations,
    })
}

/// A periodic orbit at parameter `p` near the initial state `guess` (on the
/// section: `guess[spec.section]` is replaced by the base value) and period
/// `period`.
///
/// # Errors
/// [`OrbitError`]: a bad specification, an integration failure, no convergence, a
/// singular shooting matrix, a collapse onto the equilibrium.
pub fn orbit(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    p: f64,
    guess: &DVector<f64>,
    period: f64,
    opts: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    spec.check()?;
    if guess.len() != spec.base.len() {
        return Err(OrbitError::BadSpec {
            what: format!(
                "a guess of size {} for a state of size {}",
                guess.len(),
                spec.base.len()
            ),
        });
    }
    let free = spec.free();
    let y = unknowns_of(&free, guess, period, p);
    newton(flow, spec, y, &Border::FixedParameter, opts, None).map(|s| s.orbit)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `r' = mu r - r^3`, `theta' = omega` in Cartesian coordinates.
    struct Normal;

    const OMEGA: f64 = 3.0;

    impl Flow for Normal {
        fn rhs(&mut self, p: f64, _t: f64, x: &DVector<f64>) -> Result<DVector<f64>, String> {
            let g = p - x[0] * x[0] - x[1] * x[1];
            Ok(DVector::from_vec(vec![
                g * x[0] - OMEGA * x[1],
                OMEGA * x[0] + g * x[1],
            ]))
        }

        fn jacobian(&mut self, p: f64, _t: f64, x: &DVector<f64>) -> Result<DMatrix<f64>, String> {
            let (a, b) = (x[0], x[1]);
            let g = p - a * a - b * b;
            Ok(DMatrix::from_row_slice(
                2,
                2,
                &[
                    g - 2.0 * a * a,
                    -2.0 * a * b - OMEGA,
                    -2.0 * a * b + OMEGA,
                    g - 2.0 * b * b,
                ],
            ))
        }
    }

    /// The radius at `t` from `r0` on the closed form of the logistic growth.
    fn radius(mu: f64, r0: f64, t: f64) -> f64 {
        let e = (2.0 * mu * t).exp();
        (mu * r0 * r0 * e / (mu + r0 * r0 * (e - 1.0))).sqrt()
    }

    #[test]
    fn the_sensitivity_to_the_parameter_is_that_of_the_closed_form() {
        let (mu, r0, t) = (0.3, 0.2, 1.7);
        let x0 = DVector::from_vec(vec![r0, 0.0]);
        let shot = variational(
            &mut Normal,
            mu,
            &x0,
            t,
            &OrbitOptions::default(),
            &[0, 1],
            true,
        )
        .unwrap();
        // d x(T) / d mu = d r(T) / d mu (cos, sin)(omega T), the radius's derivative by
        // central differences of the closed form.
        let h = 1e-5;
        let dr = (radius(mu + h, r0, t) - radius(mu - h, r0, t)) / (2.0 * h);
        let psi = shot.sensitivity.unwrap();
        let want = [dr * (OMEGA * t).cos(), dr * (OMEGA * t).sin()];
        for i in 0..2 {
            assert!(
                (psi[i] - want[i]).abs() < 1e-6 * dr.abs(),
                "{i}: {} vs {}",
                psi[i],
                want[i]
            );
        }
        // The monodromy's first column: d x(T) / d r0 along the radius.
        let h0 = 1e-6;
        let dr0 = (radius(mu, r0 + h0, t) - radius(mu, r0 - h0, t)) / (2.0 * h0);
        let col = [dr0 * (OMEGA * t).cos(), dr0 * (OMEGA * t).sin()];
        for (i, c) in col.iter().enumerate() {
            assert!((shot.monodromy[(i, 0)] - c).abs() < 1e-6 * dr0.abs());
        }
    }

    #[test]
    fn broyden_makes_the_secant_hold() {
        let mut j = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 0.5, -1.0, 0.0, 3.0]);
        let dy = DVector::from_vec(vec![0.1, -0.2, 0.05]);
        let dr = DVector::from_vec(vec![0.3, 0.7]);
        broyden(&mut j, &dy, &dr);
        assert!((&j * &dy - &dr).amax() < 1e-14);
        // Directions orthogonal to the step are unchanged.
        let o = DVector::from_vec(vec![2.0, 1.0, 0.0]);
        let before = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 0.5, -1.0, 0.0, 3.0]);
        assert!((&j * &o - &before * &o).amax() < 1e-14);
    }
}
