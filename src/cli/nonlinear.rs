//! The nonlinear subcommands of the command line, for models that emit `jacobian`
//! (they implement [`Flow`]): `simulate` (the nonlinear equations integrated from a
//! perturbed centred state, sampled) and `bifurcation` (the Hopf point, the branch of
//! hunting orbits, its folds and the nonlinear critical speed, by
//! [`crate::hunting`]).

use super::{Failure, Files};
use crate::hunting::{HuntingSetup, branch_options, hunting};
use crate::plot::{Panel, Series};
use crate::{LinearModel, ModelInfo};
use kane_core::analysis::DVector;
use kane_core::analysis::ode::{Control, Observation, OdeOptions, integrate};
use kane_core::analysis::periodic::Flow;
use serde_json::{Value, json};

/// The arguments of `simulate`.
pub struct Simulate<'a> {
    pub files: bool,
    pub speed: f64,
    pub time: f64,
    pub every: f64,
    pub start: &'a [String],
    pub rtol: f64,
}

/// The arguments of `bifurcation`.
pub struct Bifurcation<'a> {
    pub files: bool,
    pub section: &'a str,
    pub amplitude: &'a str,
    pub clearance: f64,
    pub bound: Option<f64>,
    pub lo: f64,
    pub hi: f64,
}

