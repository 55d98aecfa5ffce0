//! Rust code for sets of expressions: how each symbol reads in a generated function
//! body, the `let` bindings with common subexpressions hoisted (kane-core's Rust
//! emission), matrices of nalgebra, and the list of inputs a function checks.

use crate::diag::internal;
use crate::sites::{Sites, Stage};
use kane_core::{Context, Id, Symbol};
use proc_macro2::TokenStream;
use quote::quote;

/// How each symbol reads in a generated function body.
pub struct Symbols<'a> {
    /// The context the symbols belong to.
    pub cx: &'a Context,
    /// The parameters (fields of `self`).
    pub params: &'a [Symbol],
    /// The speed parameter (the argument `speed`).
    pub speed: Option<Symbol>,
    /// The time (the argument `t`).
    pub time: Option<Symbol>,
    /// The state (`x[i]`).
    pub state: &'a [Symbol],
}

impl Symbols<'_> {
    /// The Rust source of a symbol's value.
    pub fn source(&self, s: Symbol) -> String {
        if Some(s) == self.speed {
            return "speed".into();
        }
        if Some(s) == self.time {
            return "t".into();
        }
        if let Some(i) = self.state.iter().position(|&x| x == s) {
            return format!("x[{i}]");
        }
        if self.params.contains(&s) {
            return format!("self.{}", self.cx.name(s));
        }
        // Unreachable for a checked model: every free symbol is one of the above.
        format!("__kane_unbound_{}", kane_core::identifier(self.cx.name(s)))
    }

    /// `&[("a", self.a), ("speed", speed), ...]`: the parameters, the speed and the
    /// time that `exprs` involve, by name, for the checks of a generated function.
    pub fn inputs(&self, exprs: &[Id]) -> TokenStream {
        let mut used: Vec<(String, TokenStream)> = Vec::new();
        for s in self.cx.free_symbols(exprs) {
            let name = if Some(s) == self.speed {
                "speed".to_string()
            } else if Some(s) == self.time {
                "t".to_string()
            } else if self.params.contains(&s) {
                self.cx.name(s).to_string()
            } else {
                continue;
            };
            let src: TokenStream = self.source(s).parse().unwrap_or_default();
            used.push((name, src));
        }
        used.sort_by(|a, b| a.0.cmp(&b.0));
        let (names, srcs): (Vec<String>, Vec<TokenStream>) = used.into_iter().unzip();
        quote!(&[#((#names, #srcs)),*])
    }
}

/// Code for a set of expressions: the `let` bindings and one expression per entry.
pub fn code(
    cx: &Context,
    exprs: &[Id],
    syms: &Symbols<'_>,
    sites: &Sites,
    what: &str,
) -> syn::Result<(TokenStream, Vec<TokenStream>)> {
    let span = sites.model;
    let src = cx
        .to_rust_source(exprs, &|s| syms.source(s))
        .map_err(|e| match e {
            kane_core::Error::NotFinite { expr } => syn::Error::new(
                span,
                format!(
                    "{what} contain a number with no finite f64 value, `{expr}` (too large \
                     for f64): make the numbers of the model smaller"
                ),
            ),
            e => sites.error(Stage::Other, "cannot emit Rust", e),
        })?;
    if src.bindings.contains("__kane_unbound")
        || src.outputs.iter().any(|o| o.contains("__kane_unbound"))
    {
        let free = cx.free_symbols(exprs);
        let mut all: Option<syn::Error> = None;
        for s in free
            .iter()
            .filter(|s| syms.source(**s).starts_with("__kane_unbound"))
        {
            let n = cx.name(*s);
            let one = syn::Error::new(
                sites.name(n.trim_end_matches('\'')),
                format!(
                    "{what} contain `{n}`, which is neither a parameter nor in the state: \
                     declare it small (in `small {{ .. }}`) so that it is linearised about \
                     zero, or give it an operating value in `operating {{ .. }}`"
                ),
            );
            match &mut all {
                Some(a) => a.combine(one),
                None => all = Some(one),
            }
        }
        return Err(all.unwrap_or_else(|| internal(span, "an unbound symbol with no name")));
    }
    let lex = |s: &str| -> syn::Result<TokenStream> {
        s.parse()
            .map_err(|e| internal(span, &format!("generated Rust does not lex: {e}")))
    };
    Ok((
        lex(&src.bindings)?,
        src.outputs
            .iter()
            .map(|o| lex(o))
            .collect::<syn::Result<_>>()?,
    ))
}

/// `SMatrix<f64, r, c>` through the facade.
pub fn matrix_ty(r: usize, c: usize) -> TokenStream {
    quote!(::kane::SMatrix<f64, #r, #c>)
}

/// `SVector<f64, n>` through the facade.
pub fn vector_ty(n: usize) -> TokenStream {
    quote!(::kane::SVector<f64, #n>)
}

/// `SMatrix::from_row_slice(&[...])` of the given outputs.
pub fn matrix_value(r: usize, c: usize, outs: &[TokenStream]) -> TokenStream {
    let ty = matrix_ty(r, c);
    // Each entry bound first: an array of bare `a - b` entries, all spanned at the
    // invocation, trips clippy's `possible_missing_comma` in the user's crate.
    let names: Vec<proc_macro2::Ident> = (0..outs.len())
        .map(|i| quote::format_ident!("__e{}", i))
        .collect();
    quote!({
        #(let #names: f64 = #outs;)*
        <#ty>::from_row_slice(&[#(#names),*])
    })
}

/// A matrix computed by `body` (of type `ty`), checked finite entry by entry:
/// `rows` and `cols` name its rows and columns, `inputs` the values it was computed at.
pub fn checked_matrix(
    what: &str,
    value: TokenStream,
    rows: &[String],
    cols: &[String],
    inputs: &TokenStream,
) -> TokenStream {
    quote! {{
        let __m = #value;
        ::kane::core::runtime::check_matrix(#what, __m.as_slice(), &[#(#rows),*], &[#(#cols),*], #inputs)?;
        __m
    }}
}

/// The opening checks of a function of the nonlinear state (`rhs`, `jacobian`): the
/// parameters and speed it uses (bound as `__inputs`), the time, each state entry.
pub fn nonlinear_checks(inputs: &TokenStream, uses_time: bool) -> TokenStream {
    let tuse = if uses_time {
        quote!()
    } else {
        quote!(let _ = t;)
    };
    quote! {
        let _ = speed;
        #tuse
        let __inputs: &[(&str, f64)] = #inputs;
        ::kane::core::runtime::check_inputs(__inputs)?;
        ::kane::core::runtime::check_inputs(&[("t", t)])?;
        ::kane::core::runtime::check_state(&Self::NONLINEAR_STATE_NAMES, x.as_slice())?;
    }
}
