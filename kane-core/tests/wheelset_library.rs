//! The Tu (2020) wheelset through the library API (kane-core alone, no macro): both
//! linearisation routes, both contact models, and the generated equations against the
//! printed (86)-(87), term by term.

use kane_core::analysis::{CriticalSpeedOptions, Direction, critical_speed, critical_speed_routh};
use kane_core::mechanics::{Derivation, Integrability, Linear, Route, StateMatrix};
use kane_core::{Context, Id, Symbol};

use kane_core::reference::wheelset;
use wheelset::{Contact, paper_parameters, wheelset};

fn names(cx: &Context, s: &[Symbol]) -> Vec<String> {
    s.iter().map(|x| cx.name(*x).to_string()).collect()
}

fn linear_pair(cx: &mut Context, d: &Derivation<'_>) -> (Linear, Linear) {
    let a = d.linearize(cx, Route::Kinematic).unwrap();
    let b = d.linearize(cx, Route::Truncation).unwrap();
    for (x, y) in a.equations.iter().zip(&b.equations) {
        let e = cx.sub(*x, *y);
        let e = cx.expand(e).unwrap();
        assert!(cx.is_zero(e), "routes differ by {}", cx.to_text(e));
    }
    (a, b)
}

/// Right-hand sides of `M u' = rhs` (the printed form of (86)-(87)).
fn rhs(cx: &mut Context, lin: &Linear) -> Vec<Id> {
    let accels: Vec<Id> = lin
        .speeds
        .iter()
        .map(|u| {
            let d = cx.derivative_symbol(*u).unwrap();
            cx.sym(d)
        })
        .collect();
    lin.equations
        .iter()
        .zip(&lin.mass)
        .map(|(&e, row)| {
            let mut parts = vec![e];
            for (&m, &a) in row.iter().zip(&accels) {
                parts.push(cx.mul(m, a));
            }
            cx.sum(parts)
        })
        .collect()
}

/// Printed eq. (86) and (87): I1 u3' = ..., m u5' = ... (transcriptions).
const PRINTED_86: &str = "-(2/V*(f22 + a^2*f33) + c_psi)*u3 \
    + (2*f12/V*(1 + lambda/a*r0) - lambda*I2/(a*r0)*V)*u5 - (2*f12 + k_psi)*psi \
    - 2*lambda*a/r0*f33*y";
const PRINTED_87: &str = "-(2*f12/V*(1 + lambda/a*r0) - lambda*I2/(a*r0)*V)*u3 \
    - (2*f11/V*(1 + lambda/a*r0) + 2*c_y)*u5 + 2*f11*(1 + lambda/a*r0)*psi - 2*k_y*y \
    - W_A*phi";

fn differences(cx: &mut Context, lin: &Linear) -> Vec<String> {
    let got = rhs(cx, lin);
    let printed = [cx.parse(PRINTED_86).unwrap(), cx.parse(PRINTED_87).unwrap()];
    got.iter()
        .zip(printed)
        .map(|(&g, p)| {
            let d = cx.sub(g, p);
            let d = cx.expand(d).unwrap();
            cx.to_text(d)
        })
        .collect()
}

#[test]
fn tangency_contact_derives_eq_40_and_integrates_roll() {
    let mut cx = Context::new();
    let w = wheelset(&mut cx, Contact::Tangency);
    let d = w.model.derive(&mut cx).unwrap();
    assert_eq!(names(&cx, &d.independent), ["u3", "u5"]);
    let (lin, _) = linear_pair(&mut cx, &d);
    let dep: Vec<String> = lin
        .dependent
        .iter()
        .map(|(u, e)| format!("{} = {}", cx.name(*u), cx.to_text(*e)))
        .collect();
    // Eq. (40) with (13): u1 = lambda u5 / a, u2 = V/r0, u4 = V; u6 = phi u5 is second order.
    assert_eq!(dep, ["u1 = lambda*u5/a", "u2 = V/r0", "u4 = V", "u6 = 0"]);
    let forms = lin.forms(&mut cx).unwrap();
    assert_eq!(names(&cx, &forms.coordinates), ["psi", "y"]);
    let integrated: Vec<String> = forms
        .integrated
        .iter()
        .map(|(q, e)| format!("{} = {}", cx.name(*q), cx.to_text(*e)))
        .collect();
    assert_eq!(integrated, ["phi = lambda*y/a"], "eq. (89)");
}

