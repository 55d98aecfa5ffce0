//! Unit tests of the expansion: errors as `compile_error!` tokens, the generated code
//! of a small model as a snapshot, and determinism.

use kane_gen::{expand, guarded};
use proc_macro2::{Span, TokenStream};
use quote::quote;

#[path = "support/errors.rs"]
mod support;
use support::errors;

fn pendulum() -> TokenStream {
    quote! {
        /// A simple pendulum.
        pub model Pendulum {
            parameters { m: "kg", l: "m", g: "m/s^2" }
            coordinates { q }
            speeds { u }
            rate(q) = u;
            frame A = N.rotate(z, q);
            point P = O - l*A.y;
            particle bob { point: P, mass: m }
            force(P) = -m*g*N.y;
            small { states: 1 [q, u] }
        }
    }
}

#[test]
fn pendulum_expansion_is_deterministic_and_snapshotted() {
    let a = expand(pendulum());
    let b = expand(pendulum());
    assert!(errors(&a).is_empty(), "{:?}", errors(&a));
    assert_eq!(
        a.to_string(),
        b.to_string(),
        "the expansion is not deterministic"
    );
    let file: syn::File = syn::parse2(a).expect("the expansion parses as items");
    insta::assert_snapshot!("pendulum", prettyplease::unparse(&file));
}

#[test]
fn unknown_frame_names_the_frame() {
    let out = expand(quote! {
        model M {
            parameters { m, l }
            coordinates { q }
            speeds { u }
            rate(q) = u;
            frame A = Q.rotate(z, q);
            particle bob { point: O, mass: m }
        }
    });
    let e = errors(&out);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].starts_with("`Q` is not a declared frame"), "{e:?}");
}

#[test]
fn independent_mistakes_are_reported_together_without_cascades() {
    let out = expand(quote! {
        model M {
            parameters { m, l, g }
            coordinates { q }
            speeds { u }
            rate(q) = u;
            frame A = M2.rotate(z, q);
            point P = O - l*A.y;
            particle bob { point: P, mass: m }
            force(O) = -m*gg*N.y;
            small { states: 1 [q, u] }
        }
    });
    let e = errors(&out);
    // The unknown frame and the unknown symbol; not the uses of `A` and `P`, whose
    // declarations failed with the frame.
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].starts_with("`M2` is not a declared frame"), "{e:?}");
    assert!(
        e[1].starts_with("`gg` is not declared (did you mean `g`?)"),
        "{e:?}"
    );
}

#[test]
fn non_linear_constraint_names_the_term() {
    let out = expand(quote! {
        model M {
            parameters { m }
            coordinates { x, y }
            speeds { u1, u2 }
            rate(x) = u1;
            rate(y) = u2;
            point P = O + x*N.x + y*N.y;
            particle p { point: P, mass: m }
            constraint "c": u1*u1 == 0;
            independent { u2 }
            small { states: 1 [x, y, u1, u2] }
        }
    });
    let e = errors(&out);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with("constraint `c` is not linear in the speeds"),
        "{e:?}"
    );
    assert!(e[0].contains("u1^2"), "{e:?}");
}

#[test]
fn a_panic_becomes_an_error_that_says_it_is_a_bug() {
    let r = guarded(Span::call_site(), || panic!("boom"));
    let e = r.expect_err("the panic is caught").to_string();
    assert!(e.contains("a bug"), "{e}");
    assert!(e.contains("boom"), "{e}");
}

