//! # kane-gen
//!
//! The generator behind `kane::model!`, as an ordinary library: `kane-derive` is a
//! thin shim that calls [`expand`] (as `pest_derive` calls `pest_generator`), so the
//! whole expansion is unit-tested and benchmarked outside the compiler. The grammar
//! is documented where users read it, in `kane-derive`'s crate documentation.
//!
//! The layers, each using only those above it (no import circle):
//!
//! 1. [`diag`] (spanned errors, suggestions, the poisoned state), [`kinds`] (typed
//!    tables of the grammar);
//! 2. [`ast`] and [`parse`] (with the bounds checked on raw tokens first,
//!    [`parse::guard`]);
//! 3. [`compose`] (the replay protocol of includes and the renaming of their names);
//! 4. [`scope`] (names in scope), [`eval`] (expressions to kane-core values) and
//!    [`units`] (units propagated through the same expressions and checked);
//! 5. [`lower`] (statements onto a kane-core model, by statement family) and
//!    [`sites`] (kane-core's typed errors to spans);
//! 6. [`emit`] (the generated items, by family), then [`expand`] on top.
//!
//! ```
//! let out = kane_gen::expand(quote::quote! {
//!     model Pendulum {
//!         parameters { m, l, g }
//!         coordinates { q }
//!         speeds { u }
//!         rate(q) = u;
//!         frame A = N.rotate(z, q);
//!         point P = O - l*A.y;
//!         particle bob { point: P, mass: m }
//!         force(P) = -m*g*N.y;
//!         small { states: 1 [q, u] }
//!     }
//! });
//! assert!(out.to_string().contains("fn state_matrix"));
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod ast;
pub mod compose;
pub mod diag;
pub mod emit;
pub mod eval;
mod expand;
pub mod kinds;
pub mod lower;
pub mod parse;
pub mod scope;
pub mod sites;
pub mod units;

pub use expand::{expand, guarded};
pub use lower::Lowered;

/// Parse and lower a model declaration (its includes already prepended as
/// `@with Name { .. }`, as the replay macros do): the stage before [`emit::emit`],
/// for benchmarks and tests.
pub fn lower_tokens(input: proc_macro2::TokenStream) -> syn::Result<Lowered> {
    parse::guard::check(&input)?;
    let decl: ast::ModelDecl = syn::parse2(input)?;
    lower::lower(decl)
}
