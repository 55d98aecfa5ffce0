//! Non-smooth force laws, a user's own Rust function (`extern fn`) and
//! `nonlinear_only(..)` through the macro: the nonlinear `rhs` against the law written
//! out by hand, the linear state matrix against the linearisation on the active
//! branch, and the generated exact Jacobian against finite differences of `rhs`.

use kane::SVector;

/// The user's creep-like saturation law and its derivative, in Rust.
pub mod law {
    /// `x / sqrt(1 + x^2)`: slope one at zero, saturating at one.
    pub fn soft(x: f64) -> f64 {
        x / (1.0 + x * x).sqrt()
    }

    /// Its derivative, `(1 + x^2)^(-3/2)`.
    pub fn soft_dx(x: f64) -> f64 {
        (1.0 + x * x).powf(-1.5)
    }
}

kane::model! {
    /// A cart on a saturating spring (a law written in Rust; the engine cannot know its
    /// value at rest, so the law is written through the origin as
    /// `soft(q/s0) - soft(0)`) and a damper, with a stop
    /// behind a clearance (a dead band), quadratic drag (kept out of the linear
    /// equations: `abs` has a kink at rest) and a tanh friction law.
    pub model SoftCart {
        parameters {
            /// Mass.
            m: "kg",
            /// Spring stiffness at small stretch.
            k: "N/m",
            /// Stretch at which the spring saturates.
            s0: "m",
            /// Damping.
            c: "N s/m",
            /// Stiffness of the stop.
            kf: "N/m",
            /// Clearance to the stop.
            delta: "m",
            /// Drag coefficient.
            cd: "kg/m",
            /// Friction force and its regularising speed.
            mu_f: "N",
            v0: "m/s",
        }
        coordinates { q }
        speeds { u }
        extern fn soft(x: f64) -> f64 = crate::law::soft where d(x) = crate::law::soft_dx;
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        force(P) = -(k*s0*(soft(q/s0) - soft(0)) + c*u + kf*deadzone(q, delta)
            + nonlinear_only(cd*abs(u)*u) + mu_f*tanh(u/v0))*N.x;
        small { states: 1 [q, u] }
        emit { state_matrix, nonlinear, jacobian }
    }
}

fn cart() -> SoftCart {
    SoftCart {
        m: 2.0,
        k: 50.0,
        s0: 0.1,
        c: 0.8,
        kf: 4000.0,
        delta: 0.02,
        cd: 3.0,
        mu_f: 0.5,
        v0: 0.05,
    }
}

/// The law written out by hand.
fn by_hand(p: &SoftCart, q: f64, u: f64) -> f64 {
    let dz = if q > p.delta {
        q - p.delta
    } else if q < -p.delta {
        q + p.delta
    } else {
        0.0
    };
    -(p.k * p.s0 * (law::soft(q / p.s0) - law::soft(0.0))
        + p.c * u
        + p.kf * dz
        + p.cd * u.abs() * u
        + p.mu_f * (u / p.v0).tanh())
        / p.m
}

#[test]
fn rhs_keeps_every_function_as_written() {
    let p = cart();
    for (q, u) in [
        (0.0, 0.0),
        (0.01, -0.3),
        (0.05, 0.2),
        (-0.07, 0.9),
        (0.3, -2.0),
    ] {
        let dx = p.rhs(0.0, 0.0, &SVector::<f64, 2>::new(q, u)).unwrap();
        assert_eq!(dx[0], u);
        let want = by_hand(&p, q, u);
        assert!(
            (dx[1] - want).abs() <= 1e-13 * want.abs().max(1.0),
            "{q} {u}: {} vs {want}",
            dx[1]
        );
    }
}

/// Linearised on the active branch at rest: the saturating spring by its slope
/// `k soft'(0) = k`, the dead band (inside) by zero, the drag dropped, the friction by
/// its slope `mu_f / v0`.
#[test]
fn linear_state_matrix_is_the_active_branch() {
    let p = cart();
    let a = p.state_matrix(0.0).unwrap();
    let want = [[0.0, 1.0], [-p.k / p.m, -(p.c + p.mu_f / p.v0) / p.m]];
    for (i, row) in want.iter().enumerate() {
        for (j, w) in row.iter().enumerate() {
            assert!((a[(i, j)] - w).abs() < 1e-12, "A[{i}][{j}] = {}", a[(i, j)]);
        }
    }
}

/// The generated Jacobian against central differences of `rhs`, inside and outside
/// the dead band (away from its kinks), and at rest equal to the state matrix.
#[test]
fn jacobian_matches_finite_differences_of_rhs() {
    let p = cart();
    for (q, u) in [(0.0, 0.0), (0.01, -0.3), (0.05, 0.2), (-0.07, 0.9)] {
        let x = SVector::<f64, 2>::new(q, u);
        let j = p.jacobian(0.0, 0.0, &x).unwrap();
        for col in 0..2 {
            let h = 1e-6;
            let mut xp = x;
            let mut xm = x;
            xp[col] += h;
            xm[col] -= h;
            let d = (p.rhs(0.0, 0.0, &xp).unwrap() - p.rhs(0.0, 0.0, &xm).unwrap()) / (2.0 * h);
            for row in 0..2 {
                let scale = j[(row, col)].abs().max(1.0);
                assert!(
                    (j[(row, col)] - d[row]).abs() < 1e-6 * scale,
                    "({q}, {u}) J[{row}][{col}] = {} vs {}",
                    j[(row, col)],
                    d[row]
                );
            }
        }
    }
    let a = p.state_matrix(0.0).unwrap();
    let j0 = p.jacobian(0.0, 0.0, &SVector::zeros()).unwrap();
    assert!((a - j0).norm() < 1e-12 * a.norm(), "{a} vs {j0}");
}