#[test]
fn literal_contact_keeps_the_v_psi_term_of_eq_26() {
    let mut cx = Context::new();
    let w = wheelset(&mut cx, Contact::Literal);
    let d = w.model.derive(&mut cx).unwrap();
    let (lin, _) = linear_pair(&mut cx, &d);
    let u1 = cx.to_text(lin.dependent[0].1);
    assert_eq!(u1, "lambda*u5/a - V*lambda*psi/a");
    let forms = lin.forms(&mut cx).unwrap();
    // Roll is not integrable: it stays a state with its own first-order equation.
    assert_eq!(names(&cx, &forms.coordinates), ["psi", "y", "phi"]);
    assert!(forms.integrated.is_empty());
    assert!(forms.second_order.is_none());
}

#[test]
fn constraints_are_classified() {
    let mut cx = Context::new();
    let w = wheelset(&mut cx, Contact::Tangency);
    let d = w.model.derive(&mut cx).unwrap();
    let kinds: Vec<(String, Integrability)> = d
        .constraints
        .iter()
        .map(|c| (c.name.clone(), c.integrability))
        .collect();
    // (13) and (15) integrate to x = V t and spin = V t / r0 (the paper calls (15)
    // nonholonomic); the contact conditions (22)-(23) fail the Frobenius test.
    assert_eq!(
        kinds,
        [
            ("(13) u4 = V".to_string(), Integrability::Integrable),
            ("(15) spin' = V/r0".to_string(), Integrability::Integrable),
            ("(22) v_P . l3 = 0".to_string(), Integrability::Nonholonomic),
            ("(23) v_Q . r3 = 0".to_string(), Integrability::Nonholonomic),
        ]
    );
}

/// The generated equations differ from the printed (86)-(87) in exactly these terms
/// (generated minus printed, right-hand sides of `I1 u3' = ...` and `m u5' = ...`).
#[test]
fn generated_minus_printed_86_87_is_pinned() {
    let mut cx = Context::new();
    let w = wheelset(&mut cx, Contact::Tangency);
    let d = w.model.derive(&mut cx).unwrap();
    let (lin, _) = linear_pair(&mut cx, &d);
    assert_eq!(
        differences(&mut cx, &lin),
        [
            // Yaw gravitational stiffness: the centre drops by a*lambda*psi^2/2 when a
            // coned wheelset yaws on knife-edge rails, so W_A works through u6.
            "W_A*a*lambda*psi",
            // Lateral creep damping: (76) with (64)-(65) gives -2 f11 (1 + lambda r0/a)^2
            // u5/V, whose first-order part has 2 lambda r0/a; the print has one factor.
            "-2*f11*lambda*r0*u5/(V*a)",
        ]
    );
}

#[test]
fn critical_speeds_generated_and_printed() {
    let params = paper_parameters();
    let mut cx = Context::new();
    let w = wheelset(&mut cx, Contact::Tangency);
    let d = w.model.derive(&mut cx).unwrap();
    let lin = d.linearize(&mut cx, Route::Truncation).unwrap();
    let forms = lin.forms(&mut cx).unwrap();
    let sm = StateMatrix::new(&mut cx, &forms).unwrap();
    let at = |v: f64| {
        let cx = &cx;
        let params = &params;
        sm.at(&move |s: Symbol| {
            let n = cx.name(s);
            if n == "V" {
                return Some(v);
            }
            params.iter().find(|p| p.0 == n).map(|p| p.1)
        })
    };
    let opts = CriticalSpeedOptions::default();
    let gen_eig = critical_speed(at, 10.0, 150.0, &opts).unwrap();
    let gen_routh = critical_speed_routh(at, 10.0, 150.0, &opts).unwrap();
    // The printed matrices of eq. (93), transcribed, as M x'' + C x' + K x = 0 in
    // (psi, y).
    let printed = |v: f64| {
        let get = |n: &str| params.iter().find(|p| p.0 == n).unwrap().1;
        let (a, r0, l, m, i1, i2) = (
            get("a"),
            get("r0"),
            get("lambda"),
            get("m"),
            get("I1"),
            get("I2"),
        );
        let (f11, f12, f22, f33) = (get("f11"), get("f12"), get("f22"), get("f33"));
        let (ky, cy, kpsi, cpsi, wa) = (
            get("k_y"),
            get("c_y"),
            get("k_psi"),
            get("c_psi"),
            get("W_A"),
        );
        let g = 1.0 + l / a * r0;
        let csp = -(2.0 * f12 / v * g - l * v / (a * r0) * i2);
        let mm = nalgebra::Matrix2::new(i1, 0.0, 0.0, m);
        let cc = nalgebra::Matrix2::new(
            2.0 / v * (f22 + a * a * f33) + cpsi,
            csp,
            -csp,
            2.0 * f11 / v * g + 2.0 * cy,
        );
        let kk = nalgebra::Matrix2::new(
            2.0 * f12 + kpsi,
            2.0 * l * a / r0 * f33,
            -2.0 * f11 * g,
            2.0 * ky + l / a * wa,
        );
        let mi = mm.try_inverse().unwrap();
        let mut s = nalgebra::DMatrix::zeros(4, 4);
        s[(0, 2)] = 1.0;
        s[(1, 3)] = 1.0;
        let mk = -(mi * kk);
        let mc = -(mi * cc);
        for i in 0..2 {
            for j in 0..2 {
                s[(2 + i, j)] = mk[(i, j)];
                s[(2 + i, 2 + j)] = mc[(i, j)];
            }
        }
        Ok(s)
    };
    let pr_eig = critical_speed(printed, 10.0, 150.0, &opts).unwrap();
    let pr_routh = critical_speed_routh(printed, 10.0, 150.0, &opts).unwrap();
    let kmh = |v: f64| v * 3.6;
    eprintln!(
        "critical speed: generated {:.2} km/h ({:.3} Hz), printed (93) {:.2} km/h (paper: 164.5)",
        kmh(gen_eig.speed),
        gen_eig.frequency_hz,
        kmh(pr_eig.speed)
    );
    for (a, b) in [(&gen_eig, &gen_routh), (&pr_eig, &pr_routh)] {
        assert_eq!(a.direction, Direction::BecomesUnstable);
        assert!(
            (a.speed - b.speed).abs() < 1e-7 * a.speed,
            "{} vs {}",
            a.speed,
            b.speed
        );
        assert!((a.frequency_hz - b.frequency_hz).abs() < 1e-6);
    }
    // The printed matrices reproduce the paper's Routh result.
    assert!(
        (kmh(pr_eig.speed) - 164.5).abs() < 0.1,
        "{}",
        kmh(pr_eig.speed)
    );
}

