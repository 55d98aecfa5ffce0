//! Composition across crates: a model in another crate includes the wheelset on the
//! rails from `models` and adds the suspension, and must equal `models::Wheelset`.

/// A model with the wheelset's parameters, set from `models::Wheelset::paper()`.
macro_rules! from_paper {
    ($t:ident, $w:expr) => {{
        let w = $w;
        models::with_wheelset!($t, w, {
            k_x: w.k_x,
            c_x: w.c_x,
            k_y: w.k_y,
            c_y: w.c_y,
            k_psi: w.k_psi,
            c_psi: w.c_psi,
        })
    }};
}

kane::model! {
    /// The wheelset rebuilt outside the models crate.
    model Rebuilt {
        include models::wheelset::WheelsetOnRails;
        parameters { k_x, c_x, k_y, c_y, k_psi, c_psi }
        time t;
        force(G) = -(2*k_x*(x - V*t) + 2*c_x*(u4 - V))*N.x - (2*k_y*y + 2*c_y*u5)*N.y;
        torque(D) = -(k_psi*psi + c_psi*u3)*N.z;
        constraint_force N_L: along l.z at P;
        constraint_force N_R: along r.z at Q;
    }
}

#[test]
fn a_wheelset_included_from_another_crate_is_the_wheelset() {
    let w = models::Wheelset::paper();
    let r = from_paper!(Rebuilt, w);
    for v in [20.0, 46.0] {
        assert_eq!(r.state_matrix(v).unwrap(), w.state_matrix(v).unwrap());
    }
    let a: Vec<&str> = Rebuilt::EQUATIONS.iter().map(|e| e.text).collect();
    let b: Vec<&str> = models::Wheelset::EQUATIONS.iter().map(|e| e.text).collect();
    assert_eq!(a, b);
    let x = kane::SVector::<f64, 8>::from_fn(|i, _| 1e-3 * (i as f64 + 1.0));
    assert_eq!(
        r.constraint_forces(30.0, 0.0, &x).unwrap(),
        w.constraint_forces(30.0, 0.0, &x).unwrap()
    );
}

kane::model! {
    /// Two levels across crates: `Wheelset` itself includes `WheelsetOnRails`.
    model Nested {
        include models::wheelset::Wheelset;
    }
}

#[test]
fn nested_includes_resolve_across_crates() {
    let w = models::Wheelset::paper();
    let n = from_paper!(Nested, w);
    assert_eq!(n.state_matrix(30.0).unwrap(), w.state_matrix(30.0).unwrap());
}
