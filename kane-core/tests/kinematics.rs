//! Frames and vectors against the paper's kinematics (Tu 2020, eqs. (1)-(9)) and
//! textbook identities.

use kane_core::mechanics::{Axis, Frames, Vector};
use kane_core::{Context, Error, Id, Role, Symbol};

#[path = "../examples/support/contact.rs"]
mod contact;

struct Wheelset {
    cx: Context,
    frames: Frames,
    psi: Symbol,
    phi: Symbol,
    spin: Symbol,
}

/// N; A = N rotated by psi about n3; B = A rotated by phi about a1; D = B rotated by
/// the spin angle about b2 (section 2.1-2.2).
fn wheelset() -> Wheelset {
    let mut cx = Context::new();
    let psi = cx.symbol("psi", Role::Coordinate).unwrap();
    let phi = cx.symbol("phi", Role::Coordinate).unwrap();
    let spin = cx.symbol("spin", Role::Coordinate).unwrap();
    let mut frames = Frames::new(&mut cx, "N");
    let n = frames.newtonian();
    let (p, f, s) = (cx.sym(psi), cx.sym(phi), cx.sym(spin));
    let a = frames.rotate(&mut cx, "A", n, Axis::Z, p).unwrap();
    let b = frames.rotate(&mut cx, "B", a, Axis::X, f).unwrap();
    frames.rotate(&mut cx, "D", b, Axis::Y, s).unwrap();
    Wheelset {
        cx,
        frames,
        psi,
        phi,
        spin,
    }
}

fn value(cx: &Context, e: Id, at: &[(Symbol, f64)]) -> f64 {
    cx.eval(e, &|s| at.iter().find(|v| v.0 == s).map(|v| v.1))
        .unwrap()
}

#[test]
fn newtonian_unit_vectors_in_b_are_eqs_1_to_3() {
    let Wheelset {
        mut cx,
        frames,
        psi,
        phi,
        ..
    } = wheelset();
    let (n, b) = (frames.newtonian(), frames.lookup("B").unwrap());
    let at = [(psi, 0.37), (phi, -0.21)];
    let (cp, sp, cf, sf) = (
        0.37f64.cos(),
        0.37f64.sin(),
        (-0.21f64).cos(),
        (-0.21f64).sin(),
    );
    // Printed (1)-(3): n1 = c_psi b1 - s_psi c_phi b2 + s_psi s_phi b3, ...
    let printed = [
        [cp, -sp * cf, sp * sf],
        [sp, cp * cf, -cp * sf],
        [0.0, sf, cf],
    ];
    for (i, axis) in [Axis::X, Axis::Y, Axis::Z].into_iter().enumerate() {
        let u = frames.unit(&cx, n, axis);
        let c = u.express_in(&mut cx, &frames, b).unwrap();
        for j in 0..3 {
            let v = value(&cx, c[j], &at);
            assert!(
                (v - printed[i][j]).abs() < 1e-14,
                "n{} . b{}: {v}",
                i + 1,
                j + 1
            );
        }
    }
    let n1 = frames.unit(&cx, n, Axis::X);
    let c = n1.express_in(&mut cx, &frames, b).unwrap();
    assert_eq!(cx.to_text(c[1]), "-cos(phi)*sin(psi)");
}