/// Truncated components in frame `B` of a vector, as text.
fn in_b(cx: &mut Context, w: &wheelset::Wheelset, v: &kane_core::mechanics::Vector) -> Vec<String> {
    let frames = w.model.frames();
    let b = frames.lookup("B").unwrap();
    let c = v.express_in(cx, frames, b).unwrap();
    let orders = w.model_orders(cx);
    c.iter()
        .map(|&e| {
            let t = cx.truncate(e, &orders).unwrap();
            cx.to_text(t)
        })
        .collect()
}

/// Eqs. (41), (42), (49), (50): the partial angular velocities, the partial velocity of
/// G for u5, the angular acceleration of D and the acceleration of G, to first order.
#[test]
fn partial_velocities_and_accelerations_are_eqs_41_42_49_50() {
    let mut cx = Context::new();
    let w = wheelset(&mut cx, Contact::Tangency);
    let d = w.model.derive(&mut cx).unwrap();
    let dframe = w.model.frames().lookup("D").unwrap();
    let g = w.model.lookup_point("G").unwrap();
    let (pw, _) = d.partial_angular_velocities(&mut cx, dframe).unwrap();
    assert_eq!(in_b(&mut cx, &w, &pw[0]), ["0", "phi", "1"], "(41) w_1");
    assert_eq!(
        in_b(&mut cx, &w, &pw[1]),
        ["lambda/a", "0", "0"],
        "(41) w_2"
    );
    let (pv, _) = d.partial_velocities(&mut cx, g).unwrap();
    // (36) prints v_1 = 0. With the contact point where the rail is tangent to the
    // yawed cone, yawing lowers the centre (by a*lambda*psi^2/2), so the partial
    // velocity for the yaw rate has the vertical part -a*lambda*psi: the source of the
    // yaw gravitational stiffness (erratum 1 in the README).
    assert_eq!(
        in_b(&mut cx, &w, &pv[0]),
        ["0", "0", "-a*lambda*psi"],
        "(36)"
    );
    assert_eq!(in_b(&mut cx, &w, &pv[1]), ["psi", "1", "0"], "(42)");
    let alpha = d.angular_acceleration(&mut cx, dframe).unwrap();
    assert_eq!(
        in_b(&mut cx, &w, &alpha),
        ["-V*u3/r0 + lambda*u5'/a", "0", "u3' + V*lambda*u5/(a*r0)"],
        "(49)"
    );
    let acc = d.acceleration(&mut cx, g).unwrap();
    assert_eq!(in_b(&mut cx, &w, &acc), ["0", "u5'", "0"], "(50)");
}

