//! The nonlinear wheelset and bogie (creep saturation, flange contact): the exact
//! Jacobian against finite differences of `rhs`, the two linearisations (first order
//! in the conicity, exact in it) against each other, the linear matrices unchanged by
//! the nonlinear contact, small-amplitude growth rates against the eigenvalues,
//! periodic orbits against long simulations, and the nonlinear critical speed by
//! continuation against the stepwise simulation.
//!
//! The bogie's continuation and stepwise simulation take about 25 s in the test
//! profile (the branch passes a corner where its orbits graze the flange).

use kane::SVector;
use kane::core::analysis::ode::{Control, Observation, OdeOptions, integrate};
use kane::core::analysis::periodic::{Flow, HopfType, OrbitOptions, orbit};
use kane::core::analysis::{Complex, DMatrix, DVector, eigenvalues, mode_shape};
use models::hunting::{
    Hunting, bogie_setup, branch_options, cycle_at, hunting, stepwise_critical, wheelset_setup,
};
use models::{Bogie, Wheelset};

/// Central differences of `rhs` against the generated Jacobian, column by column.
fn check_jacobian<M: Flow>(m: &mut M, n: usize, v: f64, x: &DVector<f64>) -> f64 {
    let j = m.jacobian(v, 0.0, x).unwrap();
    let mut worst = 0.0_f64;
    let scale = j.amax().max(1.0);
    for c in 0..n {
        let h = 1e-6 * x[c].abs().max(1e-3);
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[c] += h;
        xm[c] -= h;
        let d = (m.rhs(v, 0.0, &xp).unwrap() - m.rhs(v, 0.0, &xm).unwrap()) / (2.0 * h);
        for r in 0..n {
            worst = worst.max((j[(r, c)] - d[r]).abs() / scale);
        }
    }
    worst
}

#[test]
fn jacobian_is_the_derivative_of_rhs() {
    let mut w = Wheelset::paper();
    let names = Wheelset::NONLINEAR_STATE_NAMES;
    let at = |pairs: &[(&str, f64)], n: usize, names: &[&str]| {
        let mut x = DVector::zeros(n);
        for (k, v) in pairs {
            x[names.iter().position(|m| m == k).unwrap()] = *v;
        }
        x
    };
    for x in [
        DVector::zeros(8),
        // Inside the flange clearance, saturated creep.
        at(
            &[
                ("y", 4e-3),
                ("psi", 2e-3),
                ("phi", 3e-4),
                ("u3", 0.02),
                ("u5", -0.05),
            ],
            8,
            &names,
        ),
        // Beyond it (away from its kink).
        at(
            &[("y", 1.1e-2), ("psi", -1e-3), ("u3", -0.01), ("u5", 0.1)],
            8,
            &names,
        ),
    ] {
        let e = check_jacobian(&mut w, 8, 46.0, &x);
        assert!(e < 1e-6, "wheelset at {x}: {e:e}");
    }
    let mut b = Bogie::paper();
    let bn = Bogie::NONLINEAR_STATE_NAMES;
    let n = bn.len();
    let x = at(
        &[
            ("lead_y", 3e-3),
            ("trail_y", -2e-3),
            ("lead_psi", 1e-3),
            ("y_f", 1e-3),
            ("lead_u5", 0.03),
        ],
        n,
        &bn,
    );
    for x in [DVector::zeros(n), x] {
        let e = check_jacobian(&mut b, n, 25.0, &x);
        assert!(e < 1e-6, "bogie: {e:e}");
    }
}

