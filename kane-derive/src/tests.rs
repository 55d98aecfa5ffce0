//! Unit tests of the expansion: errors as `compile_error!` tokens, the generated code
//! of a small model as a snapshot, and determinism.

use crate::expand::{expand, guarded};
use proc_macro2::{Span, TokenStream};
use quote::quote;

/// The messages of the `compile_error!` invocations in an expansion.
fn errors(out: &TokenStream) -> Vec<String> {
    let mut msgs = Vec::new();
    let mut tokens = out.clone().into_iter().peekable();
    while let Some(t) = tokens.next() {
        if let proc_macro2::TokenTree::Ident(i) = &t
            && i == "compile_error"
        {
            // `compile_error` `!` `{ "message" }`
            for t in tokens.by_ref() {
                if let proc_macro2::TokenTree::Group(g) = t {
                    let lit: syn::LitStr = syn::parse2(g.stream()).expect("a message literal");
                    msgs.push(lit.value());
                    break;
                }
            }
        }
    }
    msgs
}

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
