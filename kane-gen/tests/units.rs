//! Units on the shipped models: every model declares full units and passes its
//! checks, and a term of the wrong unit written into one of them (the bogie's own
//! statements, or an included fragment) is caught with both units named.

use kane_gen::expand;
use proc_macro2::TokenStream;

#[path = "../benches/support/inputs.rs"]
mod inputs;

#[path = "support/errors.rs"]
mod support;
use support::errors;

/// The blocks with one piece of source text replaced in the block named `block`.
fn edited(block: &str, from: &str, to: &str) -> Vec<inputs::Block> {
    let mut all = inputs::blocks();
    let b = all
        .iter_mut()
        .find(|b| b.name == block)
        .unwrap_or_else(|| panic!("no block {block}"));
    let text = b.tokens.to_string();
    let from_tokens: TokenStream = from.parse().unwrap();
    let from_text = from_tokens.to_string();
    assert!(text.contains(&from_text), "`{from_text}` not in {block}");
    let to_tokens: TokenStream = to.parse().unwrap();
    b.tokens = text
        .replace(&from_text, &to_tokens.to_string())
        .parse()
        .unwrap();
    all
}

#[test]
fn the_shipped_models_pass_their_unit_checks() {
    let all = inputs::blocks();
    for name in ["Wheelset", "Bogie", "Bicycle"] {
        let out = expand(inputs::input(&all, name));
        assert!(errors(&out).is_empty(), "{name}: {:?}", errors(&out));
    }
}

#[test]
fn a_damping_times_a_displacement_in_the_bogie_is_caught() {
    let all = edited(
        "Bogie",
        "force(G_f) = -(k_sy*y_f + c_sy*v_f)*N.y;",
        "force(G_f) = -(k_sy*y_f + c_sy*y_f)*N.y;",
    );
    let e = errors(&expand(inputs::input(&all, "Bogie")));
    assert_eq!(
        e,
        ["this is N s, the terms before it are N: the terms of a sum have one unit"],
        "{e:?}"
    );
}

#[test]
fn a_wrong_unit_in_an_included_fragment_is_reported_at_the_include() {
    let all = edited(
        "WheelsetSuspension",
        "torque(D) = -(k_psi*psi + c_psi*u3)*N.z;",
        "torque(D) = -(k_psi*psi + c_psi*u3)*N.z*a;",
    );
    let e = errors(&expand(inputs::input(&all, "Wheelset")));
    assert_eq!(
        e,
        [
            "in the included `WheelsetSuspension`: this is N m^2, but a torque is N m: check the \
          units of its terms"
        ],
        "{e:?}"
    );
}

#[test]
fn a_force_in_the_wrong_unit_in_the_wheelset_contact_is_caught() {
    // The axle load written as a mass.
    let all = edited(
        "WheelsetContact",
        "force(G) = -W_A*N.z",
        "force(G) = -m*N.z",
    );
    let e = errors(&expand(inputs::input(&all, "WheelsetOnRails")));
    assert_eq!(
        e,
        [
            "in the included `WheelsetContact`: this is N, the terms before it are kg: the terms \
          of a sum have one unit"
        ],
        "{e:?}"
    );
}
