//! Bad models give typed errors that name what is wrong, never panics.

use kane_core::mechanics::{Axis, Model, Route, Vector};
use kane_core::{Context, Error, Orders};

/// A particle on a rod from the origin: angle q about n3, speed u = q'.
fn pendulum(cx: &mut Context) -> (Model, kane_core::mechanics::Point) {
    let mut m = Model::new(cx, "N");
    let q = m.coordinate(cx, "q").unwrap();
    let u = m.speed(cx, "u").unwrap();
    let ui = cx.sym(u);
    m.rate(q, ui).unwrap();
    let n = m.newtonian();
    let qi = cx.sym(q);
    let a = m.rotate(cx, "A", n, Axis::Z, qi).unwrap();
    let l = cx.parameter("l").unwrap();
    let z = cx.zero();
    let o = m.origin();
    let p = m.point("P", o, Vector::new(a, [l, z, z])).unwrap();
    let mass = cx.parameter("m").unwrap();
    m.particle("bob", p, mass).unwrap();
    m.small(Orders::new().group("states", 1, &[q, u]));
    (m, p)
}

#[test]
fn velocity_constraint_not_linear_in_the_speeds_names_the_term() {
    let mut cx = Context::new();
    let (mut m, _) = pendulum(&mut cx);
    let w = m.speed(&mut cx, "w").unwrap();
    let (ui, wi) = (cx.sym(m.speeds()[0]), cx.sym(w));
    let sq = cx.mul(wi, wi);
    let c = cx.sub(sq, ui);
    m.velocity_constraint("bad", c).unwrap();
    m.dependent(&cx, &[w]).unwrap();
    let err = m.derive(&mut cx).err().expect("an error");
    assert!(matches!(err, Error::NotLinear { .. }), "{err:?}");
    assert!(err.to_string().contains("w^2"), "{err}");
}

#[test]
fn singular_dependent_speed_system_names_the_speeds() {
    let mut cx = Context::new();
    let (mut m, _) = pendulum(&mut cx);
    let w = m.speed(&mut cx, "w").unwrap();
    let v = m.speed(&mut cx, "v").unwrap();
    let (wi, vi) = (cx.sym(w), cx.sym(v));
    // w + v = 0 twice: no unique solution for w and v.
    let c = cx.add(wi, vi);
    let two = cx.int(2);
    let c2 = cx.mul(two, c);
    m.velocity_constraint("first", c).unwrap();
    m.velocity_constraint("second", c2).unwrap();
    m.dependent(&cx, &[w, v]).unwrap();
    let err = m.derive(&mut cx).err().expect("an error");
    match &err {
        Error::SingularSystem { unknowns, .. } => assert_eq!(unknowns, &["v"]),
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains('v'), "{err}");
}

#[test]
fn force_at_a_point_without_velocity_is_an_error() {
    let mut cx = Context::new();
    let (mut m, _) = pendulum(&mut cx);
    let marker = m.marker("X").unwrap();
    let n = m.newtonian();
    let one = cx.one();
    let z = cx.zero();
    m.force(marker, Vector::new(n, [one, z, z])).unwrap();
    let d = m.derive(&mut cx).unwrap();
    let err = d.equations(&mut cx).expect_err("an error");
    assert_eq!(err, Error::NoVelocity { point: "X".into() });
    assert!(err.to_string().contains("declare its velocity"), "{err}");
}

#[test]
fn vector_in_a_frame_of_another_model_is_an_error() {
    let mut cx = Context::new();
    let (mut m, p) = pendulum(&mut cx);
    let other = Model::new(&mut cx, "M");
    let f = other.newtonian();
    let one = cx.one();
    let z = cx.zero();
    let err = m.force(p, Vector::new(f, [one, z, z])).unwrap_err();
    assert!(matches!(err, Error::UnknownFrame { .. }), "{err:?}");
    assert!(err.to_string().contains("another frame tree"), "{err}");
}

#[test]
fn operating_point_that_is_not_an_equilibrium_reports_the_residual() {
    let mut cx = Context::new();
    let (mut m, p) = pendulum(&mut cx);
    // A constant push along n2 moves the equilibrium away from q = 0.
    let n = m.newtonian();
    let push = cx.parameter("P").unwrap();
    let z = cx.zero();
    m.force(p, Vector::new(n, [z, push, z])).unwrap();
    let d = m.derive(&mut cx).unwrap();
    for route in [Route::Kinematic, Route::Truncation] {
        let err = d.linearize(&mut cx, route).expect_err("an error");
        match &err {
            Error::NotEquilibrium { equation, residual } => {
                assert_eq!(equation, "u");
                assert_eq!(residual, "P*l");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn coordinate_without_a_rate_is_an_error() {
    let mut cx = Context::new();
    let (mut m, _) = pendulum(&mut cx);
    m.coordinate(&mut cx, "lonely").unwrap();
    let err = m.derive(&mut cx).err().expect("an error");
    assert_eq!(
        err,
        Error::UndeterminedRates {
            coordinates: vec!["lonely".into()]
        }
    );
}

#[test]
fn contradictory_declared_velocity_is_an_error() {
    let mut cx = Context::new();
    let mut m = Model::new(&mut cx, "N");
    let x = m.coordinate(&mut cx, "x").unwrap();
    let u = m.speed(&mut cx, "u").unwrap();
    let w = m.speed(&mut cx, "w").unwrap();
    let n = m.newtonian();
    let (xi, ui, wi) = (cx.sym(x), cx.sym(u), cx.sym(w));
    let z = cx.zero();
    let o = m.origin();
    let p = m.point("P", o, Vector::new(n, [xi, z, z])).unwrap();
    // x' = u along n1, but also a velocity w along n2, where P cannot move.
    m.velocity_is(p, Vector::new(n, [ui, wi, z])).unwrap();
    let err = m.derive(&mut cx).err().expect("an error");
    assert!(
        matches!(err, Error::InconsistentKinematics { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("velocity of P"), "{err}");
}

#[test]
fn constraint_count_must_match_dependent_speeds() {
    let mut cx = Context::new();
    let (mut m, _) = pendulum(&mut cx);
    let ui = cx.sym(m.speeds()[0]);
    m.velocity_constraint("c", ui).unwrap();
    let err = m.derive(&mut cx).err().expect("an error");
    assert!(matches!(err, Error::BadModel { .. }), "{err:?}");
    assert!(
        err.to_string()
            .contains("one dependent speed per constraint"),
        "{err}"
    );
}

#[test]
fn linearising_without_small_quantities_is_an_error() {
    let mut cx = Context::new();
    let (mut m, _) = pendulum(&mut cx);
    m.small(Orders::new());
    let d = m.derive(&mut cx).unwrap();
    let err = d
        .linearize(&mut cx, Route::Truncation)
        .expect_err("an error");
    assert!(err.to_string().contains("no small quantities"), "{err}");
}
