//! The Dormand–Prince integrator against closed forms: the harmonic oscillator, a
//! linear system against its matrix exponential, the measured order of convergence,
//! event times on a kink, and the typed errors.

use kane_core::analysis::ode::{Control, Observation, OdeError, OdeOptions, integrate};
use kane_core::analysis::{SMatrix, SVector};

type V2 = SVector<f64, 2>;

fn oscillator(_t: f64, x: &V2) -> Result<V2, String> {
    Ok(V2::new(x[1], -x[0]))
}

fn tight() -> OdeOptions {
    OdeOptions {
        rtol: 1e-11,
        atol: 1e-13,
        ..OdeOptions::default()
    }
}

#[test]
fn harmonic_oscillator_follows_cos_and_dense_output_between_steps() {
    let mut worst_dense = 0.0_f64;
    let out = integrate(
        oscillator,
        0.0,
        V2::new(1.0, 0.0),
        20.0,
        &tight(),
        |_, _| [],
        |o| {
            if let Observation::Step(d) = o {
                for k in 1..4 {
                    let t = d.t0() + (d.t1() - d.t0()) * f64::from(k) / 4.0;
                    worst_dense = worst_dense.max((d.at(t)[0] - t.cos()).abs());
                }
            }
            Control::Continue
        },
    )
    .unwrap();
    assert!((out.t - 20.0).abs() < 1e-15);
    assert!((out.x[0] - 20f64.cos()).abs() < 1e-9, "{}", out.x[0]);
    assert!((out.x[1] + 20f64.sin()).abs() < 1e-9);
    assert!(worst_dense < 1e-9, "dense output error {worst_dense}");
    assert!(out.steps > 10 && out.evaluations >= 6 * out.steps);
}

#[test]
fn backwards_in_time() {
    let out = integrate(
        oscillator,
        3.0,
        V2::new(3f64.cos(), -3f64.sin()),
        -1.0,
        &tight(),
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap();
    assert!((out.x[0] - 1f64.cos()).abs() < 1e-9);
}

#[test]
fn linear_system_matches_the_matrix_exponential() {
    // A damped 2-DOF system with gyroscopic coupling.
    let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0, //
        -4.0, 1.0, -0.1, 2.0, //
        1.0, -9.0, -2.0, -0.3,
    ]);
    let x0 = SVector::<f64, 4>::new(1e-3, -2e-3, 0.0, 5e-3);
    let f = |_t: f64, x: &SVector<f64, 4>| Ok::<_, String>(a * x);
    let out = integrate(f, 0.0, x0, 7.5, &tight(), |_, _| [], |_| Control::Continue).unwrap();
    let exact = (a * 7.5).exp() * x0;
    let err = (out.x - exact).norm() / exact.norm();
    assert!(err < 1e-8, "relative error {err}");
}

/// Global error at fixed steps h and h/2 (tolerances loose, steps capped): the
/// ratio is 2^5 for a fifth-order method.
#[test]
fn order_of_convergence_is_five() {
    let error_at = |h: f64| {
        let opts = OdeOptions {
            rtol: 0.5,
            atol: 1e3,
            first_step: Some(h),
            max_step: h,
            ..OdeOptions::default()
        };
        let out = integrate(
            oscillator,
            0.0,
            V2::new(1.0, 0.0),
            2.0,
            &opts,
            |_, _| [],
            |_| Control::Continue,
        )
        .unwrap();
        assert_eq!(out.rejected, 0);
        (out.x[0] - 2f64.cos()).abs()
    };
    let (e1, e2, e3) = (error_at(0.1), error_at(0.05), error_at(0.025));
    let p1 = (e1 / e2).log2();
    let p2 = (e2 / e3).log2();
    assert!(
        (4.6..5.6).contains(&p1) && (4.6..5.6).contains(&p2),
        "{p1} {p2}: {e1:e} {e2:e} {e3:e}"
    );
}

/// A dead-band spring `x'' = -k deadzone(x, d)`: the kink at `x = d` is an event.
/// Started at rest at `x = 2 d`, `x - d = d cos(sqrt(k) t)` until the kink, which is
/// reached at `t = pi / (2 sqrt(k))`.
#[test]
fn an_event_lands_on_the_kink() {
    let (k, d) = (4.0, 0.01);
    let f = move |_t: f64, x: &V2| {
        Ok::<_, String>(V2::new(x[1], -k * kane_core::func::real::deadzone(x[0], d)))
    };
    let mut seen = Vec::new();
    let out = integrate(
        f,
        0.0,
        V2::new(2.0 * d, 0.0),
        3.0,
        &tight(),
        |_, x| [x[0] - d, x[0] + d],
        |o| {
            if let Observation::Event(e) = o {
                seen.push((e.index, e.t, e.rising));
            }
            Control::Continue
        },
    )
    .unwrap();
    let t1 = std::f64::consts::PI / (2.0 * k.sqrt());
    assert!((seen[0].1 - t1).abs() < 1e-10, "{:?}", seen[0]);
    assert_eq!((seen[0].0, seen[0].2), (0, false));
    // Then free flight at speed d sqrt(k) across the band of width 2 d.
    let t2 = t1 + 2.0 * d / (d * k.sqrt());
    assert!((seen[1].1 - t2).abs() < 1e-10, "{:?}", seen[1]);
    assert_eq!((seen[1].0, seen[1].2), (1, false));
    assert_eq!(out.events, seen.len());
}