#[test]
fn angular_velocity_composes_and_gives_eqs_7_to_9() {
    let Wheelset {
        mut cx,
        frames,
        psi,
        phi,
        spin,
    } = wheelset();
    let (n, b, d) = (
        frames.newtonian(),
        frames.lookup("B").unwrap(),
        frames.lookup("D").unwrap(),
    );
    let w = frames.angular_velocity(&mut cx, d, n, &|_| None).unwrap();
    let c = w.express_in(&mut cx, &frames, b).unwrap();
    // Eq. (5): w = u1 b1 + u2 b2 + u3 b3. Solve for the angle rates (eqs. (7)-(9)).
    let u: Vec<Id> = ["u1", "u2", "u3"]
        .iter()
        .map(|s| {
            let s = cx.symbol(s, Role::Speed).unwrap();
            cx.sym(s)
        })
        .collect();
    let eqs: Vec<Id> = (0..3).map(|i| cx.sub(c[i], u[i])).collect();
    let rates: Vec<Symbol> = [psi, phi, spin]
        .iter()
        .map(|s| cx.derivative_symbol(*s).unwrap())
        .collect();
    let sol = cx.solve_affine(&eqs, &rates).unwrap();
    let u_syms: Vec<Symbol> = ["u1", "u2", "u3"]
        .iter()
        .map(|s| cx.lookup(s).unwrap())
        .collect();
    let at = [
        (phi, 0.3),
        (psi, 0.1),
        (u_syms[0], 0.7),
        (u_syms[1], -1.1),
        (u_syms[2], 0.4),
    ];
    let (f, u1, u2, u3) = (0.3f64, 0.7, -1.1, 0.4);
    let printed = [u3 / f.cos(), u1, u2 - f.tan() * u3]; // (7), (8), (9)
    for k in 0..3 {
        let v = value(&cx, sol[k], &at);
        assert!(
            (v - printed[k]).abs() < 1e-13,
            "rate {k}: {v} vs {}",
            printed[k]
        );
    }
}

#[test]
fn transport_theorem_on_a_rotating_arm() {
    // r = L b1 with B = N rotated by theta about n3: d/dt in N is L theta' b2.
    let mut cx = Context::new();
    let th = cx.symbol("theta", Role::Coordinate).unwrap();
    let l = cx.parameter("L").unwrap();
    let mut frames = Frames::new(&mut cx, "N");
    let n = frames.newtonian();
    let t = cx.sym(th);
    let b = frames.rotate(&mut cx, "B", n, Axis::Z, t).unwrap();
    let z = cx.zero();
    let r = Vector::new(b, [l, z, z]);
    let v = r.dt(&mut cx, &frames, n, &|_| None).unwrap();
    let c = v.express_in(&mut cx, &frames, b).unwrap();
    assert_eq!(
        [cx.to_text(c[0]), cx.to_text(c[1]), cx.to_text(c[2])],
        ["0", "L*theta'", "0"]
    );
    // Its derivative in B itself is zero.
    let vb = r.dt(&mut cx, &frames, b, &|_| None).unwrap();
    assert!(vb.is_zero());
}

#[test]
fn cross_dot_and_round_trip() {
    let Wheelset {
        mut cx,
        frames,
        psi,
        phi,
        spin,
    } = wheelset();
    let (n, d) = (frames.newtonian(), frames.lookup("D").unwrap());
    let n1 = frames.unit(&cx, n, Axis::X);
    let n2 = frames.unit(&cx, n, Axis::Y);
    let n3 = frames.unit(&cx, n, Axis::Z);
    // n1 x n2 = n3, worked in D's components.
    let n1d = n1.in_frame(&mut cx, &frames, d).unwrap();
    let x = n1d.cross(&mut cx, &frames, &n2).unwrap();
    let diff = x.sub(&mut cx, &n3);
    let c = diff.express_in(&mut cx, &frames, d).unwrap();
    let at = [(psi, 0.3), (phi, -0.4), (spin, 1.9)];
    for k in c {
        assert!(value(&cx, k, &at).abs() < 1e-14);
    }
    let dot = n1d.dot(&mut cx, &frames, &n2).unwrap();
    assert!(value(&cx, dot, &at).abs() < 1e-15);
    let mag = n1d.magnitude(&mut cx, &frames).unwrap();
    assert!((value(&cx, mag, &at) - 1.0).abs() < 1e-14);
}

#[test]
fn bad_frames_are_typed_errors() {
    let Wheelset {
        mut cx, mut frames, ..
    } = wheelset();
    let n = frames.newtonian();
    let one = cx.one();
    assert_eq!(
        frames.rotate(&mut cx, "A", n, Axis::X, one).unwrap_err(),
        Error::DuplicateName { name: "A".into() }
    );
    assert!(matches!(
        frames.lookup("Q"),
        Err(Error::UnknownFrame { .. })
    ));
    let mut other_cx = Context::new();
    let mut small = Frames::new(&mut other_cx, "N");
    // The Newtonian frame of another tree is not a parent here.
    let a = small.rotate(&mut other_cx, "A", n, Axis::Z, one);
    assert!(matches!(a, Err(Error::UnknownFrame { .. })), "{a:?}");
    let n_small = small.newtonian();
    assert!(
        small
            .rotate(&mut other_cx, "A", n_small, Axis::Z, one)
            .is_ok()
    );
    let d = frames.lookup("D").unwrap();
    let v = frames.unit(&cx, d, Axis::X);
    assert!(matches!(
        v.express_in(&mut other_cx, &small, n_small),
        Err(Error::UnknownFrame { .. })
    ));
}

