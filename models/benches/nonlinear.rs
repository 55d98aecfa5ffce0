//! The nonlinear equations: the generated `rhs` and `jacobian` of the wheelset and
//! the bogie (saturated creep, flange), 10 s of the bogie simulated on its hunting
//! orbit, and the bifurcation diagrams of the wheelset and the bogie (Hopf point to
//! past the flange).

use criterion::{Criterion, criterion_group, criterion_main};
use kane::SVector;
use kane::core::analysis::ode::{Control, OdeOptions, integrate};
use models::hunting::{bogie_setup, branch_options, cycle_at, hunting, wheelset_setup};
use models::{Bogie, Wheelset};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let w = Wheelset::paper();
    let x = SVector::<f64, 8>::from_column_slice(&[0.0, 4e-3, 0.0, 2e-3, 3e-4, 0.0, 0.01, -0.02]);
    let mut g = c.benchmark_group("nonlinear_eval");
    g.bench_function("wheelset_rhs", |b| {
        b.iter(|| black_box(w.rhs(black_box(46.0), 0.0, &x).unwrap()))
    });
    g.bench_function("wheelset_jacobian", |b| {
        b.iter(|| black_box(w.jacobian(black_box(46.0), 0.0, &x).unwrap()))
    });
    let bg = Bogie::paper();
    let n = Bogie::NONLINEAR_STATE_NAMES.len();
    assert_eq!(n, 20);
    let xb = SVector::<f64, 20>::from_fn(|i, _| 1e-3 * ((i as f64) * 0.7).sin());
    g.bench_function("bogie_rhs", |b| {
        b.iter(|| black_box(bg.rhs(black_box(26.0), 0.0, &xb).unwrap()))
    });
    g.finish();

    // 10 s of the bogie on its hunting orbit at 1.1 times the linear critical speed.
    let h = hunting(&bg, &bogie_setup(&bg, 30.0), &branch_options()).unwrap();
    let lead_y = Bogie::NONLINEAR_STATE_NAMES
        .iter()
        .position(|s| *s == "lead_y")
        .unwrap();
    let cycle = cycle_at(&bg, &h, lead_y, bg.delta_f, 1.1 * h.linear_critical).unwrap();
    let x0 = SVector::<f64, 20>::from_column_slice(cycle.orbit.x0.as_slice());
    let v = cycle.speed;
    let opts = OdeOptions::default();
    let run = || {
        integrate(
            |t, s: &SVector<f64, 20>| bg.rhs(v, t, s),
            0.0,
            x0,
            10.0,
            &opts,
            |_, _| [],
            |_| Control::Continue,
        )
        .unwrap()
    };
    let o = run();
    println!(
        "bogie, 10 s on the hunting orbit at {v:.3} m/s (rtol 1e-8): {} steps, {} rejected, {} evaluations",
        o.steps, o.rejected, o.evaluations
    );
    // Looser, with the four flange kinks (each wheelset's y at +-delta_f) as events so
    // that no step straddles one.
    let names = Bogie::NONLINEAR_STATE_NAMES;
    let trail_y = names.iter().position(|s| *s == "trail_y").unwrap();
    let d = bg.delta_f;
    let loose = OdeOptions {
        rtol: 1e-6,
        atol: 1e-9,
        ..OdeOptions::default()
    };
    let run_loose = || {
        integrate(
            |t, s: &SVector<f64, 20>| bg.rhs(v, t, s),
            0.0,
            x0,
            10.0,
            &loose,
            |_, s| [s[lead_y] - d, s[lead_y] + d, s[trail_y] - d, s[trail_y] + d],
            |_| Control::Continue,
        )
        .unwrap()
    };
    let o = run_loose();
    println!(
        "bogie, 10 s (rtol 1e-6, flange events): {} steps, {} rejected, {} evaluations, {} events",
        o.steps, o.rejected, o.evaluations, o.events
    );
    // rtol 1e-5 without events, and its accuracy: the largest deviation of the lateral
    // displacements from an rtol 1e-11 run, sampled at the end of every second.
    let with = |rtol: f64| OdeOptions {
        rtol,
        atol: rtol * 1e-3,
        ..OdeOptions::default()
    };
    let run_with = |o: &OdeOptions, until: f64| {
        integrate(
            |t, s: &SVector<f64, 20>| bg.rhs(v, t, s),
            0.0,
            x0,
            until,
            o,
            |_, _| [],
            |_| Control::Continue,
        )
        .unwrap()
    };
    let (coarse, fine) = (with(1e-5), with(1e-11));
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        let (a, r) = (run_with(&coarse, k as f64), run_with(&fine, k as f64));
        worst = worst.max(
            (a.x[lead_y] - r.x[lead_y])
                .abs()
                .max((a.x[trail_y] - r.x[trail_y]).abs()),
        );
    }
    let o = run_with(&coarse, 10.0);
    println!(
        "bogie, 10 s (rtol 1e-5, atol 1e-8, no events): {} steps, {} rejected, {} evaluations; \
         largest deviation of lead_y/trail_y from rtol 1e-11 at whole seconds {worst:.2e} m",
        o.steps, o.rejected, o.evaluations
    );
    let mut g = c.benchmark_group("simulation");
    g.sample_size(20);
    g.bench_function("bogie_10_s_rtol_1e-5", |b| {
        b.iter(|| black_box(run_with(&coarse, 10.0)))
    });
    g.bench_function("bogie_10_s_on_the_hunting_orbit", |b| {
        b.iter(|| black_box(run()))
    });
    g.bench_function("bogie_10_s_rtol_1e-6_flange_events", |b| {
        b.iter(|| black_box(run_loose()))
    });
    g.finish();

    let mut g = c.benchmark_group("bifurcation_diagram");
    g.sample_size(10);
    g.bench_function("wheelset_hopf_to_55_m_s", |b| {
        b.iter(|| black_box(hunting(&w, &wheelset_setup(&w, 55.0), &branch_options()).unwrap()))
    });
    g.bench_function("bogie_hopf_to_30_m_s", |b| {
        b.iter(|| black_box(hunting(&bg, &bogie_setup(&bg, 30.0), &branch_options()).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
