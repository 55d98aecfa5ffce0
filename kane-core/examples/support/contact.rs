//! The wheelset's wheel/rail contact conditions, Tu (2020) eqs. (24)-(25), with the
//! section 2.5 geometry: contact angles delta_L = delta_R = lambda, contact-point
//! offsets Delta_L = Delta_R = 0, rolling radii r_L,R = r0 +- y tan(lambda) (eq. 21).
//! Shared by the `tour` example and the kinematics tests (included with `#[path]`).

use kane_core::{Context, Id, Result, Role, Symbol};

/// The symbols the conditions mention and the two conditions (each `= 0`).
// Each includer reads a different subset of the fields.
#[allow(dead_code)]
pub struct Contact {
    /// Yaw, roll and lateral displacement.
    pub psi: Symbol,
    /// Roll angle.
    pub phi: Symbol,
    /// Lateral displacement.
    pub y: Symbol,
    /// Roll rate, lateral and vertical speeds.
    pub u1: Symbol,
    /// Lateral speed.
    pub u5: Symbol,
    /// Vertical speed.
    pub u6: Symbol,
    /// Conicity.
    pub lambda: Symbol,
    /// Eq. (24): `[a cos(dL) - rL sin(dL)] u1 + cos(dL + phi) u6 - sin(dL + phi) w`.
    pub eq24: Id,
    /// Eq. (25): `-[a cos(dR) - rR sin(dR)] u1 + cos(dR - phi) u6 + sin(dR - phi) w`.
    pub eq25: Id,
}

/// Declare the symbols (reusing existing declarations of the same role) and build
/// eqs. (24)-(25), with `w = u5 cos(psi) - V sin(psi)`.
pub fn contact_conditions(cx: &mut Context) -> Result<Contact> {
    let psi = cx.symbol("psi", Role::Coordinate)?;
    let phi = cx.symbol("phi", Role::Coordinate)?;
    let y = cx.symbol("y", Role::Coordinate)?;
    let u1 = cx.symbol("u1", Role::Speed)?;
    let u5 = cx.symbol("u5", Role::Speed)?;
    let u6 = cx.symbol("u6", Role::Speed)?;
    let lambda = cx.symbol("lambda", Role::Parameter)?;
    let (a, r0, v) = (cx.parameter("a")?, cx.parameter("r0")?, cx.parameter("V")?);
    let [psi_e, phi_e, y_e, l] = [psi, phi, y, lambda].map(|s| cx.sym(s));
    let [u1_e, u5_e, u6_e] = [u1, u5, u6].map(|s| cx.sym(s));
    let tl = cx.tan(l);
    let ytl = cx.mul(y_e, tl);
    let r_l = cx.add(r0, ytl);
    let r_r = cx.sub(r0, ytl);
    let t1 = {
        let c = cx.cos(psi_e);
        cx.mul(u5_e, c)
    };
    let t2 = {
        let s = cx.sin(psi_e);
        cx.mul(v, s)
    };
    let w = cx.sub(t1, t2);
    let (cl, sl) = (cx.cos(l), cx.sin(l));
    let a_cl = cx.mul(a, cl);
    // a cos(delta) - r sin(delta), for each wheel.
    let lever = |cx: &mut Context, r: Id| {
        let q = cx.mul(r, sl);
        cx.sub(a_cl, q)
    };
    let (k_l, k_r) = (lever(cx, r_l), lever(cx, r_r));
    // sign * k * u1 + cos(angle) u6 + w_sign * sin(angle) w
    let condition = |cx: &mut Context, k: Id, sign: i64, angle: Id, w_sign: i64| {
        let ku = cx.mul(k, u1_e);
        let c = cx.cos(angle);
        let cu = cx.mul(c, u6_e);
        let s = cx.sin(angle);
        let sw = cx.mul(s, w);
        let (ks, ws) = (
            kane_core::Rational::from_int(sign),
            kane_core::Rational::from_int(w_sign),
        );
        cx.linear_combination(
            &kane_core::Rational::zero(),
            &[(ku, ks), (cu, kane_core::Rational::one()), (sw, ws)],
        )
    };
    let lp = cx.add(l, phi_e);
    let lm = cx.sub(l, phi_e);
    let eq24 = condition(cx, k_l, 1, lp, -1);
    let eq25 = condition(cx, k_r, -1, lm, 1);
    Ok(Contact {
        psi,
        phi,
        y,
        u1,
        u5,
        u6,
        lambda,
        eq24,
        eq25,
    })
}