/// Normal contact forces by auxiliary speeds (Kane's method for non-contributing
/// forces): at the operating point both wheels carry
/// `N = (W_A - 2 f12 sin(lambda)^2 / r0) / (2 cos(lambda))` along their contact normals
/// (vertical balance with the spin-creep forces `-+f12 xi_sp` of (54), (59), whose
/// spin creepages are `-+sin(lambda)/r0` there).
#[test]
fn normal_contact_forces_at_the_operating_point() {
    let mut cx = Context::new();
    let mut w = wheelset(&mut cx, Contact::Tangency);
    wheelset::normal_forces(&mut cx, &mut w);
    let d = w.model.derive(&mut cx).unwrap();
    let eqs = d.auxiliary_equations(&mut cx).unwrap();
    let unknowns = [cx.lookup("N_L").unwrap(), cx.lookup("N_R").unwrap()];
    let mut split = Vec::new();
    for &e in &eqs {
        split.push(cx.linear_coefficients(e, &unknowns).unwrap());
    }
    let params = paper_parameters();
    let v = 30.0;
    // Operating point: every coordinate, speed, rate and time at zero, V given.
    let at = |s: Symbol| {
        let n = cx.name(s);
        if n == "V" {
            return Some(v);
        }
        Some(params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1))
    };
    let mut a = [[0.0; 2]; 2];
    let mut b = [0.0; 2];
    for (i, (coeffs, rest)) in split.iter().enumerate() {
        for j in 0..2 {
            a[i][j] = cx.eval(coeffs[j], &at).unwrap();
        }
        b[i] = -cx.eval(*rest, &at).unwrap();
    }
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let n_l = (b[0] * a[1][1] - a[0][1] * b[1]) / det;
    let n_r = (a[0][0] * b[1] - b[0] * a[1][0]) / det;
    let get = |n: &str| params.iter().find(|p| p.0 == n).unwrap().1;
    let (wa, f12, r0, lam) = (get("W_A"), get("f12"), get("r0"), get("lambda"));
    let expected = (wa - 2.0 * f12 * lam.sin().powi(2) / r0) / (2.0 * lam.cos());
    assert!(
        (n_l - expected).abs() < 1e-9 * expected,
        "N_L = {n_l}, expected {expected}"
    );
    assert!(
        (n_r - expected).abs() < 1e-9 * expected,
        "N_R = {n_r}, expected {expected}"
    );
}