#[test]
fn stopping_at_an_event() {
    let out = integrate(
        oscillator,
        0.0,
        V2::new(1.0, 0.0),
        10.0,
        &tight(),
        |_, x| [x[0]],
        |o| match o {
            Observation::Event(_) => Control::Stop,
            Observation::Step(_) => Control::Continue,
        },
    )
    .unwrap();
    let e = out.stopped_at.unwrap();
    assert!((e.t - std::f64::consts::FRAC_PI_2).abs() < 1e-11);
    assert!(out.x[0].abs() < 1e-10 && (out.x[1] + 1.0).abs() < 1e-9);
}

#[test]
fn blow_up_is_a_typed_error_near_the_singularity() {
    // x' = x^2 from 1: x = 1 / (1 - t), infinite at t = 1.
    let f = |_t: f64, x: &SVector<f64, 1>| Ok::<_, String>(SVector::<f64, 1>::new(x[0] * x[0]));
    let e = integrate(
        f,
        0.0,
        SVector::<f64, 1>::new(1.0),
        2.0,
        &OdeOptions::default(),
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap_err();
    let t = match e {
        OdeError::StepUnderflow { t, .. }
        | OdeError::NotFinite { t, .. }
        | OdeError::Rhs { t, .. }
        | OdeError::TooManySteps { t, .. } => t,
        other => panic!("{other}"),
    };
    assert!((t - 1.0).abs() < 1e-3, "{t}");
}

#[test]
fn a_failing_rhs_is_reported_with_its_time() {
    // The model is defined for x < 2 only; the state reaches 2 at t = 1.
    let f = |_t: f64, x: &SVector<f64, 1>| {
        if x[0] >= 2.0 {
            Err("singular mass matrix".to_string())
        } else {
            Ok(SVector::<f64, 1>::new(1.0))
        }
    };
    let e = integrate(
        f,
        0.0,
        SVector::<f64, 1>::new(1.0),
        5.0,
        &OdeOptions::default(),
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap_err();
    match e {
        OdeError::Rhs { t, message } => {
            assert!((t - 1.0).abs() < 1e-6, "{t}");
            assert!(message.contains("singular"));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn bad_inputs_are_refused() {
    let run = |x0: V2, t1: f64, opts: OdeOptions| {
        integrate(
            oscillator,
            0.0,
            x0,
            t1,
            &opts,
            |_, _| [],
            |_| Control::Continue,
        )
    };
    let ok = V2::new(1.0, 0.0);
    for (x0, t1, opts) in [
        (V2::new(f64::NAN, 0.0), 1.0, OdeOptions::default()),
        (ok, f64::INFINITY, OdeOptions::default()),
        (
            ok,
            1.0,
            OdeOptions {
                rtol: 0.0,
                ..OdeOptions::default()
            },
        ),
        (
            ok,
            1.0,
            OdeOptions {
                max_step: -1.0,
                ..OdeOptions::default()
            },
        ),
        (
            ok,
            1.0,
            OdeOptions {
                first_step: Some(0.0),
                ..OdeOptions::default()
            },
        ),
    ] {
        assert!(matches!(
            run(x0, t1, opts),
            Err(OdeError::InvalidInput { .. })
        ));
    }
    let few = OdeOptions {
        max_steps: 3,
        ..tight()
    };
    assert!(matches!(
        run(ok, 100.0, few),
        Err(OdeError::TooManySteps { .. })
    ));
}

/// Dynamic-size vectors (`DVector`, as the variational equations of periodic orbits
/// use) give the same solution as fixed-size ones.
#[test]
fn dynamic_size_matches_fixed_size() {
    use kane_core::analysis::DVector;
    let fixed = integrate(
        oscillator,
        0.0,
        V2::new(0.3, -0.2),
        4.0,
        &tight(),
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap();
    let f = |_t: f64, x: &DVector<f64>| Ok::<_, String>(DVector::from_vec(vec![x[1], -x[0]]));
    let dynamic = integrate(
        f,
        0.0,
        DVector::from_vec(vec![0.3, -0.2]),
        4.0,
        &tight(),
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap();
    assert_eq!(fixed.steps, dynamic.steps);
    assert!((fixed.x[0] - dynamic.x[0]).abs() < 1e-15 && (fixed.x[1] - dynamic.x[1]).abs() < 1e-15);
}