/// Eqs. (31)-(34): the angular velocity (5) with the constraints (15) and (26)
/// substituted, split into partial angular velocities for u3, u5 and a remainder.
/// u1 comes from solving the contact conditions (24)-(25) (built by the shared
/// `examples/support/contact.rs`) with the engine; the
/// result is compared with the printed Delta, Delta_1 of eqs. (28)-(29).
#[test]
fn partial_angular_velocities_are_eqs_32_to_34() {
    let Wheelset {
        mut cx,
        frames,
        psi,
        phi,
        ..
    } = wheelset();
    let b = frames.lookup("B").unwrap();
    let c = contact::contact_conditions(&mut cx).unwrap();
    let (y, lambda) = (c.y, c.lambda);
    let u2 = cx.symbol("u2", Role::Speed).unwrap();
    let u3 = cx.symbol("u3", Role::Speed).unwrap();
    let (v, r0) = (cx.parameter("V").unwrap(), cx.parameter("r0").unwrap());
    let fe = cx.sym(phi);
    let [u1e, u2e, u3e] = [c.u1, u2, u3].map(|s| cx.sym(s));
    let sol = cx.solve_affine(&[c.eq24, c.eq25], &[c.u1, c.u6]).unwrap();
    // (15): u2 = tan(phi) u3 + V/r0.
    let tf = cx.tan(fe);
    let t = cx.mul(tf, u3e);
    let vr = cx.div(v, r0).unwrap();
    let u2_sol = cx.add(t, vr);
    // (5): w_D/N = u1 b1 + u2 b2 + u3 b3, constraints substituted.
    let omega = Vector::new(b, [u1e, u2e, u3e]);
    let omega = omega
        .subs(&mut cx, &[(u1e, sol[0]), (u2e, u2_sol)])
        .unwrap();
    let (parts, rest) = omega.partials(&mut cx, &[u3, c.u5]).unwrap();
    let comps = |cx: &mut Context, v: &Vector| v.express_in(cx, &frames, b).unwrap();
    let (w1, w2, wt) = (
        comps(&mut cx, &parts[0]),
        comps(&mut cx, &parts[1]),
        comps(&mut cx, &rest),
    );
    let at = [
        (psi, 0.02),
        (phi, 0.003),
        (y, 0.004),
        (lambda, 0.05),
        (cx.lookup("a").unwrap(), 0.7176),
        (cx.lookup("r0").unwrap(), 0.533),
        (cx.lookup("V").unwrap(), 40.0),
    ];
    let (ps, f, yy, l, aa, rz, vv) = (0.02f64, 0.003f64, 0.004f64, 0.05f64, 0.7176, 0.533, 40.0);
    // Printed (28)-(29) with the section 2.5 geometry.
    let (rlv, rrv) = (rz + yy * l.tan(), rz - yy * l.tan());
    let delta = (aa * l.cos() - rlv * l.sin()) * (l - f).cos()
        + (aa * l.cos() - rrv * l.sin()) * (l + f).cos();
    let delta1 = (2.0 * l).sin();
    let printed = [
        [0.0, f.tan(), 1.0],                             // (32)
        [delta1 * ps.cos() / delta, 0.0, 0.0],           // (33)
        [-delta1 / delta * vv * ps.sin(), vv / rz, 0.0], // (34)
    ];
    for (k, got) in [w1, w2, wt].iter().enumerate() {
        for i in 0..3 {
            let g = value(&cx, got[i], &at);
            assert!(
                (g - printed[k][i]).abs() < 1e-12 * (1.0 + printed[k][i].abs()),
                "eq. ({}) component b{}: {g} vs printed {}",
                32 + k,
                i + 1,
                printed[k][i]
            );
        }
    }
}
