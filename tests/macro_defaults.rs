//! Default values of parameters: a model whose every parameter declares one
//! implements `Default` with them (and a model without them does not, which the
//! `ui` cases and the shipped models, built without `Default`, show).

kane::model! {
    /// A mass on a spring with declared defaults.
    model Oscillator {
        parameters {
            /// Mass.
            m: "kg" = 2.5,
            /// Stiffness.
            k: "N/m" = 4.0e3,
            /// Damping (negative: an active damper, for the sign of the literal).
            c: "N s/m" = -1.5,
        }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle mass { point: P, mass: m }
        force(P) = -(k*q + c*u)*N.x;
        small { states: 1 [q, u] }
    }
}

#[test]
fn the_declared_defaults_are_the_default() {
    let o = Oscillator::default();
    assert_eq!((o.m, o.k, o.c), (2.5, 4.0e3, -1.5));
    // And they are what the generated functions see: the natural frequency.
    let a = o.state_matrix(0.0).unwrap();
    assert!((a[(1, 0)] + o.k / o.m).abs() < 1e-12);
}
