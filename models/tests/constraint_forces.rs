//! The normal contact forces of the macro wheelset (`constraint_force N_L: along l.z
//! at P;` and `N_R` at Q) and the paper's (100)-(103) re-derived from them:
//!
//! - at the operating point, the closed form of the vertical balance;
//! - at a perturbed state, the library-API route (auxiliary speeds placed by hand at
//!   G along the normals, the reference wheelset's own Kane equations): the same
//!   forces to 1e-9;
//! - the generated derivative `constraint_forces_jacobian` against central
//!   differences of `constraint_forces`;
//! - (100)-(101) as printed, to leading order in the conicity: the generated
//!   derivative agrees with them once their suspension terms are those of (68) and
//!   (72), `2 k_y y + 2 c_y u5`; the printed `k_y y + c_y u5` does not (an erratum);
//! - (102) `F_g = -(lambda/a) W_A y` and the yaw moment `M_g = a lambda W_A psi` (not
//!   the `M_g = 0` of (103), erratum 1) from the generated forces and the contact
//!   geometry.

use kane::SVector;
use kane_core::reference::wheelset;
use kane_core::{Context, Symbol};
use models::Wheelset;

type State = SVector<f64, 8>;

/// Index of a nonlinear state entry.
fn ix(name: &str) -> usize {
    Wheelset::NONLINEAR_STATE_NAMES
        .iter()
        .position(|n| *n == name)
        .unwrap_or_else(|| panic!("no state `{name}`"))
}

/// A state with the given entries, the others zero.
fn state(entries: &[(&str, f64)]) -> State {
    let mut x = State::zeros();
    for (n, v) in entries {
        x[ix(n)] = *v;
    }
    x
}

/// Practically unsaturated creep: Kalker's linear law, as in the reference wheelset
/// and in the paper's (100)-(103). (With the saturation of `mu = 0.3` the derivative
/// of the normal forces in yaw and lateral speed changes at the same order as the
/// terms (100) keeps: the saturated law has the slope `-1/3` in `beta` at zero, and
/// the spin creep forces at the operating point are of the order of the conicity.)
fn linear_creep() -> Wheelset {
    Wheelset {
        mu: 1e12,
        ..Wheelset::paper()
    }
}

#[test]
fn normal_forces_at_the_operating_point() {
    let w = linear_creep();
    assert_eq!(Wheelset::CONSTRAINT_FORCE_NAMES, ["N_L", "N_R"]);
    let n = w.constraint_forces(30.0, 0.0, &State::zeros()).unwrap();
    // Vertical balance with the spin-creep forces -+f12 xi_sp, xi_sp = -+sin(lambda)/r0.
    let lam = w.lambda;
    let expected = (w.W_A - 2.0 * w.f12 * lam.sin().powi(2) / w.r0) / (2.0 * lam.cos());
    for (k, v) in n.iter().enumerate() {
        assert!(
            (v - expected).abs() < 1e-9 * expected,
            "{}: {v}, expected {expected}",
            Wheelset::CONSTRAINT_FORCE_NAMES[k]
        );
    }
}

/// The library route: the reference wheelset with auxiliary speeds of G along
/// `l3` and `r3` and the forces `N_L l3` at P, `N_R r3` at Q, declared by hand;
/// its auxiliary equations solved at `x` with the accelerations of its own Kane
/// equations.
fn library_forces(v: f64, x: &State) -> [f64; 2] {
    let mut cx = Context::new();
    let mut w = wheelset::wheelset(&mut cx, wheelset::Contact::Tangency);
    wheelset::normal_forces(&mut cx, &mut w);
    let d = w.model.derive(&mut cx).unwrap();
    let aux = d.auxiliary_equations(&mut cx).unwrap();
    let eqs = d.equations(&mut cx).unwrap();
    let accels: Vec<Symbol> = d
        .independent
        .iter()
        .map(|u| cx.derivative_symbol(*u).unwrap())
        .collect();
    let params = wheelset::paper_parameters();
    let base = |cx: &Context, s: Symbol, acc: &[f64]| -> Option<f64> {
        if let Some(i) = accels.iter().position(|a| *a == s) {
            return Some(acc[i]);
        }
        let n = cx.name(s);
        if n == "V" {
            return Some(v);
        }
        if let Some(i) = Wheelset::NONLINEAR_STATE_NAMES.iter().position(|x| *x == n) {
            return Some(x[i]);
        }
        Some(params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1))
    };
    let zero = [0.0, 0.0];
    let mm: Vec<f64> = eqs
        .mass
        .iter()
        .flatten()
        .map(|&e| cx.eval(e, &|s| base(&cx, s, &zero)).unwrap())
        .collect();
    let ff: Vec<f64> = eqs
        .forcing
        .iter()
        .map(|&e| cx.eval(e, &|s| base(&cx, s, &zero)).unwrap())
        .collect();
    let det = mm[0] * mm[3] - mm[1] * mm[2];
    let acc = [
        (ff[0] * mm[3] - mm[1] * ff[1]) / det,
        (mm[0] * ff[1] - ff[0] * mm[2]) / det,
    ];
    let unknowns = [cx.lookup("N_L").unwrap(), cx.lookup("N_R").unwrap()];
    let mut a = [[0.0; 2]; 2];
    let mut b = [0.0; 2];
    for (i, &e) in aux.iter().enumerate() {
        let (coeffs, rest) = cx.linear_coefficients(e, &unknowns).unwrap();
        for j in 0..2 {
            a[i][j] = cx.eval(coeffs[j], &|s| base(&cx, s, &acc)).unwrap();
        }
        b[i] = -cx.eval(rest, &|s| base(&cx, s, &acc)).unwrap();
    }
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    [
        (b[0] * a[1][1] - a[0][1] * b[1]) / det,
        (a[0][0] * b[1] - b[0] * a[1][0]) / det,
    ]
}

