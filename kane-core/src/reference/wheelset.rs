//! The railway wheelset of Tu (2020) declared through the kane-core library API
//! (sections 2-3 of the paper), with two contact models:
//!
//! - `Contact::Literal`: contact frames `l`, `r` fixed in `B` at the cone angles
//!   (Table 2), exactly as printed. Linearised, the constraints give
//!   `u1 = (lambda/a)(u5 - V psi)`, a nonholonomic roll rate.
//! - `Contact::Tangency`: the contact point sits where the knife-edge rail (a line
//!   along `n1`) is tangent to the coned tread. On a yawed cone that point lies round
//!   the wheel by the angle `theta` with `sin(theta_L) = -tan(delta_L) tan(psi)` and
//!   `sin(theta_R) = tan(delta_R) tan(psi)` (tangency of the rail direction to the
//!   cone surface at zero roll), so the contact frames are `B` turned about `b2` by
//!   `theta`, then about the new first axis by the cone angle. Linearised, the
//!   constraints give `u1 = (lambda/a) u5`, the paper's eq. (40), which integrates to
//!   `phi = lambda y / a`, eq. (89).
//!
//! Shared by the tests, the SymPy comparison and the check of the macro's wheelset.

use crate::mechanics::{Axis, Frame, Inertia, Model, Vector};
use crate::{Context, Id, Orders, Symbol};

/// How the wheel-rail contact points are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contact {
    /// Contact frames fixed in B (the paper's Table 2 taken literally).
    Literal,
    /// Contact point where the rail is tangent to the yawed cone.
    Tangency,
}

/// The declared wheelset and its symbols.
pub struct Wheelset {
    /// The model.
    pub model: Model,
    /// Coordinates x, y, z, psi, phi, spin.
    pub q: Vec<Symbol>,
    /// Speeds u1 ... u6.
    pub u: Vec<Symbol>,
}

impl Wheelset {
    /// The model's small groups with the speed derivatives joined to the states.
    pub fn model_orders(&self, cx: &mut Context) -> Orders {
        let lam = cx.lookup("lambda").unwrap();
        let mut states: Vec<Symbol> = vec![self.q[3], self.q[4], self.q[1], self.u[2], self.u[4]];
        for s in [self.u[2], self.u[4]] {
            states.push(cx.derivative_symbol(s).unwrap());
        }
        Orders::new()
            .group("states", 1, &states)
            .group("lambda", 1, &[lam])
    }
}

/// The section 5 parameters (Ahmadian and Yang 1998), with
/// `k_psi = 2 b^2 k_x`, `c_psi = 2 b^2 c_x` (eq. (70)) and `W_A = 38492.4 N`.
pub fn paper_parameters() -> Vec<(&'static str, f64)> {
    let (b, kx, cx) = (1.0, 8.67e4, 2.1e4);
    vec![
        ("a", 0.7176),
        ("r0", 0.533),
        ("lambda", 0.05),
        ("m", 1800.0),
        ("f11", 6.728e6),
        ("f22", 1000.0),
        ("f12", 1200.0),
        ("f33", 6.728e6),
        ("I1", 625.7),
        ("I2", 133.92),
        ("k_x", kx),
        ("c_x", cx),
        ("k_y", 8.67e4),
        ("c_y", 2.1e4),
        ("k_psi", 2.0 * b * b * kx),
        ("c_psi", 2.0 * b * b * cx),
        ("W_A", 38492.4),
    ]
}

fn p(cx: &mut Context, name: &str) -> Id {
    cx.parameter(name).unwrap()
}

/// One contact frame: `B` turned about `b2` by the tangency angle (or not), then about
/// the new first axis by `tilt` (`delta_L` for the left wheel, `-delta_R` for the right).
fn contact_frame(
    cx: &mut Context,
    model: &mut Model,
    name: &str,
    b: Frame,
    contact: Contact,
    sin_theta: Id,
    tilt: Id,
) -> (Frame, Frame) {
    let round = match contact {
        Contact::Literal => b,
        Contact::Tangency => {
            let one = cx.one();
            let s2 = cx.pow(sin_theta, 2).unwrap();
            let c2 = cx.sub(one, s2);
            let c = cx.sqrt(c2).unwrap();
            model
                .rotate_cs(cx, &format!("{name}0"), b, Axis::Y, c, sin_theta)
                .unwrap()
        }
    };
    let f = model.rotate(cx, name, round, Axis::X, tilt).unwrap();
    (round, f)
}