#[test]
fn equations_print_the_functions() {
    let mut all: Vec<&str> =
        kane::Equation::all_of(&SoftCart::EQUATIONS, kane::EquationKind::Nonlinear)
            .map(|e| e.text)
            .collect();
    all.extend(SoftCart::INTERMEDIATES.iter().map(|i| i.text));
    let all = all.join("\n");
    for f in ["soft(", "deadzone(", "nonlinear_only(", "tanh(", "abs("] {
        assert!(all.contains(f), "{f} missing from {all}");
    }
}

kane::model! {
    /// Two of the carts, included: the `extern fn` each brings is declared once, and
    /// its path is replayed (`$crate`) with the model.
    pub model TwoCarts {
        include crate::SoftCart as a { m, k, s0, c, kf, delta, cd, mu_f, v0 };
        include crate::SoftCart as b { m, k, s0, c, kf, delta, cd, mu_f, v0 };
        emit { nonlinear, jacobian }
    }
}

#[test]
fn included_twice_the_function_is_one() {
    let p = cart();
    let two = TwoCarts {
        m: p.m,
        k: p.k,
        s0: p.s0,
        c: p.c,
        kf: p.kf,
        delta: p.delta,
        cd: p.cd,
        mu_f: p.mu_f,
        v0: p.v0,
    };
    let names = TwoCarts::NONLINEAR_STATE_NAMES;
    let x = SVector::<f64, 4>::from_fn(|i, _| [0.05, -0.07, 0.2, 0.9][i]);
    let dx = two.rhs(0.0, 0.0, &x).unwrap();
    for side in ["a", "b"] {
        let iq = names
            .iter()
            .position(|n| *n == format!("{side}_q"))
            .unwrap();
        let iu = names
            .iter()
            .position(|n| *n == format!("{side}_u"))
            .unwrap();
        let want = by_hand(&p, x[iq], x[iu]);
        assert!((dx[iu] - want).abs() < 1e-13 * want.abs().max(1.0));
    }
    assert!(
        two.jacobian(0.0, 0.0, &x)
            .unwrap()
            .iter()
            .all(|v| v.is_finite())
    );
}

/// A contact law with two outputs in one Rust function (a force and a moment, say):
/// `(k x + k3 x^3, c v)`, and the tuples of its partial derivatives.
pub mod pair {
    /// The two outputs.
    pub fn law(x: f64, v: f64) -> (f64, f64) {
        (50.0 * x + 2.0e4 * x * x * x, 0.8 * v)
    }

    /// Their derivatives in `x`.
    pub fn law_dx(x: f64, _v: f64) -> (f64, f64) {
        (50.0 + 6.0e4 * x * x, 0.0)
    }

    /// Their derivatives in `v`.
    pub fn law_dv(_x: f64, _v: f64) -> (f64, f64) {
        (0.0, 0.8)
    }
}

kane::model! {
    /// A cart whose spring and damper are one tuple-valued `extern fn`.
    pub model PairCart {
        parameters { m: "kg" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        extern fn law(x: f64, v: f64) -> (f64, f64) = crate::pair::law
            where d(x) = crate::pair::law_dx, d(v) = crate::pair::law_dv;
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        // Through the origin: the engine cannot know a Rust function's value at rest.
        force(P) = -(law(q, u).0 - law(0, 0).0 + law(q, u).1 - law(0, 0).1)*N.x;
        small { states: 1 [q, u] }
        emit { state_matrix, nonlinear, jacobian }
    }
}

#[test]
fn a_tuple_valued_law_is_called_and_linearised_component_by_component() {
    let p = PairCart { m: 2.0 };
    // Linear: K = 50 (d law.0 / dx at rest), C = 0.8 (d law.1 / dv).
    let a = p.state_matrix(0.0).unwrap();
    assert!((a[(1, 0)] + 50.0 / 2.0).abs() < 1e-12, "{a}");
    assert!((a[(1, 1)] + 0.8 / 2.0).abs() < 1e-12, "{a}");
    // Nonlinear: the law as written.
    let x = SVector::<f64, 2>::new(0.03, -0.2);
    let f = p.rhs(0.0, 0.0, &x).unwrap();
    let (f0, f1) = pair::law(0.03, -0.2);
    assert!((f[1] + (f0 + f1) / 2.0).abs() < 1e-12, "{f}");
    // The Jacobian through the derivative tuples.
    let j = p.jacobian(0.0, 0.0, &x).unwrap();
    let (d0, _) = pair::law_dx(0.03, -0.2);
    assert!((j[(1, 0)] + d0 / 2.0).abs() < 1e-12, "{j}");
    assert!((j[(1, 1)] + 0.8 / 2.0).abs() < 1e-12, "{j}");
}