#[test]
fn the_macro_and_the_library_route_agree_away_from_the_operating_point() {
    let w = linear_creep();
    let v = 30.0;
    let x = state(&[
        ("y", 2.1e-3),
        ("psi", -1.3e-3),
        ("phi", 0.7e-4),
        ("u3", 0.011),
        ("u5", -0.023),
    ]);
    let generated = w.constraint_forces(v, 0.0, &x).unwrap();
    let library = library_forces(v, &x);
    for k in 0..2 {
        assert!(
            (generated[k] - library[k]).abs() < 1e-9 * library[k].abs(),
            "{}: macro {}, library {}",
            Wheelset::CONSTRAINT_FORCE_NAMES[k],
            generated[k],
            library[k]
        );
    }
    // Away from the operating point the two forces differ (the lateral creep force
    // is carried by their difference).
    assert!((generated[0] - generated[1]).abs() > 1e-3 * generated[0].abs());
}

#[test]
fn the_derivative_is_that_of_the_forces() {
    let w = Wheelset::paper();
    let v = 30.0;
    let x0 = state(&[("y", 1e-3), ("psi", 5e-4), ("u3", 2e-3), ("u5", -4e-3)]);
    let (n0, j) = w.constraint_forces_jacobian(v, 0.0, &x0).unwrap();
    let direct = w.constraint_forces(v, 0.0, &x0).unwrap();
    assert!((n0 - direct).amax() < 1e-9 * direct.amax());
    let mut worst = 0.0_f64;
    for c in 0..8 {
        let h = 1e-7;
        let (mut xp, mut xm) = (x0, x0);
        xp[c] += h;
        xm[c] -= h;
        let d = (w.constraint_forces(v, 0.0, &xp).unwrap()
            - w.constraint_forces(v, 0.0, &xm).unwrap())
            / (2.0 * h);
        for r in 0..2 {
            worst = worst.max((j[(r, c)] - d[r]).abs() / j.amax());
        }
    }
    assert!(worst < 1e-6, "relative difference {worst:e}");
}

/// The derivative of (100) and (101) in the state at the operating point, with the
/// accelerations' derivative `du5'/dx` from the generated Jacobian and the creepage
/// sums (64), (66); `k` multiplies `k_y y + c_y u5` (1 as printed, 2 as in (68)).
fn printed(w: &Wheelset, v: f64, k: f64) -> [[f64; 8]; 2] {
    let j = w.jacobian(v, 0.0, &State::zeros()).unwrap();
    let u5dot = ix("u5");
    let lam = w.lambda;
    let mut out = [[0.0; 8]; 2];
    for c in 0..8 {
        let name = Wheelset::NONLINEAR_STATE_NAMES[c];
        let is = |n: &str| if name == n { 1.0 } else { 0.0 };
        let creep_lat = 2.0 * ((1.0 + lam / w.a * w.r0) * is("u5") / v - is("psi"));
        let creep_spin = 2.0 / v * is("u3");
        let bracket = w.m * j[(u5dot, c)]
            + w.f11 * creep_lat
            + w.f12 * creep_spin
            + k * (w.k_y * is("y") + w.c_y * is("u5"))
            + w.W_A * is("phi");
        out[0][c] = -bracket / (2.0 * lam);
        out[1][c] = bracket / (2.0 * lam);
    }
    out
}

/// Largest difference between the generated derivative and `printed`, relative to
/// the largest printed entry.
fn against_printed(w: &Wheelset, v: f64, k: f64) -> f64 {
    let (_, j) = w
        .constraint_forces_jacobian(v, 0.0, &State::zeros())
        .unwrap();
    let p = printed(w, v, k);
    let scale = p.iter().flatten().fold(0.0_f64, |a, x| a.max(x.abs()));
    let mut worst = 0.0_f64;
    for r in 0..2 {
        for c in 0..8 {
            worst = worst.max((j[(r, c)] - p[r][c]).abs() / scale);
        }
    }
    worst
}