/// Declare the wheelset: frames N, A, B, D and contact frames l, r (Tables 1-2),
/// speeds by eqs. (5) and (10), constraints (13), (15), (22), (23), Kalker creep
/// forces and moments (51)-(60), suspension (68)-(70) with the longitudinal spring
/// and damper acting relative to a frame moving at V, axle load (71); independent
/// speeds u3, u5; small: the states (psi, phi, y, u3, u5) and the conicity lambda.
pub fn wheelset(cx: &mut Context, contact: Contact) -> Wheelset {
    let mut model = Model::new(cx, "N");
    let names = ["x", "y", "z", "psi", "phi", "spin"];
    let q: Vec<Symbol> = names
        .iter()
        .map(|n| model.coordinate(cx, n).unwrap())
        .collect();
    let u: Vec<Symbol> = (1..=6)
        .map(|k| model.speed(cx, &format!("u{k}")).unwrap())
        .collect();
    let t = model.time(cx).unwrap();
    let [x, y, z, psi, phi, spin] = [0, 1, 2, 3, 4, 5].map(|k| cx.sym(q[k]));
    let us: Vec<Id> = u.iter().map(|s| cx.sym(*s)).collect();
    let (a, r0, lambda, v) = (p(cx, "a"), p(cx, "r0"), p(cx, "lambda"), p(cx, "V"));
    let (m, i1, i2) = (p(cx, "m"), p(cx, "I1"), p(cx, "I2"));
    let (f11, f12, f22, f33) = (p(cx, "f11"), p(cx, "f12"), p(cx, "f22"), p(cx, "f33"));
    let (kx, cxp, ky, cy) = (p(cx, "k_x"), p(cx, "c_x"), p(cx, "k_y"), p(cx, "c_y"));
    let (kpsi, cpsi, wa) = (p(cx, "k_psi"), p(cx, "c_psi"), p(cx, "W_A"));
    let zero = cx.zero();

    // Frames (section 2.1) and speeds (section 2.2).
    let n = model.newtonian();
    let fa = model.rotate(cx, "A", n, Axis::Z, psi).unwrap();
    let fb = model.rotate(cx, "B", fa, Axis::X, phi).unwrap();
    let fd = model.rotate(cx, "D", fb, Axis::Y, spin).unwrap();
    model
        .angular_velocity_is(fd, Vector::new(fb, [us[0], us[1], us[2]]))
        .unwrap();
    let o = model.origin();
    let g = model.point("G", o, Vector::new(n, [x, y, z])).unwrap();
    model
        .velocity_is(g, Vector::new(n, [us[3], us[4], us[5]]))
        .unwrap();

    // Contact frames and points (Table 2, eqs. (18), (21)); Delta_L = Delta_R = 0.
    let (delta_l, delta_r) = (lambda, lambda);
    let tan_psi = cx.tan(psi);
    let tan_dl = cx.tan(delta_l);
    let tan_dr = cx.tan(delta_r);
    let s_l = cx.product([tan_dl, tan_psi]);
    let s_l = cx.neg(s_l);
    let s_r = cx.product([tan_dr, tan_psi]);
    let minus_dr = cx.neg(delta_r);
    let (round_l, fl) = contact_frame(cx, &mut model, "l", fb, contact, s_l, delta_l);
    let (round_r, fr) = contact_frame(cx, &mut model, "r", fb, contact, s_r, minus_dr);
    let ytl = cx.mul(y, tan_dl);
    let r_l = cx.add(r0, ytl);
    let ytr = cx.mul(y, tan_dr);
    let r_r = cx.sub(r0, ytr);
    let (mr_l, mr_r, ma) = (cx.neg(r_l), cx.neg(r_r), cx.neg(a));
    // r^{P/G} = a b2 - r_L (b3 turned round the wheel), likewise for Q.
    let lat_l = Vector::new(fb, [zero, a, zero]);
    let down_l = Vector::new(round_l, [zero, zero, mr_l]);
    let r_pg = lat_l.add(cx, &down_l);
    let lat_r = Vector::new(fb, [zero, ma, zero]);
    let down_r = Vector::new(round_r, [zero, zero, mr_r]);
    let r_qg = lat_r.add(cx, &down_r);
    let pp = model.point_on_frame("P", fd, g, r_pg).unwrap();
    let qq = model.point_on_frame("Q", fd, g, r_qg).unwrap();

    // Constraints (13), (15), (22), (23).
    let c13 = cx.sub(us[3], v);
    model.velocity_constraint(cx, "(13) u4 = V", c13).unwrap();
    let spin_rate = cx.derivative_symbol(q[5]).unwrap();
    let sr = cx.sym(spin_rate);
    let vr = cx.div(v, r0).unwrap();
    let c15 = cx.sub(sr, vr);
    model
        .velocity_constraint(cx, "(15) spin' = V/r0", c15)
        .unwrap();
    let frames_units = |model: &Model, cx: &Context, f: Frame| {
        [Axis::X, Axis::Y, Axis::Z].map(|ax| model.frames().unit(cx, f, ax))
    };
    let [l1, l2, l3] = frames_units(&model, cx, fl);
    let [r1, r2, r3] = frames_units(&model, cx, fr);
    let vp = model.velocity(cx, pp).unwrap();
    let vq = model.velocity(cx, qq).unwrap();
    let c22 = vp.dot(cx, model.frames(), &l3).unwrap();
    let c23 = vq.dot(cx, model.frames(), &r3).unwrap();
    model
        .velocity_constraint(cx, "(22) v_P . l3 = 0", c22)
        .unwrap();
    model
        .velocity_constraint(cx, "(23) v_Q . r3 = 0", c23)
        .unwrap();
    model.dependent(cx, &[u[0], u[1], u[3], u[5]]).unwrap();

    // Creepages (51)-(53), (56)-(58) and Kalker's linear creep forces (54)-(55), (59)-(60).
    let w = model.angular_velocity(cx, fd).unwrap();
    let creep = |cx: &mut Context, model: &mut Model, vc: &Vector, e: [&Vector; 3], at, frame| {
        let fr = model.frames();
        let d1 = vc.dot(cx, fr, e[0]).unwrap();
        let d2 = vc.dot(cx, fr, e[1]).unwrap();
        let d3 = w.dot(cx, fr, e[2]).unwrap();
        let [xi1, xi2, xisp] = [d1, d2, d3].map(|d| cx.div(d, v).unwrap());
        let t1 = cx.mul(f33, xi1);
        let long = cx.neg(t1);
        let t2 = cx.mul(f11, xi2);
        let t3 = cx.mul(f12, xisp);
        let lat = cx.add(t2, t3);
        let lat = cx.neg(lat);
        model
            .force(at, Vector::new(frame, [long, lat, zero]))
            .unwrap();
        let m1 = cx.mul(f12, xi2);
        let m2 = cx.mul(f22, xisp);
        let spin_m = cx.sub(m1, m2);
        model
            .torque(fd, Vector::new(frame, [zero, zero, spin_m]))
            .unwrap();
    };
    creep(cx, &mut model, &vp, [&l1, &l2, &l3], pp, fl);
    creep(cx, &mut model, &vq, [&r1, &r2, &r3], qq, fr);

    // Suspension (68)-(69), longitudinal parts relative to a frame moving at V.
    let ti = cx.sym(t);
    let vt = cx.mul(v, ti);
    let dx = cx.sub(x, vt);
    let du4 = cx.sub(us[3], v);
    let two = cx.int(2);
    let fx = cx.product([two, kx, dx]);
    let fxc = cx.product([two, cxp, du4]);
    let fx = cx.add(fx, fxc);
    let fx = cx.neg(fx);
    let fy = cx.product([two, ky, y]);
    let fyc = cx.product([two, cy, us[4]]);
    let fy = cx.add(fy, fyc);
    let fy = cx.neg(fy);
    // Axle load (71).
    let fz = cx.neg(wa);
    model.force(g, Vector::new(n, [fx, fy, fz])).unwrap();
    let mz = cx.mul(kpsi, psi);
    let mzc = cx.mul(cpsi, us[2]);
    let mz = cx.add(mz, mzc);
    let mz = cx.neg(mz);
    model.torque(fd, Vector::new(n, [zero, zero, mz])).unwrap();

    // The wheelset body: principal inertias I1, I2, I1 about b1, b2, b3.
    let inertia = Inertia::principal(cx, fb, i1, i2, i1);
    model.body(cx, "wheelset", fd, g, m, inertia).unwrap();

    let lam = cx.lookup("lambda").unwrap();
    model.small(
        Orders::new()
            .group("states", 1, &[q[3], q[4], q[1], u[2], u[4]])
            .group("lambda", 1, &[lam]),
    );
    Wheelset { model, q, u }
}

