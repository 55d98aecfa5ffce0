//! Shooting: one orbit by Newton on the return map, bordered by one condition, and
//! its Floquet multipliers.

use super::{Flow, OrbitError, OrbitOptions, OrbitSpec};
use crate::analysis::ode::{Control, Observation, integrate};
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
    /// `max |x_i|` over the orbit.
    pub peak: DVector<f64>,
    /// `(min x_i, max x_i)` over the orbit.
    pub range: Vec<(f64, f64)>,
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
                let z = d.at(t);
                for i in 0..n {
                    self.peak[i] = self.peak[i].max(z[i].abs());
                    self.range[i].0 = self.range[i].0.min(z[i]);
                    self.range[i].1 = self.range[i].1.max(z[i]);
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
    let n = x0.len();
    let mut z0 = DVector::zeros(n + n * n);
    z0.rows_mut(0, n).copy_from(x0);
    for i in 0..n {
        z0[n + i * n + i] = 1.0;
    }
    let f = |t: f64, z: &DVector<f64>| -> Result<DVector<f64>, String> {
        let x = z.rows(0, n).into_owned();
        let dx = flow.rhs(p, t, &x)?;
        let j = flow.jacobian(p, t, &x)?;
        let phi = DMatrix::from_column_slice(n, n, &z.as_slice()[n..]);
        let dphi = j * phi;
        let mut out = DVector::zeros(n + n * n);
        out.rows_mut(0, n).copy_from(&dx);
        out.as_mut_slice()[n..].copy_from_slice(dphi.as_slice());
        Ok(out)
    };
    let mut extent = Extent::new(x0);
    let out = integrate(
        f,
        0.0,
        z0,
        period,
        &opts.monodromy_ode,
        |_, _| [],
        |o| extent.observe(o),
    )
    .map_err(|error| OrbitError::Integration { p, error })?;
    Ok(Shot {
        x_t: out.x.rows(0, n).into_owned(),
        monodromy: DMatrix::from_column_slice(n, n, &out.x.as_slice()[n..]),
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
    opts: &OrbitOptions,
) -> Result<Shot, OrbitError> {
    let mut extent = Extent::new(x0);
    let f = |t: f64, x: &DVector<f64>| flow.rhs(p, t, x);
    let out = integrate(
        f,
        0.0,
        x0.clone(),
        period,
        &opts.ode,
        |_, _| [],
        |o| extent.observe(o),
    )
    .map_err(|error| OrbitError::Integration { p, error })?;
    Ok(Shot {
        x_t: out.x,
        monodromy: DMatrix::zeros(0, 0),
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
/// `[Φ_PF - I_PF, f_P(x(T)), dR/dp]`, the last column by a forward difference
/// (left zero when `with_p` is false).
#[allow(clippy::too_many_arguments)]
fn residual_jacobian(
    flow: &mut impl Flow,
    spec: &OrbitSpec,
    free: &[usize],
    shot: &Shot,
    x0: &DVector<f64>,
    period: f64,
    p: f64,
    with_p: bool,
    opts: &OrbitOptions,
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
    if with_p {
        let h = 1e-7 * p.abs().max(1.0);
        let xp = plain_shot(flow, p + h, x0, period, opts)?.x_t;
        for (row, &i) in spec.periodic.iter().enumerate() {
            jac[(row, m + 1)] = (xp[i] - shot.x_t[i]) / h;
        }
    }
    Ok(jac)
}

/// Newton on the shooting system bordered by `border`, from `y`. With `chord` (the
/// residual's Jacobian at a nearby orbit, the previous one of a branch), the
/// iterations reuse it and integrate without the monodromy until the residual stops
/// falling by half; then, and at the solution (for the multipliers and the
/// tangent), the monodromy is integrated.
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
    let mut last = f64::INFINITY;
    for it in 0..=opts.max_iterations {
        let (period, p) = (y[m], y[m + 1]);
        if period.is_nan() || period <= 0.0 {
            return Err(OrbitError::Collapsed { p });
        }
        let x0 = state_of(spec, &free, &y);
        let full = jac.is_none();
        // The residual always from the accurate integration; the Jacobian from the
        // looser one with the variational equations.
        let shot = plain_shot(flow, p, &x0, period, opts)?;
        let mut mono: Option<Shot> = None;
        if full {
            let m_shot = flow_with_monodromy(flow, p, &x0, period, opts)?;
            jac = Some(residual_jacobian(
                flow, spec, &free, &m_shot, &x0, period, p, with_p, opts,
            )?);
            mono = Some(m_shot);
            fresh = true;
        }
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
        let converged =
            scaled < opts.tolerance || (it > 2 && scaled < 1e3 * opts.tolerance && scaled >= last);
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
                    let m = flow_with_monodromy(flow, p, &x0, period, opts)?;
                    jac = Some(residual_jacobian(
                        flow, spec, &free, &m, &x0, period, p, with_p, opts,
                    )?);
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
        if !fresh && scaled > 0.5 * last {
            // The chord no longer contracts: the Jacobian here, next iteration.
            jac = None;
            continue;
        }
        last = scaled;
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
        y += dy * cap;
        fresh = false;
    }
    Err(OrbitError::NotConverged {
        p: y[m + 1],
        iterations: opts.max_iterations,
        residual: last,
    })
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
