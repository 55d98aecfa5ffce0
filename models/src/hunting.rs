//! Nonlinear hunting of the shipped models: the generic analysis (`kane::hunting`:
//! the Hopf point of the nonlinear equations, the branch of hunting orbits, its folds,
//! the nonlinear critical speed, the orbit at a speed), re-exported here, with the
//! stepwise simulation that cross-checks the critical speed, the set-ups of the
//! wheelset and the bogie, and the bifurcation diagrams.

pub use kane::hunting::{CycleAt, Hunting, HuntingSetup, branch_options, cycle_at, hunting};

use kane::SVector;
use kane::core::analysis::ode::{Control, Observation, OdeError, OdeOptions, integrate};
use kane::core::analysis::periodic::{Branch, Orbit, OrbitSpec};

/// One speed of the stepwise simulation: the speed, the last window's peak
/// amplitude, the seconds simulated there.
pub type StepwiseStage = (f64, f64, f64);

/// The stepwise simulation of the nonlinear critical speed: start on `start` (a
/// stable orbit) and lower the speed by `step` at a time. At each speed the motion
/// is simulated period by period (windows of the start's period) until it settles
/// (the peak of component `amplitude` over a window changes by less than `1e-3` of
/// itself over ten windows: a cycle exists there) or dies (the peak falls below half
/// of what it was when the speed was set), at most `max_time` seconds (then it died
/// if the peak is still falling). Near a fold the stable cycle attracts slowly (a
/// multiplier near 1), so a fixed settling time would let the amplitude lag and the
/// cycle appear to survive below the fold. Each speed restarts at `t = 0` with the
/// components the orbit leaves out (forward position, spin) at their base values.
/// Returns the midpoint of the last speed where it settled and the first where it
/// died, and the trace `(speed, settled peak or the last peak, seconds simulated)`.
///
/// # Errors
/// An integration failure; [`OdeError::TooManySteps`] when it never dies above
/// `lowest` (`t` = the lowest speed tried).
#[allow(clippy::too_many_arguments)]
pub fn stepwise_critical<const N: usize, E: std::fmt::Display>(
    mut rhs: impl FnMut(f64, f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    spec: &OrbitSpec,
    start: &Orbit,
    amplitude: usize,
    step: f64,
    max_time: f64,
    lowest: f64,
) -> Result<(f64, Vec<StepwiseStage>), OdeError> {
    let mut x = SVector::<f64, N>::from_column_slice(start.x0.as_slice());
    let keep: Vec<bool> = (0..N)
        .map(|i| spec.periodic.contains(&i) || spec.slaved.iter().any(|s| s.0 == i))
        .collect();
    let opts = OdeOptions {
        rtol: 1e-8,
        atol: 1e-11,
        ..OdeOptions::default()
    };
    let window = start.period;
    let mut p = start.p;
    let mut trace = Vec::new();
    while p >= lowest {
        for i in 0..N {
            if !keep[i] {
                x[i] = spec.base[i];
            }
        }
        let mut peaks: Vec<f64> = Vec::new();
        let mut t = 0.0;
        let verdict = loop {
            let mut peak = 0.0_f64;
            let f = |tt: f64, s: &SVector<f64, N>| rhs(p, tt, s);
            let out = integrate(
                f,
                t,
                x,
                t + window,
                &opts,
                |_, _| [],
                |o| {
                    if let Observation::Step(d) = o {
                        for k in 1..=4 {
                            let tt = d.t0() + (d.t1() - d.t0()) * f64::from(k) / 4.0;
                            peak = peak.max(d.at(tt)[amplitude].abs());
                        }
                    }
                    Control::Continue
                },
            )?;
            x = out.x;
            t += window;
            peaks.push(peak);
            let k = peaks.len();
            if peak < 0.5 * peaks[0] {
                break false;
            }
            if k > 10 && (peak - peaks[k - 11]).abs() < 1e-3 * peak {
                break true;
            }
            if t >= max_time {
                break !(k > 10 && peak < peaks[k - 11]);
            }
        };
        let last = peaks.last().copied().unwrap_or(0.0);
        trace.push((p, last, t));
        if !verdict {
            return Ok((p + 0.5 * step, trace));
        }
        p -= step;
    }
    Err(OdeError::TooManySteps {
        t: p,
        steps: trace.len(),
    })
}

/// The setups of the shipped models: the wheelset (`y`, section `u5`) and the bogie
/// (the leading wheelset's `lead_y`, section `lead_u5`), the flange clearance of
/// their parameters, continued up to `hi` m/s and 1.3 clearances.
pub fn wheelset_setup(w: &crate::Wheelset, hi: f64) -> HuntingSetup<'static> {
    HuntingSetup {
        names: &crate::Wheelset::NONLINEAR_STATE_NAMES,
        section: "u5",
        amplitude: "y",
        clearance: w.delta_f,
        range: (1.0, hi),
        bound: 1.3 * w.delta_f,
    }
}

/// See [`wheelset_setup`].
pub fn bogie_setup(b: &crate::Bogie, hi: f64) -> HuntingSetup<'static> {
    HuntingSetup {
        names: &crate::Bogie::NONLINEAR_STATE_NAMES,
        section: "lead_u5",
        amplitude: "lead_y",
        clearance: b.delta_f,
        range: (1.0, hi),
        bound: 1.3 * b.delta_f,
    }
}

/// One branch of a bifurcation diagram: a label (`mu = 0.3`), the branch and the
/// components whose amplitudes it shows (`("lead_y", index)`).
pub struct DiagramBranch<'a> {
    /// Legend prefix.
    pub label: String,
    /// The branch.
    pub branch: &'a Branch,
    /// The components shown, with their names.
    pub components: Vec<(&'a str, usize)>,
}

/// The bifurcation diagram: amplitude (largest `|y|` over the orbit, mm) against
/// speed, the stable and the unstable parts of each branch as separate series, with
/// the marks given (linear critical speed, Hopf point, fold).
pub fn diagram_panel(
    title: &str,
    branches: &[DiagramBranch<'_>],
    marks: &[(String, f64)],
) -> crate::plot::Panel {
    let mut series = Vec::new();
    for b in branches {
        for &(name, i) in &b.components {
            for stable in [true, false] {
                let points = b
                    .branch
                    .points
                    .iter()
                    .map(|pt| {
                        let o = &pt.orbit;
                        (o.p, (o.stable == stable).then_some(o.peak[i] * 1e3))
                    })
                    .collect();
                series.push(crate::plot::Series {
                    name: format!(
                        "{} {name}, {}",
                        b.label,
                        if stable { "stable" } else { "unstable" }
                    ),
                    points,
                    dots: !stable,
                });
            }
        }
    }
    crate::plot::Panel {
        title: title.to_string(),
        x_label: "speed [m/s]".into(),
        y_label: "hunting amplitude max |y| [mm]".into(),
        log_x: false,
        series,
        marks: marks.to_vec(),
        zero_line: false,
        y_range: None,
    }
}

/// The diagram's data as CSV: one row per orbit and component.
pub fn diagram_csv(branches: &[DiagramBranch<'_>]) -> String {
    let mut out = String::from("branch,component,speed_m_s,amplitude_m,period_s,stable\n");
    for b in branches {
        for &(name, i) in &b.components {
            for pt in &b.branch.points {
                let o = &pt.orbit;
                out.push_str(&format!(
                    "{},{name},{:.9},{:.9e},{:.9},{}\n",
                    b.label, o.p, o.peak[i], o.period, o.stable
                ));
            }
        }
    }
    out
}
