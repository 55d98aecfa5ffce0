//! Parsing the model grammar (see the crate documentation of `kane-derive`) into
//! [`ast`](crate::ast): the declaration here, statements in `statement.rs`, and the
//! bounds on nesting checked before any parsing in [`guard`].

pub mod guard;
mod statement;

use crate::ast::{Item, ModelDecl};
use syn::parse::{Parse, ParseStream};
use syn::spanned::Spanned;
use syn::{Attribute, Expr, Ident, Token, Visibility, braced};

pub(crate) use statement::kw;
pub use statement::{MAX_ORDER, MAX_TOTAL_ORDER};

/// Doc strings of `///` comments.
pub(crate) fn docs(attrs: &[Attribute]) -> syn::Result<Vec<String>> {
    let mut out = Vec::new();
    for a in attrs {
        if a.path().is_ident("doc")
            && let syn::Meta::NameValue(nv) = &a.meta
            && let Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
        {
            out.push(s.value());
            continue;
        }
        return Err(syn::Error::new(
            a.span(),
            "only doc comments (`/// ...`) are allowed here",
        ));
    }
    Ok(out)
}

impl Parse for ModelDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut withs = Vec::new();
        while input.peek(Token![@]) {
            input.parse::<Token![@]>()?;
            let kw: Ident = input.parse()?;
            if kw != "with" {
                return Err(syn::Error::new(kw.span(), "internal: expected `@with`"));
            }
            let name: Ident = input.parse()?;
            let inner;
            braced!(inner in input);
            withs.push((name, inner.parse::<proc_macro2::TokenStream>()?));
        }
        let attrs = input.call(Attribute::parse_outer)?;
        let docs = docs(&attrs)?;
        let vis: Visibility = input.parse()?;
        let fragment = input.peek(kw::fragment);
        if fragment {
            input.parse::<kw::fragment>()?;
        } else if input.peek(kw::model) {
            input.parse::<kw::model>()?;
        } else {
            return Err(input.error(
                "expected `model Name { ... }` (optionally `pub model`), or `fragment Name { \
                 ... }` for statements that models include",
            ));
        }
        let name: Ident = input.parse()?;
        let body;
        braced!(body in input);
        let raw: proc_macro2::TokenStream = body.fork().parse()?;
        let mut items = Vec::new();
        while !body.is_empty() {
            items.push(body.parse()?);
        }
        if !input.is_empty() {
            return Err(input.error("one model per `kane::model!` block: nothing may follow it"));
        }
        Ok(ModelDecl {
            withs,
            body: raw,
            docs,
            vis,
            name,
            fragment,
            items,
        })
    }
}

/// The statements of a model body (an included model's replayed tokens).
pub struct Items(pub Vec<Item>);

impl Parse for Items {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut items = Vec::new();
        while !input.is_empty() {
            items.push(input.parse()?);
        }
        Ok(Items(items))
    }
}
