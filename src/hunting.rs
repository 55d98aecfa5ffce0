//! Nonlinear hunting of any model whose expansion emits `jacobian` (it implements
//! [`Flow`]): the Hopf point of the nonlinear equations (their exact Jacobian at the
//! centred running state, exact in every parameter), the branch of hunting orbits
//! continued from it, its folds and stable part, the nonlinear critical speed (the
//! lowest speed with a stable hunting orbit) and the orbit at a given speed. The
//! command line's `bifurcation` and the `models` crate's reports are built on it.

use crate::LinearModel;
use kane_core::analysis::DVector;
use kane_core::analysis::periodic::{
    Branch, BranchOptions, Flow, Hopf, HopfType, Orbit, OrbitError, OrbitOptions, OrbitSpec,
    continue_from_hopf, hopf_point, orbit,
};

/// What to measure on a model.
#[derive(Clone, Debug)]
pub struct HuntingSetup<'a> {
    /// `NONLINEAR_STATE_NAMES`.
    pub names: &'a [&'a str],
    /// The section: a lateral velocity (the orbit starts at its turning point).
    pub section: &'a str,
    /// The lateral displacement whose extremum is the amplitude.
    pub amplitude: &'a str,
    /// The flange clearance: an orbit whose amplitude exceeds it touches the flange.
    pub clearance: f64,
    /// The speed range searched and continued in.
    pub range: (f64, f64),
    /// The continuation stops when the amplitude exceeds this.
    pub bound: f64,
}

/// An orbit at a chosen speed.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleAt {
    /// The speed.
    pub speed: f64,
    /// The amplitude: the largest `|y|` over the orbit.
    pub amplitude: f64,
    /// The frequency, `1 / T`.
    pub frequency_hz: f64,
    /// Whether the amplitude exceeds the flange clearance.
    pub flange: bool,
    /// The orbit.
    pub orbit: Orbit,
}

/// The nonlinear stability of a model.
#[derive(Clone, Debug)]
pub struct Hunting {
    /// The orbit specification read off the Jacobian at the centred state.
    pub spec: OrbitSpec,
    /// The certified linear critical speed (first order in the states and the
    /// conicity).
    pub linear_critical: f64,
    /// The Hopf point of the nonlinear equations (exact in the conicity).
    pub hopf: Hopf,
    /// The branch of hunting orbits.
    pub branch: Branch,
}

impl Hunting {
    /// Sub- or supercritical.
    pub fn kind(&self) -> HopfType {
        self.branch.kind
    }

    /// The branch's folds.
    pub fn folds(&self) -> &[f64] {
        &self.branch.folds
    }

    /// The nonlinear critical speed: the lowest speed with a stable hunting orbit.
    pub fn nonlinear_critical(&self) -> Option<f64> {
        self.branch.lowest_stable()
    }
}

/// The Hopf point and the branch of a model.
///
/// # Errors
/// No Hopf point in the range, a linear analysis that fails, the first orbits of
/// the branch not converging ([`OrbitError`]).
pub fn hunting<M: Flow + LinearModel + Clone>(
    model: &M,
    setup: &HuntingSetup<'_>,
    opts: &BranchOptions,
) -> Result<Hunting, OrbitError> {
    let n = setup.names.len();
    let idx = |s: &str| {
        setup
            .names
            .iter()
            .position(|m| *m == s)
            .ok_or_else(|| OrbitError::BadSpec {
                what: format!("no state `{s}`"),
            })
    };
    let (section, amplitude) = (idx(setup.section)?, idx(setup.amplitude)?);
    let linear_critical = model
        .critical_speed(setup.range.0, setup.range.1)
        .map_err(|e| OrbitError::Eigen {
            what: e.to_string(),
        })?
        .speed;
    let mut m = model.clone();
    let base = DVector::zeros(n);
    let j = m
        .jacobian(linear_critical, 0.0, &base)
        .map_err(|e| OrbitError::Eigen { what: e })?;
    let spec = OrbitSpec::from_equilibrium(&j, base, section)?;
    let hopf = hopf_point(&mut m, &spec, setup.range.0, setup.range.1, 64)?;
    let mut o = opts.clone();
    o.amplitude = amplitude;
    o.range = setup.range;
    o.bound = Some((amplitude, setup.bound));
    let branch = continue_from_hopf(&mut m, &spec, &hopf, &o)?;
    Ok(Hunting {
        spec,
        linear_critical,
        hopf,
        branch,
    })
}

/// The speeds of the branch's stable orbits, as text.
fn stable_span(h: &Hunting) -> String {
    let v: Vec<f64> = h
        .branch
        .points
        .iter()
        .filter(|p| p.orbit.stable)
        .map(|p| p.orbit.p)
        .collect();
    match (
        v.iter().copied().reduce(f64::min),
        v.iter().copied().reduce(f64::max),
    ) {
        (Some(a), Some(b)) => format!("{a:.3}-{b:.3} m/s"),
        _ => "no speed: no orbit of it is stable".into(),
    }
}

/// The stable orbit of the branch at `speed`: the two stable orbits that bracket it
/// interpolated, then solved by shooting at exactly that speed.
///
/// # Errors
/// [`OrbitError::BadSpec`] when the stable part of the branch does not reach the
/// speed; a shooting failure.
pub fn cycle_at<M: Flow + Clone>(
    model: &M,
    h: &Hunting,
    amplitude: usize,
    clearance: f64,
    speed: f64,
) -> Result<CycleAt, OrbitError> {
    let pts = &h.branch.points;
    let pair = pts.windows(2).find(|w| {
        w[0].orbit.stable
            && w[1].orbit.stable
            && (w[0].orbit.p - speed) * (w[1].orbit.p - speed) <= 0.0
    });
    let Some(w) = pair else {
        return Err(OrbitError::BadSpec {
            what: format!(
                "the stable part of the branch does not reach {speed} m/s (it spans {})",
                stable_span(h)
            ),
        });
    };
    let (a, b) = (&w[0].orbit, &w[1].orbit);
    let s = if b.p != a.p {
        (speed - a.p) / (b.p - a.p)
    } else {
        0.0
    };
    let guess = &a.x0 + (&b.x0 - &a.x0) * s;
    let period = a.period + (b.period - a.period) * s;
    let mut m = model.clone();
    let o = orbit(
        &mut m,
        &h.spec,
        speed,
        &guess,
        period,
        &OrbitOptions::default(),
    )?;
    let amp = o.peak[amplitude];
    Ok(CycleAt {
        speed,
        amplitude: amp,
        frequency_hz: 1.0 / o.period,
        flange: amp > clearance,
        orbit: o,
    })
}

/// The branch options of the shipped models and the command line: the first orbit
/// at 0.1 mm, steps up to 0.2 (scaled); [`hunting`] sets the amplitude's component and
/// the range.
pub fn branch_options() -> BranchOptions {
    let mut o = BranchOptions::new(0, 1e-4, (1.0, 300.0));
    o.max_step = 0.2;
    o
}