/// The two subcommands on one model.
pub trait Nonlinear {
    /// `simulate` (its CSV and figure into `files` when `a.files` is set).
    fn simulate(&self, a: &Simulate<'_>, json: bool, files: &mut Files) -> Result<String, Failure>;
    /// `bifurcation`.
    fn bifurcation(
        &self,
        a: &Bifurcation<'_>,
        json: bool,
        files: &mut Files,
    ) -> Result<String, Failure>;
}

/// A model whose nonlinear equations the command line may use.
pub struct With<M>(pub M);

fn index(names: &[&str], n: &str) -> Result<usize, Failure> {
    names.iter().position(|x| *x == n).ok_or_else(|| {
        Failure::Refused(format!(
            "`{n}` is not in the nonlinear state; it is {}",
            names.join(", ")
        ))
    })
}

impl<M: Flow + LinearModel + ModelInfo + Clone> Nonlinear for With<M> {
    fn simulate(&self, a: &Simulate<'_>, json: bool, files: &mut Files) -> Result<String, Failure> {
        let names = M::nonlinear_state_names();
        let ok = a.speed.is_finite()
            && a.speed > 0.0
            && a.time.is_finite()
            && a.time > 0.0
            && a.every.is_finite()
            && a.every > 0.0
            && a.time / a.every <= 1e6
            && a.rtol.is_finite()
            && a.rtol > 0.0;
        if !ok {
            return Err(Failure::Refused(
                "simulate needs --speed > 0, --time > 0, 0 < --every with at most 1e6 samples, \
                 and --rtol > 0"
                    .into(),
            ));
        }
        let mut x0 = DVector::zeros(names.len());
        for s in a.start {
            let (k, v) = s
                .split_once('=')
                .ok_or_else(|| Failure::Refused(format!("`--start {s}`: expected NAME=VALUE")))?;
            let i = index(names, k.trim())?;
            x0[i] = v
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| Failure::Refused(format!("`--start {s}`: not a finite number")))?;
        }
        let mut m = self.0.clone();
        let opts = OdeOptions {
            rtol: a.rtol,
            atol: a.rtol * 1e-3,
            ..OdeOptions::default()
        };
        let mut samples: Vec<(f64, DVector<f64>)> = vec![(0.0, x0.clone())];
        let mut peak = x0.abs();
        let every = a.every;
        let speed = a.speed;
        let out = integrate(
            |t, x: &DVector<f64>| m.rhs(speed, t, x),
            0.0,
            x0,
            a.time,
            &opts,
            |_, _| [0.0; 0],
            |o: Observation<'_, nalgebra::Dyn>| {
                if let Observation::Step(d) = o {
                    let mut k = samples.len();
                    loop {
                        let t = k as f64 * every;
                        if t > d.t1() + 1e-12 * every {
                            break;
                        }
                        if t >= d.t0() {
                            let x = d.at(t);
                            for (p, v) in peak.iter_mut().zip(x.iter()) {
                                *p = p.max(v.abs());
                            }
                            samples.push((t, x));
                        }
                        k += 1;
                    }
                }
                Control::Continue
            },
        )
        .map_err(|e| Failure::Analysis(e.to_string()))?;
        let mut csv = format!("t,{}\n", names.join(","));
        for (t, x) in &samples {
            let row: Vec<String> = x.iter().map(|v| v.to_string()).collect();
            csv += &format!("{t},{}\n", row.join(","));
        }
        if a.files {
            let panels: Vec<Panel> = names
                .iter()
                .enumerate()
                .map(|(i, n)| Panel {
                    title: format!("{} at {speed}: {n}", M::NAME),
                    x_label: "t [s]".into(),
                    y_label: (*n).to_string(),
                    series: vec![Series {
                        name: (*n).to_string(),
                        points: samples.iter().map(|(t, x)| (*t, Some(x[i]))).collect(),
                        dots: false,
                    }],
                    ..Panel::default()
                })
                .collect();
            files.add("simulate", csv.clone(), &panels);
        }
        if json {
            let named = |v: &DVector<f64>| -> Value {
                Value::Object(
                    names
                        .iter()
                        .zip(v.iter())
                        .map(|(n, x)| ((*n).to_string(), json!(x)))
                        .collect(),
                )
            };
            return Ok(super::pretty(&json!({
                "speed": speed,
                "t_end": out.t,
                "samples": samples.len(),
                "peak": named(&peak),
                "final": named(&out.x),
                "steps": out.steps,
            })));
        }
        Ok(csv)
    }

    fn bifurcation(
        &self,
        a: &Bifurcation<'_>,
        json: bool,
        files: &mut Files,
    ) -> Result<String, Failure> {
        let names = M::nonlinear_state_names();
        index(names, a.section)?;
        let amp = index(names, a.amplitude)?;
        let ok = a.lo.is_finite()
            && a.hi.is_finite()
            && 0.0 < a.lo
            && a.lo < a.hi
            && a.clearance.is_finite()
            && a.clearance > 0.0;
        if !ok {
            return Err(Failure::Refused(
                "bifurcation needs 0 < --lo < --hi and --clearance > 0".into(),
            ));
        }
        let bound = a.bound.unwrap_or(1.3 * a.clearance);
        let setup = HuntingSetup {
            names,
            section: a.section,
            amplitude: a.amplitude,
            clearance: a.clearance,
            range: (a.lo, a.hi),
            bound,
        };
        let mut o = branch_options();
        // The shipped models' first orbit, 0.1 mm at a 9.1 mm clearance, scaled.
        o.first_amplitude = 1e-4 * a.clearance / 9.1e-3;
        let h = hunting(&self.0, &setup, &o).map_err(|e| Failure::Analysis(e.to_string()))?;
        let points: Vec<(f64, f64, f64, bool)> = h
            .branch
            .points
            .iter()
            .map(|p| {
                (
                    p.orbit.p,
                    p.orbit.peak[amp],
                    1.0 / p.orbit.period,
                    p.orbit.stable,
                )
            })
            .collect();
        let mut csv = String::from("speed,amplitude,frequency_hz,stable\n");
        for p in &points {
            csv += &format!("{},{},{},{}\n", p.0, p.1, p.2, p.3);
        }
        if a.files {
            let part = |stable: bool| Series {
                name: if stable {
                    "stable orbits"
                } else {
                    "unstable orbits"
                }
                .into(),
                points: points
                    .iter()
                    .map(|p| (p.0, (p.3 == stable).then_some(p.1)))
                    .collect(),
                dots: true,
            };
            let mut marks = vec![("Hopf".to_string(), h.hopf.p)];
            if let Some(v) = h.nonlinear_critical() {
                marks.push(("nonlinear critical".to_string(), v));
            }
            files.add(
                "bifurcation",
                csv.clone(),
                &[Panel {
                    title: format!("{}: hunting orbits", M::NAME),
                    x_label: "speed".into(),
                    y_label: format!("largest |{}|", a.amplitude),
                    series: vec![part(true), part(false)],
                    marks,
                    ..Panel::default()
                }],
            );
        }
        let kind = format!("{:?}", h.kind()).to_lowercase();
        let hopf_hz = h.hopf.omega / (2.0 * std::f64::consts::PI);
        if json {
            let pts: Vec<Value> = points
                .iter()
                .map(
                    |p| json!({"speed": p.0, "amplitude": p.1, "frequency_hz": p.2, "stable": p.3}),
                )
                .collect();
            return Ok(super::pretty(&json!({
                "linear_critical_speed": h.linear_critical,
                "hopf": {"speed": h.hopf.p, "frequency_hz": hopf_hz, "kind": kind},
                "folds": h.folds(),
                "nonlinear_critical_speed": h.nonlinear_critical(),
                "clearance": a.clearance,
                "branch": pts,
            })));
        }
        let mut s = format!(
            "linear critical speed: {:.4}\nHopf point: {:.4} ({hopf_hz:.4} Hz, {kind})\n\
             folds: {}\nnonlinear critical speed: {}\n\nspeed,amplitude,frequency_hz,stable\n",
            h.linear_critical,
            h.hopf.p,
            h.folds()
                .iter()
                .map(|f| format!("{f:.4}"))
                .collect::<Vec<_>>()
                .join(", "),
            h.nonlinear_critical()
                .map_or_else(|| "none in the range".to_string(), |v| format!("{v:.4}")),
        );
        s += csv.split_once('\n').map_or("", |(_, rows)| rows);
        Ok(s)
    }
}