/// The gravitational stiffnesses of (102)-(103) from the normal contact forces, by
/// auxiliary speeds (Newton-Euler's view, a route independent of the Kane
/// equations' stiffness): at a static state the normal forces are solved from the
/// auxiliary equations (with the accelerations from Kane's equations), and their
/// lateral resultant `F_g` and yaw moment `M_g` about G are differentiated
/// numerically. The paper has `F_g = -(lambda/a) W_A y` and `M_g = 0`; with the
/// contact point where the rail is tangent to the yawed cone, `M_g = a lambda W_A psi`
/// to first order: the moment that the generated `K[psi][psi]` carries as
/// `-a lambda W_A` (erratum 1).
#[test]
fn gravitational_stiffnesses_from_the_normal_forces() {
    let mut cx = Context::new();
    let mut w = wheelset(&mut cx, Contact::Tangency);
    let (fl_v, fr_v) = wheelset::normal_forces(&mut cx, &mut w);
    let (g, p, q) = (
        w.model.lookup_point("G").unwrap(),
        w.model.lookup_point("P").unwrap(),
        w.model.lookup_point("Q").unwrap(),
    );
    let d = w.model.derive(&mut cx).unwrap();
    let aux = d.auxiliary_equations(&mut cx).unwrap();
    let eqs = d.equations(&mut cx).unwrap();
    // The resultant normal force and its moment about G, in N.
    let frames = w.model.frames();
    let n = frames.newtonian();
    let resultant = fl_v.add(&mut cx, &fr_v);
    let fg = resultant.express_in(&mut cx, frames, n).unwrap()[1];
    let rp = w.model.position(&mut cx, p).unwrap();
    let rq = w.model.position(&mut cx, q).unwrap();
    let rg = w.model.position(&mut cx, g).unwrap();
    let rpg = rp.sub(&mut cx, &rg);
    let rqg = rq.sub(&mut cx, &rg);
    let ml = rpg.cross(&mut cx, frames, &fl_v).unwrap();
    let mr = rqg.cross(&mut cx, frames, &fr_v).unwrap();
    let mg_v = ml.add(&mut cx, &mr);
    let mg = mg_v.express_in(&mut cx, frames, n).unwrap()[2];
    let unknowns = [cx.lookup("N_L").unwrap(), cx.lookup("N_R").unwrap()];
    let accels: Vec<Symbol> = d
        .independent
        .iter()
        .map(|u| cx.derivative_symbol(*u).unwrap())
        .collect();
    let mut aux_split = Vec::new();
    for &e in &aux {
        aux_split.push(cx.linear_coefficients(e, &unknowns).unwrap());
    }
    let params = paper_parameters();
    let get = |s: &str| params.iter().find(|p| p.0 == s).unwrap().1;
    let (wa, a, lam) = (get("W_A"), get("a"), get("lambda"));
    // (F_g, M_g) at a static state (psi, y), roll phi = lambda y / a, speeds zero,
    // for a conicity `lam`.
    let at_state = |cx: &Context, lam: f64, psi: f64, y: f64| -> (f64, f64) {
        let base = |s: Symbol, acc: &[f64]| -> Option<f64> {
            let n = cx.name(s);
            if let Some(i) = accels.iter().position(|x| *x == s) {
                return Some(acc[i]);
            }
            Some(match n {
                "V" => 30.0,
                "lambda" => lam,
                "psi" => psi,
                "y" => y,
                "phi" => lam * y / a,
                _ => params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1),
            })
        };
        let zero = [0.0, 0.0];
        let mm: Vec<f64> = eqs
            .mass
            .iter()
            .flatten()
            .map(|&e| cx.eval(e, &|s| base(s, &zero)).unwrap())
            .collect();
        let ff: Vec<f64> = eqs
            .forcing
            .iter()
            .map(|&e| cx.eval(e, &|s| base(s, &zero)).unwrap())
            .collect();
        let det = mm[0] * mm[3] - mm[1] * mm[2];
        let acc = [
            (ff[0] * mm[3] - mm[1] * ff[1]) / det,
            (mm[0] * ff[1] - ff[0] * mm[2]) / det,
        ];
        let mut am = [[0.0; 2]; 2];
        let mut b = [0.0; 2];
        for (i, (coeffs, rest)) in aux_split.iter().enumerate() {
            for j in 0..2 {
                am[i][j] = cx.eval(coeffs[j], &|s| base(s, &acc)).unwrap();
            }
            b[i] = -cx.eval(*rest, &|s| base(s, &acc)).unwrap();
        }
        let det = am[0][0] * am[1][1] - am[0][1] * am[1][0];
        let n_l = (b[0] * am[1][1] - am[0][1] * b[1]) / det;
        let n_r = (am[0][0] * b[1] - b[0] * am[1][0]) / det;
        let with_n = |s: Symbol| match cx.name(s) {
            "N_L" => Some(n_l),
            "N_R" => Some(n_r),
            _ => base(s, &acc),
        };
        (cx.eval(fg, &with_n).unwrap(), cx.eval(mg, &with_n).unwrap())
    };
    let h = 1e-6;
    let slopes = |lam: f64| {
        let (fg_p, _) = at_state(&cx, lam, 0.0, h);
        let (fg_m, _) = at_state(&cx, lam, 0.0, -h);
        let (_, mg_p) = at_state(&cx, lam, h, 0.0);
        let (_, mg_m) = at_state(&cx, lam, -h, 0.0);
        ((fg_p - fg_m) / (2.0 * h), (mg_p - mg_m) / (2.0 * h))
    };
    // Ratios to the first-order laws F_g = -(lambda/a) W_A y, M_g = a lambda W_A psi.
    let ratio = |lam: f64| {
        let (kf, km) = slopes(lam);
        (kf / (-lam / a * wa), km / (a * lam * wa))
    };
    let (f_paper, m_paper) = ratio(lam);
    let (f_small, m_small) = ratio(lam / 25.0);
    eprintln!(
        "at lambda = {lam}: F_g / (-(lambda/a) W_A y) = {f_paper:.4}, M_g / (a lambda W_A psi) = {m_paper:.4}"
    );
    eprintln!("at lambda = {}: {f_small:.5}, {m_small:.5}", lam / 25.0);
    // Exact to first order in lambda: the ratios tend to 1 as lambda -> 0 (at the
    // paper's lambda the higher-order creep terms, f11 lambda^2, are visible).
    assert!((f_small - 1.0).abs() < 0.01, "{f_small}");
    assert!((m_small - 1.0).abs() < 0.01, "{m_small}");
    assert!((f_small - 1.0).abs() < (f_paper - 1.0).abs());
}
