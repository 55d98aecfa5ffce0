//! The nonlinear part of the job: for the wheelset and the bogie with creep
//! saturation and flange contact, the linear critical speed, the Hopf point of the
//! nonlinear equations and its type, the folds and the nonlinear critical speed by
//! continuation and by the stepwise simulation, the hunting orbit at 1.1 times the
//! linear critical speed; the bifurcation diagrams for mu = 0.3 and 0.15.

use std::path::Path;
use std::time::Instant;

use kane::core::analysis::periodic::{Flow, HopfType};
use kane::{LinearModel, SVector};
use models::hunting::{
    CycleAt, DiagramBranch, Hunting, HuntingSetup, bogie_setup, branch_options, cycle_at,
    diagram_csv, diagram_panel, hunting, stepwise_critical, wheelset_setup,
};
use models::plot::svg;
use models::{Bogie, Wheelset};
use serde_json::{Value, json};

use crate::files::{self, Written};

/// One model's nonlinear figures.
pub struct NonlinearRow {
    /// JSON key and label.
    pub key: &'static str,
    /// Table label.
    pub what: &'static str,
    /// The analysis at mu = 0.3, or why it failed.
    pub hunting: Result<Hunting, String>,
    /// The same at mu = 0.15 (for the diagram).
    pub low_friction: Result<Hunting, String>,
    /// The nonlinear critical speed by the stepwise simulation.
    pub stepwise: Result<f64, String>,
    /// The orbit at 1.1 times the linear critical speed.
    pub at_1_1: Result<CycleAt, String>,
    /// Amplitude components (name, index) for the diagram.
    pub components: Vec<(&'static str, usize)>,
    /// Seconds for the continuation at mu = 0.3.
    pub continuation_s: f64,
    /// Seconds for the stepwise simulation.
    pub stepwise_s: f64,
}

fn index(names: &[&str], s: &str) -> usize {
    names.iter().position(|m| *m == s).unwrap_or(0)
}

/// The analysis of one model (generic over the model and its state size).
fn row<const N: usize, M: Flow + LinearModel + Clone>(
    key: &'static str,
    what: &'static str,
    model: &M,
    low: &M,
    setup: &HuntingSetup<'static>,
    components: Vec<(&'static str, usize)>,
    rhs: impl Fn(&M, f64, f64, &SVector<f64, N>) -> Result<SVector<f64, N>, kane::core::Error>,
) -> NonlinearRow {
    let amp = index(setup.names, setup.amplitude);
    let t = Instant::now();
    let h = hunting(model, setup, &branch_options()).map_err(|e| e.to_string());
    let continuation_s = t.elapsed().as_secs_f64();
    let low_friction = hunting(low, setup, &branch_options()).map_err(|e| e.to_string());
    let (mut stepwise, mut at_1_1) = (Err("no branch".to_string()), Err("no branch".to_string()));
    let t = Instant::now();
    if let Ok(h) = &h {
        at_1_1 = cycle_at(model, h, amp, setup.clearance, 1.1 * h.linear_critical)
            .map_err(|e| e.to_string());
        if let Some(fold) = h.nonlinear_critical() {
            stepwise = cycle_at(model, h, amp, setup.clearance, 1.02 * fold)
                .map_err(|e| e.to_string())
                .and_then(|start| {
                    stepwise_critical::<N, _>(
                        |v, t, x| rhs(model, v, t, x),
                        &h.spec,
                        &start.orbit,
                        amp,
                        0.004 * fold,
                        600.0,
                        0.9 * fold,
                    )
                    .map(|(v, _)| v)
                    .map_err(|e| e.to_string())
                });
        }
    }
    NonlinearRow {
        key,
        what,
        hunting: h,
        low_friction,
        stepwise,
        at_1_1,
        components,
        continuation_s,
        stepwise_s: t.elapsed().as_secs_f64(),
    }
}

/// Computes both models.
pub fn compute() -> Vec<NonlinearRow> {
    let w = Wheelset::paper();
    let wl = Wheelset { mu: 0.15, ..w };
    let wn = Wheelset::NONLINEAR_STATE_NAMES;
    let b = Bogie::paper();
    let bl = Bogie { mu: 0.15, ..b };
    let bn = Bogie::NONLINEAR_STATE_NAMES;
    vec![
        row::<8, _>(
            "wheelset",
            "wheelset (Tu 2020) + saturation + flange",
            &w,
            &wl,
            &wheelset_setup(&w, 55.0),
            vec![("y", index(&wn, "y"))],
            |m, v, t, x| m.rhs(v, t, x),
        ),
        row::<20, _>(
            "bogie",
            "bogie + saturation + flange",
            &b,
            &bl,
            &bogie_setup(&b, 30.0),
            vec![
                ("lead_y", index(&bn, "lead_y")),
                ("trail_y", index(&bn, "trail_y")),
            ],
            |m, v, t, x| m.rhs(v, t, x),
        ),
    ]
}

fn kmh(v: f64) -> String {
    format!("{:.2}", v * 3.6)
}

fn kind(k: HopfType) -> &'static str {
    match k {
        HopfType::Subcritical => "subcritical",
        HopfType::Supercritical => "supercritical",
    }
}

/// The table.
pub fn print(rows: &[NonlinearRow]) {
    println!(
        "\nNonlinear hunting (creep saturation mu = 0.3, flange clearance 9.1 mm, rail \
         stiffness 1.46e7 N/m; km/h):\n"
    );
    for r in rows {
        println!("  {}", r.what);
        match &r.hunting {
            Ok(h) => {
                println!(
                    "    linear critical speed (first order in lambda): {}",
                    kmh(h.linear_critical)
                );
                println!(
                    "    Hopf point of the nonlinear equations (exact in lambda): {} ({}, {:.3} Hz)",
                    kmh(h.hopf.p),
                    kind(h.kind()),
                    h.hopf.omega / std::f64::consts::TAU
                );
                let folds: Vec<String> = h.folds().iter().map(|f| kmh(*f)).collect();
                println!(
                    "    folds: {}",
                    if folds.is_empty() {
                        "none".into()
                    } else {
                        folds.join(", ")
                    }
                );
                match h.nonlinear_critical() {
                    Some(v) => println!("    nonlinear critical speed, continuation: {}", kmh(v)),
                    None => println!("    nonlinear critical speed, continuation: no stable orbit"),
                }
                match &r.stepwise {
                    Ok(v) => println!(
                        "    nonlinear critical speed, stepwise simulation: {}",
                        kmh(*v)
                    ),
                    Err(e) => println!("    nonlinear critical speed, stepwise simulation: ({e})"),
                }
                match &r.at_1_1 {
                    Ok(c) => println!(
                        "    orbit at 1.1 x linear ({}): amplitude {:.2} mm, {:.3} Hz, {}",
                        kmh(c.speed),
                        c.amplitude * 1e3,
                        c.frequency_hz,
                        if c.flange {
                            "touches the flange"
                        } else {
                            "inside the flange clearance"
                        }
                    ),
                    Err(e) => println!("    orbit at 1.1 x linear: ({e})"),
                }
                println!(
                    "    {} orbits continued in {:.2} s; stepwise simulation {:.2} s",
                    h.branch.points.len(),
                    r.continuation_s,
                    r.stepwise_s
                );
            }
            Err(e) => println!("    ({e})"),
        }
        if let Ok(l) = &r.low_friction {
            println!(
                "    mu = 0.15: Hopf {} ({}), nonlinear critical speed {}",
                kmh(l.hopf.p),
                kind(l.kind()),
                l.nonlinear_critical().map_or("none".into(), kmh)
            );
        }
    }
}

fn r6(x: f64) -> Value {
    json!((x * 1e6).round() / 1e6)
}

/// `"nonlinear": {"wheelset": {..}, "bogie": {..}}`.
pub fn json(rows: &[NonlinearRow]) -> Value {
    let mut out = serde_json::Map::new();
    for r in rows {
        let v = match &r.hunting {
            Ok(h) => json!({
                "linear_critical_speed_kmh": r6(h.linear_critical * 3.6),
                "hopf_speed_kmh": r6(h.hopf.p * 3.6),
                "hopf_frequency_hz": r6(h.hopf.omega / std::f64::consts::TAU),
                "hopf_type": kind(h.kind()),
                "fold_speeds_kmh": h.folds().iter().map(|f| r6(f * 3.6)).collect::<Vec<_>>(),
                "nonlinear_critical_speed_kmh": h.nonlinear_critical().map(|v| r6(v * 3.6)),
                "nonlinear_critical_speed_stepwise_kmh": r.stepwise.as_ref().ok().map(|v| r6(v * 3.6)),
                "at_1_1_linear": r.at_1_1.as_ref().ok().map(|c| json!({
                    "speed_kmh": r6(c.speed * 3.6),
                    "amplitude_mm": r6(c.amplitude * 1e3),
                    "frequency_hz": r6(c.frequency_hz),
                    "touches_flange": c.flange,
                })),
                "orbits": h.branch.points.len(),
                "mu_0_15": r.low_friction.as_ref().ok().map(|l| json!({
                    "hopf_speed_kmh": r6(l.hopf.p * 3.6),
                    "hopf_type": kind(l.kind()),
                    "nonlinear_critical_speed_kmh": l.nonlinear_critical().map(|v| r6(v * 3.6)),
                })),
            }),
            Err(e) => json!({ "error": e }),
        };
        out.insert(r.key.to_string(), v);
    }
    Value::Object(out)
}

/// The bifurcation diagrams (SVG and CSV).
pub fn write(dir: &Path, rows: &[NonlinearRow], w: &mut Written) {
    for r in rows {
        let (Ok(h), Ok(l)) = (&r.hunting, &r.low_friction) else {
            w.errors
                .push(format!("bifurcation diagram of the {}: no branch", r.key));
            continue;
        };
        let branches = [
            DiagramBranch {
                label: "mu = 0.3".into(),
                branch: &h.branch,
                components: r.components.clone(),
            },
            DiagramBranch {
                label: "mu = 0.15".into(),
                branch: &l.branch,
                components: r.components.clone(),
            },
        ];
        let mut marks = vec![
            (
                format!("linear {} km/h", kmh(h.linear_critical)),
                h.linear_critical,
            ),
            (format!("Hopf {} km/h", kmh(h.hopf.p)), h.hopf.p),
        ];
        if let Some(v) = h.nonlinear_critical() {
            marks.push((format!("nonlinear critical {} km/h", kmh(v)), v));
        }
        let panel = diagram_panel(
            &format!("{}: bifurcation diagram", r.what),
            &branches,
            &marks,
        );
        let name = format!("bifurcation_{}", r.key);
        w.record(files::write(
            &dir.join(format!("{name}.csv")),
            &diagram_csv(&branches),
        ));
        match svg(&[panel], 1, 1, (900, 560)) {
            Ok(image) => w.record(files::write(&dir.join(format!("{name}.svg")), &image)),
            Err(e) => w.errors.push(format!("{name}.svg: {e}")),
        }
    }
}