/// The nonlinear contact enters the nonlinear equations only: the linear matrices
/// are the same for any friction coefficient and flange stiffness.
#[test]
fn linear_matrices_do_not_depend_on_the_nonlinear_contact() {
    let w = Wheelset::paper();
    let stiff = Wheelset {
        mu: 1e12,
        k_f: 0.0,
        ..w
    };
    for v in [10.0, 46.0, 120.0] {
        assert_eq!(w.state_matrix(v).unwrap(), stiff.state_matrix(v).unwrap());
        assert_eq!(w.mass_matrix(v).unwrap(), stiff.mass_matrix(v).unwrap());
        assert_eq!(
            w.damping_matrix(v).unwrap(),
            stiff.damping_matrix(v).unwrap()
        );
        assert_eq!(
            w.stiffness_matrix(v).unwrap(),
            stiff.stiffness_matrix(v).unwrap()
        );
    }
    let b = Bogie::paper();
    let bs = Bogie {
        mu: 1e12,
        k_f: 0.0,
        ..b
    };
    assert_eq!(
        b.state_matrix(25.0).unwrap(),
        bs.state_matrix(25.0).unwrap()
    );
}

/// The eigenvalue of the hunting pair (largest imaginary part among the weakly
/// damped) of a matrix.
fn hunting_pair(a: &DMatrix<f64>) -> Complex<f64> {
    eigenvalues(a)
        .unwrap()
        .into_iter()
        .filter(|e| e.im > 1.0 && e.re > -5.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .unwrap()
}

/// Without saturation (`mu` huge), the Jacobian at the centred state is the state
/// matrix linearised in the states only, exact in the conicity; the generated state
/// matrix is first order in it too. Their hunting eigenvalues differ by O(lambda^2):
/// at a fifth of the conicity the difference shrinks about 25 times.
#[test]
fn exact_and_first_order_in_the_conicity_differ_by_its_square() {
    let diff = |lambda: f64| {
        let w = Wheelset {
            lambda,
            mu: 1e12,
            k_f: 0.0,
            ..Wheelset::paper()
        };
        let mut m = w;
        let v = 40.0;
        let j = Flow::jacobian(&mut m, v, 0.0, &DVector::zeros(8)).unwrap();
        let a = w.state_matrix(v).unwrap();
        let a = DMatrix::from_column_slice(4, 4, a.as_slice());
        let (ej, ea) = (hunting_pair(&j), hunting_pair(&a));
        (ej - ea).norm() / ea.norm()
    };
    let (d1, d5) = (diff(0.05), diff(0.01));
    assert!(d1 > 1e-5 && d1 < 1e-2, "{d1:e}");
    let ratio = d1 / d5;
    assert!((15.0..40.0).contains(&ratio), "{d1:e} {d5:e} ratio {ratio}");
}

/// The growth or decay rate of a 0.1 mm disturbance along the hunting mode, from the
/// simulated nonlinear equations (projected on the mode by the left eigenvector),
/// against the real part of the Jacobian's eigenvalue, to 1 %.
fn growth_rate_check<const N: usize, M: Flow + Copy>(
    m: M,
    rhs: impl Fn(&M, f64, f64, &SVector<f64, N>) -> Result<SVector<f64, N>, kane::core::Error>,
    v: f64,
    amplitude: usize,
) -> (f64, f64) {
    let mut mm = m;
    let j = mm.jacobian(v, 0.0, &DVector::zeros(N)).unwrap();
    let lam = hunting_pair(&j);
    let right = mode_shape(&j, lam).unwrap();
    let left = mode_shape(&j.transpose(), lam).unwrap();
    let scale = 1e-4 / right[amplitude].norm();
    let x0 = SVector::<f64, N>::from_fn(|i, _| (right[i] * scale).re);
    let modal = |x: &SVector<f64, N>| {
        let mut z = Complex::new(0.0, 0.0);
        for i in 0..N {
            z += left[i] * x[i];
        }
        z.norm()
    };
    let t1 = 6.0;
    let opts = OdeOptions {
        rtol: 1e-10,
        atol: 1e-14,
        ..OdeOptions::default()
    };
    let out = integrate(
        |t, x: &SVector<f64, N>| rhs(&m, v, t, x),
        0.0,
        x0,
        t1,
        &opts,
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap();
    // Only the components the dynamics depend on: the forward position grows.
    let keep = |x: &SVector<f64, N>| {
        let mut y = *x;
        for i in 0..N {
            if j.column(i).iter().all(|c| *c == 0.0) {
                y[i] = 0.0;
            }
        }
        y
    };
    let rate = (modal(&keep(&out.x)) / modal(&keep(&x0))).ln() / t1;
    (rate, lam.re)
}

#[test]
fn small_disturbances_grow_at_the_eigenvalue_rate_wheelset() {
    let w = Wheelset::paper();
    let mut m = w;
    let spec = {
        let j = Flow::jacobian(&mut m, 46.0, 0.0, &DVector::zeros(8)).unwrap();
        kane::core::analysis::periodic::OrbitSpec::from_equilibrium(&j, DVector::zeros(8), 7)
            .unwrap()
    };
    let hopf = kane::core::analysis::periodic::hopf_point(&mut m, &spec, 1.0, 300.0, 64).unwrap();
    for f in [0.8, 0.97, 1.1] {
        let v = f * hopf.p;
        let (measured, eig) = growth_rate_check::<8, _>(w, |m, v, t, x| m.rhs(v, t, x), v, 1);
        assert!(
            (measured - eig).abs() <= 0.01 * eig.abs(),
            "{v}: {measured} vs {eig}"
        );
    }
}

#[test]
fn small_disturbances_grow_at_the_eigenvalue_rate_bogie() {
    let b = Bogie::paper();
    let n = Bogie::NONLINEAR_STATE_NAMES.len();
    assert_eq!(n, 20);
    let lead_y = Bogie::NONLINEAR_STATE_NAMES
        .iter()
        .position(|s| *s == "lead_y")
        .unwrap();
    for v in [20.0, 25.5, 28.0] {
        let (measured, eig) = growth_rate_check::<20, _>(b, |m, v, t, x| m.rhs(v, t, x), v, lead_y);
        assert!(
            (measured - eig).abs() <= 0.01 * eig.abs(),
            "{v}: {measured} vs {eig}"
        );
    }
}

/// A periodic orbit: residual, trivial multiplier, and its period against the mean
/// period of a long simulation started on it (upward zero crossings of the lateral
/// velocity over 20 periods).
fn orbit_checks<const N: usize, M: Flow + Copy>(
    m: M,
    h: &Hunting,
    rhs: impl Fn(&M, f64, f64, &SVector<f64, N>) -> Result<SVector<f64, N>, kane::core::Error>,
    amplitude: usize,
    section: usize,
    clearance: f64,
    speed: f64,
) {
    let c = cycle_at(&m, h, amplitude, clearance, speed).unwrap();
    let o = &c.orbit;
    // The corrector's contract: the residual relative to the orbit's largest periodic
    // component below its tolerance, or, where Newton stagnates at the integration's
    // noise, below a thousand times it (a change of the start speed by one ulp moves
    // that point: 4e-9 absolute instead of below 1e-9 on the wheelset).
    let peak = h
        .spec
        .periodic
        .iter()
        .map(|&i| o.peak[i])
        .fold(0.0, f64::max);
    let tolerance = OrbitOptions::default().tolerance;
    assert!(
        o.residual < 1e3 * tolerance * peak,
        "residual {} against peak {peak}",
        o.residual
    );
    assert!(
        o.trivial_multiplier_error < 1e-6,
        "{}",
        o.trivial_multiplier_error
    );
    assert!(o.stable);
    let x0 = SVector::<f64, N>::from_column_slice(o.x0.as_slice());
    let mut crossings: Vec<f64> = Vec::new();
    let opts = OdeOptions {
        rtol: 1e-10,
        atol: 1e-13,
        ..OdeOptions::default()
    };
    integrate(
        |t, x: &SVector<f64, N>| rhs(&m, speed, t, x),
        0.0,
        x0,
        20.5 * o.period,
        &opts,
        |_, x| [x[section]],
        |ob| {
            if let Observation::Event(e) = ob
                && e.rising
            {
                crossings.push(e.t);
            }
            Control::Continue
        },
    )
    .unwrap();
    let k = crossings.len();
    assert!(k >= 19, "{k} crossings");
    let mean = (crossings[k - 1] - crossings[0]) / (k - 1) as f64;
    assert!(
        (mean - o.period).abs() < 1e-6 * o.period,
        "{mean} vs {}",
        o.period
    );
}

fn wheelset_hunting() -> (Wheelset, Hunting) {
    let w = Wheelset::paper();
    let h = hunting(&w, &wheelset_setup(&w, 55.0), &branch_options()).unwrap();
    (w, h)
}

/// The wheelset's Hopf point is subcritical: the orbits born there are unstable,
/// turn at a fold below it, and are stable above the fold; the nonlinear critical
/// speed (the fold) by continuation and by the stepwise simulation agree to 1 %.
#[test]
fn wheelset_hunting_by_continuation_and_by_simulation() {
    let (w, h) = wheelset_hunting();
    assert_eq!(h.kind(), HopfType::Subcritical);
    assert_eq!(h.folds().len(), 1, "{:?}", h.folds());
    let fold = h.nonlinear_critical().unwrap();
    assert!((fold - h.folds()[0]).abs() < 1e-9);
    assert!(fold < h.hopf.p);
    // Orbits well away from the Hopf point: the residual, multipliers and period.
    orbit_checks::<8, _>(
        w,
        &h,
        |m, v, t, x| m.rhs(v, t, x),
        1,
        7,
        w.delta_f,
        1.1 * h.linear_critical,
    );
    // The stepwise simulation from the stable orbit 2 % above the fold.
    let start = cycle_at(&w, &h, 1, w.delta_f, 1.02 * fold).unwrap();
    let m = w;
    let (sim, trace) = stepwise_critical::<8, _>(
        |v, t, x| m.rhs(v, t, x),
        &h.spec,
        &start.orbit,
        1,
        0.004 * fold,
        600.0,
        0.9 * fold,
    )
    .unwrap();
    println!("wheelset stepwise {trace:?}");
    assert!(trace.len() > 3);
    assert!(
        (sim - fold).abs() < 0.01 * fold,
        "simulation {sim} vs continuation {fold}"
    );
}

/// With no saturation and no flange the equations are linear up to the geometric
/// terms: no hunting orbit away from the Hopf speed, and above it the simulated
/// disturbance grows without bound (the integration stops with a typed error or
/// the amplitude passes a metre), never settling on a cycle.
#[test]
fn without_saturation_and_flange_there_is_no_limit_cycle() {
    let w = Wheelset {
        mu: 1e12,
        k_f: 0.0,
        ..Wheelset::paper()
    };
    let mut m = w;
    let spec = {
        let j = Flow::jacobian(&mut m, 46.0, 0.0, &DVector::zeros(8)).unwrap();
        kane::core::analysis::periodic::OrbitSpec::from_equilibrium(&j, DVector::zeros(8), 7)
            .unwrap()
    };
    let hopf = kane::core::analysis::periodic::hopf_point(&mut m, &spec, 1.0, 300.0, 64).unwrap();
    for f in [0.95, 1.05] {
        let mut g = DVector::zeros(8);
        g[1] = 5e-3;
        let r = orbit(
            &mut m,
            &spec,
            f * hopf.p,
            &g,
            0.45,
            &OrbitOptions::default(),
        );
        assert!(
            r.is_err(),
            "an orbit at {} m/s: {:?}",
            f * hopf.p,
            r.map(|o| o.peak[1])
        );
    }
    let x0 = SVector::<f64, 8>::from_fn(|i, _| if i == 1 { 1e-4 } else { 0.0 });
    let v = 1.1 * hopf.p;
    let mut peak = 0.0_f64;
    let r = integrate(
        |t, x: &SVector<f64, 8>| w.rhs(v, t, x),
        0.0,
        x0,
        200.0,
        &OdeOptions::default(),
        |_, x| [x[1].abs() - 1.0],
        |ob| match ob {
            Observation::Event(_) => Control::Stop,
            Observation::Step(d) => {
                peak = peak.max(d.at(d.t1())[1].abs());
                Control::Continue
            }
        },
    );
    // An error (the state left the model's domain) is growth without bound too.
    if let Ok(o) = r {
        assert!(o.stopped_at.is_some(), "settled at {peak}");
    }
}

#[test]
fn bogie_hunting_by_continuation_and_by_simulation() {
    let b = Bogie::paper();
    let h = hunting(&b, &bogie_setup(&b, 30.0), &branch_options()).unwrap();
    let names = Bogie::NONLINEAR_STATE_NAMES;
    let lead_y = names.iter().position(|s| *s == "lead_y").unwrap();
    let lead_u5 = names.iter().position(|s| *s == "lead_u5").unwrap();
    let fold = h.nonlinear_critical().unwrap();
    orbit_checks::<20, _>(
        b,
        &h,
        |m, v, t, x| m.rhs(v, t, x),
        lead_y,
        lead_u5,
        b.delta_f,
        1.1 * h.linear_critical,
    );
    let start = cycle_at(&b, &h, lead_y, b.delta_f, 1.02 * fold).unwrap();
    let m = b;
    let (sim, trace) = stepwise_critical::<20, _>(
        |v, t, x| m.rhs(v, t, x),
        &h.spec,
        &start.orbit,
        lead_y,
        0.004 * fold,
        600.0,
        0.9 * fold,
    )
    .unwrap();
    println!("bogie stepwise {trace:?}");
    println!(
        "bogie: Hopf {} ({:?}), folds {:?}, nonlinear critical {fold}, stepwise {sim}",
        h.hopf.p,
        h.kind(),
        h.folds()
    );
    assert!(
        (sim - fold).abs() < 0.01 * fold,
        "simulation {sim} vs continuation {fold}"
    );
}

#[test]
fn the_rosenbrock_integrator_follows_the_bogie_as_dormand_prince_does() {
    // The bogie above its critical speed, from a lateral disturbance of 3 mm, over 4 s:
    // the disturbance grows onto the hunting orbit, through the flange kinks. The
    // linearly implicit ROS34PW2 with the exact Jacobian against Dormand-Prince 5(4).
    use kane::core::analysis::ode::integrate_rosenbrock;
    let b = Bogie::paper();
    let names = Bogie::NONLINEAR_STATE_NAMES;
    let y = names.iter().position(|n| *n == "lead_y").unwrap();
    let mut x0 = SVector::<f64, 20>::zeros();
    x0[y] = 3e-3;
    let v = 28.5;
    let opts = OdeOptions {
        rtol: 1e-9,
        atol: 1e-12,
        ..OdeOptions::default()
    };
    let dp = integrate(
        |t, s: &SVector<f64, 20>| b.rhs(v, t, s),
        0.0,
        x0,
        4.0,
        &opts,
        |_, _| [],
        |_| Control::Continue,
    )
    .unwrap();
    let ros = integrate_rosenbrock(
        |t, s: &SVector<f64, 20>| b.rhs(v, t, s),
        |t, s: &SVector<f64, 20>| b.jacobian(v, t, s),
        0.0,
        x0,
        4.0,
        true,
        &opts,
        |_, _| true,
    )
    .unwrap();
    let scale = dp.x[y].abs().max(1e-3);
    println!(
        "lead_y at 4 s: DP5 {:.6e} ({} steps), ROS34PW2 {:.6e} ({} steps, {} rejected)",
        dp.x[y], dp.steps, ros.x[y], ros.steps, ros.rejected
    );
    assert!(
        (dp.x[y] - ros.x[y]).abs() < 1e-4 * scale,
        "{} vs {}",
        dp.x[y],
        ros.x[y]
    );
}
