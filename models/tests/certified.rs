//! The certified stability analysis on the shipped models: the critical speeds of the
//! sampled searches kept (to 1e-9), every route agreeing, the wagon's window found
//! (which the sampled search steps over), and every speed certified.

use kane::LinearModel;
use kane::core::analysis::{AnalysisError, CriticalSpeedOptions, Direction};
use models::errata::corrected;
use models::{
    Bogie, GargDukkipatiEq97, GargDukkipatiEq97Reported, PrintedEq93, Vehicle, Wagon, Wheelset,
    WheelsetLiteral,
};

const LO: f64 = 5.0;
const HI: f64 = 150.0;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The certified critical speed by both routes against the sampled searches; the
/// Routh route to `routh_tol`.
fn same_as_sampled<M: LinearModel>(name: &str, m: &M) {
    same_as_sampled_to(name, m, 1e-9);
}

fn same_as_sampled_to<M: LinearModel>(name: &str, m: &M, routh_tol: f64) {
    let s = m.stability(LO, HI).unwrap();
    assert!(s.certified(), "{name}: uncertified {:?}", s.uncertified);
    let c = s.critical_speed().unwrap();
    let routh = m.critical_speed_routh(LO, HI).unwrap();
    let opts = CriticalSpeedOptions::default();
    let old = m.critical_speed_with(LO, HI, &opts).unwrap();
    let old_routh = m.critical_speed_routh_with(LO, HI, &opts).unwrap();
    assert!(
        rel(c.speed, old.speed) < 1e-9,
        "{name}: {} vs {}",
        c.speed,
        old.speed
    );
    assert!(
        rel(routh.speed, old_routh.speed) < routh_tol,
        "{name}: {} vs {}",
        routh.speed,
        old_routh.speed
    );
    assert!(rel(c.frequency_hz, old.frequency_hz) < 1e-6, "{name}");
    // The certified bracket holds the crossing.
    let change = s.changes.iter().find(|x| x.destabilises()).unwrap();
    let (lo, hi) = change.certified_bracket.unwrap();
    assert!(lo <= c.speed && c.speed <= hi, "{name}");
    assert!(hi - lo < 1e-3 * hi, "{name}: bracket {lo} {hi}");
}

#[test]
fn the_shipped_wheelsets_keep_their_critical_speeds() {
    let p = Wheelset::paper();
    same_as_sampled("generated", &p);
    same_as_sampled("literal contact", &WheelsetLiteral::paper());
    same_as_sampled("printed (93)", &PrintedEq93(p));
    same_as_sampled("printed (97)", &GargDukkipatiEq97(p));
    same_as_sampled("(97) as reported", &GargDukkipatiEq97Reported(p));
    for which in [&[0][..], &[1], &[0, 1]] {
        same_as_sampled("(93) corrected", &corrected(p, which));
    }
}

#[test]
fn the_bogie_and_the_vehicle_keep_their_critical_speeds() {
    same_as_sampled("bogie", &Bogie::paper());
    // The Routh pivots of the vehicle's degree-34 characteristic polynomial carry the
    // rounding of its coefficients: that route places the crossing to about 1e-7
    // (the sampled Routh search already differs from the eigenvalues by 4e-9, and
    // where the root finder starts decides where in that noise it stops). The
    // eigenvalue route keeps 1e-9.
    same_as_sampled_to("vehicle", &Vehicle::paper(), 2e-7);
}

#[test]
fn the_wagon_window_is_found_by_every_route() {
    let w = Wagon::freight();
    // The sampled search steps over the window at walking pace.
    let sampled = w
        .critical_speed_with(1.0, 100.0, &CriticalSpeedOptions::default())
        .unwrap();
    assert!(sampled.speed > 30.0, "{}", sampled.speed);
    // The certified analysis finds it, by both routes.
    let s = w.stability(1.0, 100.0).unwrap();
    assert!(s.certified());
    let first: Vec<(f64, (usize, usize))> = s
        .changes
        .iter()
        .map(|c| (c.crossing.speed, c.unstable_roots))
        .collect();
    assert!(first.len() >= 3, "{first:?}");
    assert!(
        (3.55..3.65).contains(&first[0].0) && first[0].1 == (0, 2),
        "{first:?}"
    );
    assert!(
        (4.45..4.55).contains(&first[1].0) && first[1].1 == (2, 0),
        "{first:?}"
    );
    assert!(
        (32.8..32.95).contains(&first[2].0) && first[2].1 == (0, 2),
        "{first:?}"
    );
    let stable: Vec<(f64, f64)> = s.stable_windows().map(|w| (w.from, w.to)).collect();
    assert_eq!(stable.len(), 2, "{stable:?}");
    let eig = w.critical_speed(1.0, 100.0).unwrap();
    let routh = w.critical_speed_routh(1.0, 100.0).unwrap();
    assert_eq!(eig.speed, first[0].0);
    assert!(
        rel(routh.speed, eig.speed) < 1e-9,
        "{} {}",
        routh.speed,
        eig.speed
    );
    assert_eq!(eig.direction, Direction::BecomesUnstable);
    // A window's two ends bracket a growing root: at the midpoint it is unstable.
    let mid = (first[0].0 + first[1].0) / 2.0;
    let grow = w.modes(mid).unwrap();
    assert!(grow.iter().any(|m| m.eigenvalue.re > 0.0));
}

#[test]
fn a_model_unstable_throughout_has_no_critical_speed() {
    let w = Wagon::freight();
    let s = w.stability(3.7, 4.4).unwrap();
    assert!(s.changes.is_empty());
    assert_eq!(s.windows.len(), 1);
    assert_eq!(s.windows[0].unstable_roots, 2);
    assert!(matches!(
        s.critical_speed(),
        Err(AnalysisError::NoCrossing { .. })
    ));
}

#[test]
fn buffers_kept_between_calls_change_nothing() {
    // The analysis hands its buffers back per thread for the next call
    // (`analysis/spare.rs`). Calls on one thread that alternate models of 4, 12 and
    // 4 states again (the buffers resized each time) give exactly what each gives on
    // a thread of its own, which starts with none.
    let fresh = |f: fn() -> kane::core::analysis::Stability| std::thread::spawn(f).join().unwrap();
    let wheelset = || Wheelset::paper().stability(1.0, 300.0).unwrap();
    let bogie = || Bogie::paper().stability(LO, HI).unwrap();
    let wagon = || Wagon::freight().stability(1.0, 30.0).unwrap();
    let alone = [fresh(wheelset), fresh(bogie), fresh(wagon)];
    for _ in 0..2 {
        let here = [wheelset(), bogie(), wagon()];
        for (a, b) in alone.iter().zip(&here) {
            assert_eq!(a, b);
            assert!(!a.changes.is_empty() && a.certified());
        }
    }
}