/// Auxiliary speeds of G along the contact normals `l3`, `r3` and the normal forces
/// `N_L l3` at P and `N_R r3` at Q as constraint forces, declared by hand through the
/// library API (the route independent of the macro's `constraint_force`); returns the
/// two forces. Panics on a wheelset that is not [`wheelset`]'s.
pub fn normal_forces(cx: &mut Context, w: &mut Wheelset) -> (Vector, Vector) {
    let m = &mut w.model;
    let (g, p, q) = (
        m.lookup_point("G").unwrap(),
        m.lookup_point("P").unwrap(),
        m.lookup_point("Q").unwrap(),
    );
    let (fl, fr) = (
        m.frames().lookup("l").unwrap(),
        m.frames().lookup("r").unwrap(),
    );
    let l3 = m.frames().unit(cx, fl, Axis::Z);
    let r3 = m.frames().unit(cx, fr, Axis::Z);
    m.auxiliary_speed(cx, "w_L", g, l3.clone()).unwrap();
    m.auxiliary_speed(cx, "w_R", g, r3.clone()).unwrap();
    let (nl, nr) = (cx.parameter("N_L").unwrap(), cx.parameter("N_R").unwrap());
    let fl_v = l3.scale(cx, nl);
    let fr_v = r3.scale(cx, nr);
    m.constraint_force(p, fl_v.clone()).unwrap();
    m.constraint_force(q, fr_v.clone()).unwrap();
    (fl_v, fr_v)
}