/// The body of the pendulum `Bob` (for `@with Bob { .. }`, as its replay macro gives).
fn bob() -> TokenStream {
    quote! {
        parameters { m: "kg", l: "m", g: "m/s^2" }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

/// A cart on a spring, with its own mass `m`.
fn cart() -> TokenStream {
    quote! {
        parameters { m: "kg", k: "N/m" }
        speed V: "m/s";
        time t;
        coordinates { x }
        speeds { v }
        rate(x) = v;
        point C = O + x*N.x;
        particle cart { point: C, mass: m }
        force(C) = -k*x*N.x;
        small { states: 1 [x, v] }
    }
}

/// The expansion of `model` with the bodies of `Bob` and `Cart` replayed.
fn with_parts(model: TokenStream) -> TokenStream {
    let (bob, cart) = (bob(), cart());
    expand(quote! { @with Bob { #bob } @with Cart { #cart } #model })
}

#[test]
fn two_models_under_one_prefix_name_the_first_include() {
    let e = errors(&with_parts(quote! {
        model M {
            include crate::parts::Bob as left { g };
            include crate::parts::Cart as left;
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with(
            "the prefix `left` is already used by `include crate::parts::Bob as left`"
        ),
        "{e:?}"
    );
}

#[test]
fn parameters_of_two_sub_models_do_not_merge_silently() {
    // Declared by this model, then by an include without a prefix.
    let e = errors(&with_parts(quote! {
        model M {
            parameters { m: "kg" }
            include crate::parts::Bob;
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with("`Bob` declares `m`, already a parameter declared here"),
        "{e:?}"
    );
    // Listed as shared, they are one parameter.
    let out = with_parts(quote! {
        model M {
            include crate::parts::Cart;
            include crate::parts::Bob as b { m };
        }
    });
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
    let s = out.to_string();
    assert!(s.contains("pub b_l : f64") && !s.contains("b_m"), "{s}");
}

#[test]
fn only_parameters_are_shared_with_a_declared_name() {
    let e = errors(&with_parts(quote! {
        model M {
            include crate::parts::Bob as left { g, l, A };
            include crate::parts::Bob as right { g, l, A };
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with(
            "`A` is a frame in `Bob` and already a frame declared by \
             `include crate::parts::Bob as left`"
        ),
        "{e:?}"
    );
    assert!(e[0].contains("`right_A`"), "{e:?}");
}

#[test]
fn the_speed_parameter_is_shared_by_name_and_unit() {
    let e = errors(&with_parts(quote! {
        model M {
            speed U: "m/s";
            include crate::parts::Cart as c;
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with("the speed parameter of `Cart` is `V`, but this model's is `U`"),
        "{e:?}"
    );
    let e = errors(&with_parts(quote! {
        model M {
            speed V: "rad/s";
            include crate::parts::Cart as c;
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with("the speed parameter `V` is \"rad/s\" here but \"m/s\" in `Cart`"),
        "{e:?}"
    );
    // The same speed and time in two copies: declared once.
    let out = with_parts(quote! {
        model M {
            speed V: "m/s";
            include crate::parts::Cart as a { k };
            include crate::parts::Cart as b { k };
        }
    });
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
}

#[test]
fn a_failed_include_does_not_cascade() {
    // The clash is reported; the uses of the include's names are not.
    let e = errors(&with_parts(quote! {
        model M {
            parameters { k: "N m/rad", left_m: "kg" }
            include crate::parts::Bob as left { g, l };
            torque(left_A) = -k*left_q*N.z;
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with(
            "with the prefix `left`, `Bob` would declare its `m` as `left_m`, already a \
             parameter declared here"
        ),
        "{e:?}"
    );
}

#[test]
fn a_prefix_applies_to_what_an_included_model_includes() {
    // `Sprung` includes `Bob` without a prefix; two prefixed copies of `Sprung` get
    // two copies of everything, `Bob`'s names too.
    let (bob, cart) = (bob(), cart());
    let out = expand(quote! {
        @with Bob { #bob }
        @with Cart { #cart }
        @with Sprung {
            include crate::parts::Bob;
            parameters { c: "N m/rad" }
            torque(A) = -c*q*N.z;
        }
        model M {
            include crate::parts::Sprung as lead { g, l };
            include crate::parts::Sprung as trail { g, l };
        }
    });
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
    let s = out.to_string();
    for f in ["lead_m", "trail_m", "lead_c", "trail_c", "pub g", "pub l"] {
        assert!(s.contains(f), "{f} in {s}");
    }
    // A shared name that only the nested include declares is declared by the model.
    let out = expand(quote! {
        @with Bob { #bob }
        @with Sprung {
            include crate::parts::Bob;
            parameters { c: "N m/rad" }
            torque(A) = -c*q*N.z;
        }
        model M {
            include crate::parts::Sprung as lead { m, g, l };
        }
    });
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
}

#[test]
fn an_included_model_uses_the_including_newtonian_frame() {
    let out = with_parts(quote! {
        model M {
            newtonian E;
            include crate::parts::Bob as b;
        }
    });
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
}

#[test]
fn time_and_speed_may_be_declared_again_after_an_include() {
    let out = with_parts(quote! {
        model M {
            include crate::parts::Cart as c;
            /// The cart's speed.
            speed V: "m/s";
            time t;
        }
    });
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
    let e = errors(&with_parts(quote! {
        model M {
            include crate::parts::Cart as c;
            speed V: "rad/s";
        }
    }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with(
            "the speed parameter `V` is \"m/s\" in `include crate::parts::Cart as c` but \"rad/s\" here"
        ),
        "{e:?}"
    );
}

/// The models crate's model blocks with their `@with` prefixes, as the benches build
/// them.
#[path = "../benches/support/inputs.rs"]
mod inputs;

/// The bogie (two included wheelsets and a frame): its expansion derives it and
/// linearises it by both routes, which `emit` requires to agree symbolically equation by
/// equation (the bogie's independent check (c)); any disagreement is a compile error.
#[test]
fn the_bogie_expands_with_both_linearisation_routes_agreeing() {
    let out = expand(inputs::input(&inputs::blocks(), "Bogie"));
    assert!(errors(&out).is_empty(), "{:?}", errors(&out));
    let s = out.to_string();
    assert!(
        s.contains("k_sy + 4*k_y"),
        "the frame's lateral stiffness in {s}"
    );
    assert!(s.contains("STATE_NAMES"));
}
