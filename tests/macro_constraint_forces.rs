//! `constraint_force` on closed forms: the rod tension of a simple pendulum
//! `T = m g cos(q) + m l u^2` and its derivative in the state, the pivot force of a
//! double pendulum at rest (the weight of both bobs), and two forces along one
//! direction, which the auxiliary equations cannot separate (a typed error).

kane::model! {
    /// A simple pendulum whose rod tension is asked for.
    model TautPendulum {
        parameters { m: "kg", l: "m", g: "m/s^2" }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        // The rod pulls the bob towards the pivot, along A.y.
        constraint_force T: along A.y at P;
        small { states: 1 [q, u] }
        emit { jacobian }
    }
}

kane::model! {
    /// Two bobs on rods; the first rod's tension (the pivot's pull on the system).
    model TautDoublePendulum {
        parameters { m, l, g }
        coordinates { q1, q2 }
        speeds { u1, u2 }
        rate(q1) = u1;
        rate(q2) = u2;
        frame A = N.rotate(z, q1);
        frame B = N.rotate(z, q2);
        point P = O - l*A.y;
        point Q = P - l*B.y;
        particle p { point: P, mass: m }
        particle s { point: Q, mass: m }
        force(P) = -m*g*N.y;
        force(Q) = -m*g*N.y;
        constraint_force T1: along A.y at P;
        small { states: 1 [q1, u1, q2, u2] }
        emit { nonlinear }
    }
}

kane::model! {
    /// Two unknown forces along one line through one bob: not determined.
    model Overdetermined {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        constraint_force T: along A.y at P;
        constraint_force S: along 2*A.y at P;
        small { states: 1 [q, u] }
        emit { nonlinear }
    }
}

#[test]
fn the_rod_tension_is_the_closed_form() {
    let p = TautPendulum {
        m: 2.5,
        l: 0.8,
        g: 9.81,
    };
    assert_eq!(TautPendulum::CONSTRAINT_FORCE_NAMES, ["T"]);
    for (q, u) in [(0.0, 0.0), (0.3, -1.2), (2.0, 0.7), (-1.1, 3.0)] {
        let x = kane::SVector::<f64, 2>::new(q, u);
        let t = p.constraint_forces(0.0, 0.0, &x).unwrap()[0];
        let expected = p.m * p.g * f64::cos(q) + p.m * p.l * u * u;
        assert!(
            (t - expected).abs() < 1e-12 * expected.abs().max(1.0),
            "{t} vs {expected}"
        );
        let (t2, j) = p.constraint_forces_jacobian(0.0, 0.0, &x).unwrap();
        assert!((t2[0] - t).abs() < 1e-12 * t.abs().max(1.0));
        let (dq, du) = (-p.m * p.g * f64::sin(q), 2.0 * p.m * p.l * u);
        assert!(
            (j[(0, 0)] - dq).abs() < 1e-12 * p.m * p.g,
            "{} vs {dq}",
            j[(0, 0)]
        );
        assert!(
            (j[(0, 1)] - du).abs() < 1e-12 * p.m * p.g,
            "{} vs {du}",
            j[(0, 1)]
        );
    }
    let eq: Vec<_> = kane::Equation::all_of(
        &TautPendulum::EQUATIONS,
        kane::EquationKind::ConstraintForce,
    )
    .collect();
    assert_eq!(eq.len(), 1);
    assert_eq!(eq[0].of, "T");
}

#[test]
fn the_pivot_carries_both_bobs_at_rest() {
    let p = TautDoublePendulum {
        m: 1.5,
        l: 0.6,
        g: 9.81,
    };
    let x = kane::SVector::<f64, 4>::zeros();
    let t = p.constraint_forces(0.0, 0.0, &x).unwrap()[0];
    assert!((t - 2.0 * p.m * p.g).abs() < 1e-12 * t, "{t}");
}

#[test]
fn forces_along_one_line_are_a_typed_error() {
    let p = Overdetermined {
        m: 1.0,
        l: 1.0,
        g: 9.81,
    };
    let x = kane::SVector::<f64, 2>::new(0.2, 0.1);
    match p.constraint_forces(0.0, 0.0, &x) {
        Err(kane::core::Error::SingularConstraintForces { state, .. }) => {
            assert_eq!(state[0].0, "q");
        }
        other => panic!("expected SingularConstraintForces, got {other:?}"),
    }
}