#[test]
fn equations_100_101_hold_to_leading_order_with_the_suspension_of_68() {
    let v = 30.0;
    let paper = linear_creep();
    let small = Wheelset {
        lambda: paper.lambda / 25.0,
        ..linear_creep()
    };
    let (corrected_paper, corrected_small) = (
        against_printed(&paper, v, 2.0),
        against_printed(&small, v, 2.0),
    );
    let (printed_paper, printed_small) = (
        against_printed(&paper, v, 1.0),
        against_printed(&small, v, 1.0),
    );
    eprintln!(
        "(100)-(101) against the generated dN/dx: with 2 k_y, 2 c_y {corrected_paper:.2e} \
         (lambda = {}), {corrected_small:.2e} (lambda = {}); as printed {printed_paper:.2e}, \
         {printed_small:.2e}",
        paper.lambda, small.lambda
    );
    // Leading order in the conicity: the difference shrinks with lambda.
    assert!(corrected_small < 0.01, "{corrected_small}");
    assert!(corrected_small < corrected_paper);
    // As printed, the suspension's lateral stiffness and damping are half what
    // (68) and (72) apply: not a slip of higher order.
    assert!(printed_small > 0.1, "{printed_small}");
    assert!(printed_paper > 0.1, "{printed_paper}");
}

/// A unit vector of a frame turned about an axis: `e1, e2, e3` of the frame turned
/// by `angle` about its axis `k` (0, 1, 2), given the old frame's unit vectors.
fn turn(e: [[f64; 3]; 3], k: usize, c: f64, s: f64) -> [[f64; 3]; 3] {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let mut out = e;
    for d in 0..3 {
        out[i][d] = c * e[i][d] + s * e[j][d];
        out[j][d] = -s * e[i][d] + c * e[j][d];
    }
    out
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The moment about G along `n3` of unit forces along the contact normals at P and
/// Q, at yaw `psi` (`y = phi = 0`), by the tangency geometry of `WheelsetOnRails`.
fn normal_arms(w: &Wheelset, psi: f64) -> [f64; 2] {
    let n = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let b = turn(n, 2, psi.cos(), psi.sin());
    let lam = w.lambda;
    let mut out = [0.0; 2];
    for (side, sign) in [(0, 1.0), (1, -1.0)] {
        let s = -sign * lam.tan() * psi.tan();
        let c_frame = turn(b, 1, (1.0 - s * s).sqrt(), s);
        let contact = turn(c_frame, 0, lam.cos(), sign * lam.sin());
        let mut r = [0.0; 3];
        for d in 0..3 {
            r[d] = sign * w.a * b[1][d] - w.r0 * c_frame[2][d];
        }
        out[side] = cross(r, contact[2])[2];
    }
    out
}

#[test]
fn gravitational_stiffnesses_102_103_from_the_generated_normal_forces() {
    let v = 30.0;
    let ratios = |w: &Wheelset| {
        let (n, j) = w
            .constraint_forces_jacobian(v, 0.0, &State::zeros())
            .unwrap();
        let lam = w.lambda;
        // F_g = -N_L sin(phi + lambda) - N_R sin(phi - lambda) at psi = 0, along the
        // static family phi = lambda y / a.
        let along = |r: usize| j[(r, ix("y"))] + j[(r, ix("phi"))] * lam / w.a;
        let dfg = -lam.sin() * (along(0) - along(1)) - (n[0] + n[1]) * lam.cos() * lam / w.a;
        // M_g: only the arms change with psi at first order (zero at psi = 0).
        let h = 1e-6;
        let (p, m) = (normal_arms(w, h), normal_arms(w, -h));
        let dmg = (n[0] * (p[0] - m[0]) + n[1] * (p[1] - m[1])) / (2.0 * h);
        (
            dfg / (-lam / w.a * w.W_A),
            dmg / (w.a * lam * w.W_A),
            normal_arms(w, 0.0),
        )
    };
    let paper = Wheelset::paper();
    let small = Wheelset {
        lambda: paper.lambda / 25.0,
        ..Wheelset::paper()
    };
    let (f_paper, m_paper, arms) = ratios(&paper);
    let (f_small, m_small, _) = ratios(&small);
    eprintln!(
        "F_g / (-(lambda/a) W_A y) = {f_paper:.4}, M_g / (a lambda W_A psi) = {m_paper:.4} at \
         lambda = {}; {f_small:.5}, {m_small:.5} at lambda = {}",
        paper.lambda, small.lambda
    );
    assert!(arms[0].abs() < 1e-15 && arms[1].abs() < 1e-15, "{arms:?}");
    assert!((f_small - 1.0).abs() < 0.01, "{f_small}");
    assert!((m_small - 1.0).abs() < 0.01, "{m_small}");
    // First order in lambda: at the paper's lambda the higher-order creep terms
    // (f11 lambda^2) show.
    assert!((f_small - 1.0).abs() < (f_paper - 1.0).abs());
    assert!((m_small - 1.0).abs() < (m_paper - 1.0).abs());
    // (103) prints M_g = 0; the generated normal forces carry a lambda W_A psi.
    assert!(m_paper > 0.9, "{m_paper}");
}
