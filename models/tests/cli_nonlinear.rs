//! The command line's nonlinear subcommands on the wheelset (`kane::cli::run_nonlinear`):
//! `simulate` against the integrator run directly on the generated `rhs`, a decaying
//! perturbation below the critical speed and a growing one above it, and
//! `bifurcation` against `models::hunting` (the Hopf point, the folds and the
//! nonlinear critical speed of the README's table).

use kane::core::analysis::DVector;
use kane::core::analysis::ode::{Control, OdeOptions, integrate};
use kane::core::analysis::periodic::Flow;
use models::Wheelset;
use models::hunting::{branch_options, hunting, wheelset_setup};
use serde_json::Value;

fn run(args: &[&str]) -> (u8, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let mut all = vec!["wheelset"];
    all.extend_from_slice(args);
    let code = kane::cli::run_nonlinear_with(Wheelset::paper(), all, &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn simulate_is_the_integrator_on_the_generated_equations() {
    let (code, out, err) = run(&[
        "simulate", "--speed", "30", "--time", "1", "--every", "0.25", "--start", "y=0.002",
    ]);
    assert_eq!(code, 0, "{err}");
    let t = column(&out, "t");
    assert_eq!(t, [0.0, 0.25, 0.5, 0.75, 1.0]);
    let y = column(&out, "y");
    // The same integration, directly.
    let mut w = Wheelset::paper();
    let names = Wheelset::NONLINEAR_STATE_NAMES;
    let mut x0 = DVector::zeros(names.len());
    x0[names.iter().position(|n| *n == "y").unwrap()] = 0.002;
    let end = integrate(
        |t, x: &DVector<f64>| Flow::rhs(&mut w, 30.0, t, x),
        0.0,
        x0,
        1.0,
        &OdeOptions {
            rtol: 1e-8,
            atol: 1e-11,
            ..OdeOptions::default()
        },
        |_, _| [0.0; 0],
        |_| Control::Continue,
    )
    .unwrap();
    let iy = names.iter().position(|n| *n == "y").unwrap();
    // With --out, the same CSV and one panel per state.
    let dir = std::env::temp_dir().join(format!("kane-cli-sim-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let (code, again, err) = run(&[
        "--out",
        dir.to_str().unwrap(),
        "simulate",
        "--speed",
        "30",
        "--time",
        "1",
        "--every",
        "0.25",
        "--start",
        "y=0.002",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(again, out);
    assert_eq!(
        std::fs::read_to_string(dir.join("simulate.csv")).unwrap(),
        out
    );
    assert!(
        std::fs::read_to_string(dir.join("simulate.svg"))
            .unwrap()
            .starts_with("<svg")
    );
    std::fs::remove_dir_all(&dir).ok();
    assert!((y[4] - end.x[iy]).abs() < 1e-9, "{} vs {}", y[4], end.x[iy]);
}

#[test]
fn a_perturbation_decays_below_the_critical_speed_and_grows_above() {
    let peak_late = |speed: &str| {
        let (code, out, err) = run(&[
            "simulate", "--speed", speed, "--time", "6", "--every", "0.01", "--start", "y=0.001",
        ]);
        assert_eq!(code, 0, "{err}");
        let y = column(&out, "y");
        y[y.len() - 100..]
            .iter()
            .fold(0.0_f64, |a, v| a.max(v.abs()))
    };
    // The linear critical speed is 46.71 m/s (168.14 km/h): from 1 mm, the last
    // second's peak is below half of it at 40 m/s, above three times it at 55 m/s.
    let (below, above) = (peak_late("40"), peak_late("55"));
    assert!(below < 0.5e-3, "decays at 40 m/s: {below}");
    assert!(above > 3e-3, "grows at 55 m/s: {above}");
    let (code, out, err) = run(&[
        "--json",
        "simulate",
        "--speed",
        "40",
        "--time",
        "0.5",
        "--start",
        "psi=0.001",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["samples"], 51);
    assert!(j["peak"]["psi"].as_f64().unwrap() >= 0.001);
    let (code, _, err) = run(&["simulate", "--speed", "40", "--start", "q9=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("`q9` is not in the nonlinear state"), "{err}");
}

#[test]
fn bifurcation_is_the_hunting_analysis() {
    let (code, out, err) = run(&[
        "--json",
        "bifurcation",
        "--section",
        "u5",
        "--amplitude",
        "y",
        "--clearance",
        "0.0091",
        "--hi",
        "55",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: Value = serde_json::from_str(&out).unwrap();
    let w = Wheelset::paper();
    let h = hunting(&w, &wheelset_setup(&w, 55.0), &branch_options()).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b.abs();
    assert!(close(j["hopf"]["speed"].as_f64().unwrap(), h.hopf.p));
    assert_eq!(j["hopf"]["kind"], "subcritical");
    let nl = j["nonlinear_critical_speed"].as_f64().unwrap();
    assert!(close(nl, h.nonlinear_critical().unwrap()));
    // 170.93 km/h, the README's figure.
    assert!((nl * 3.6 - 170.93).abs() < 0.01, "{}", nl * 3.6);
    assert_eq!(j["folds"].as_array().unwrap().len(), h.folds().len());
}
