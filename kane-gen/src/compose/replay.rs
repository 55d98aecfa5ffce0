//! The composition protocol. A proc macro cannot read another invocation's tokens,
//! so every model also defines a `__kane_model_Name!` macro that replays its
//! declaration; a model that includes another expands first to a call of that macro,
//! which invokes `kane::model!` again with the included declaration prepended as
//! `@with Name { .. }`.

use crate::ast::{self, Item};
use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};

/// The paths of the models a list of statements includes.
fn includes(items: &[Item]) -> Vec<syn::Path> {
    items
        .iter()
        .filter_map(|i| match i {
            Item::Include(inc) => Some(inc.path.clone()),
            _ => None,
        })
        .collect()
}

/// Composition. A proc macro cannot read another invocation's tokens, so every model
/// also defines a `__kane_model_Name!` macro that replays its declaration. For the
/// first included model (here or inside an included one) whose declaration is not
/// yet prepended as `@with Name { .. }`, this is a call of that macro which invokes
/// `kane::model!` again with the declaration in front. `None` when all are here.
pub fn replay_call(decl: &ast::ModelDecl, input: &TokenStream) -> syn::Result<Option<TokenStream>> {
    let have: Vec<String> = decl.withs.iter().map(|(n, _)| n.to_string()).collect();
    let mut pending = includes(&decl.items);
    for (_, body) in &decl.withs {
        let crate::parse::Items(items) = syn::parse2(body.clone())?;
        pending.extend(includes(&items));
    }
    for path in pending {
        let Some(last) = path.segments.last() else {
            continue;
        };
        if have.contains(&last.ident.to_string()) {
            continue;
        }
        let mut mac = path.clone();
        if let Some(seg) = mac.segments.last_mut() {
            seg.ident = format_ident!("__kane_model_{}", seg.ident, span = seg.ident.span());
        }
        let span = last.ident.span();
        return Ok(Some(
            quote_spanned! {span=> #mac ! { ::kane::model [ #input ] } },
        ));
    }
    Ok(None)
}

/// The body with `include crate::...` written `include $crate::...`, and every
/// `crate` of an `extern fn` statement (its path and its derivatives' paths) written
/// `$crate`, so that a replay in another crate still names this crate's models and
/// functions.
fn dollar_crate(body: &TokenStream) -> TokenStream {
    use proc_macro2::{Punct, Spacing, TokenTree};
    let mut out = Vec::new();
    let mut after_include = false;
    let mut in_extern = false;
    for t in body.clone() {
        if let TokenTree::Ident(i) = &t
            && (after_include || in_extern)
            && i == "crate"
        {
            out.push(TokenTree::Punct(Punct::new('$', Spacing::Alone)));
        }
        after_include = matches!(&t, TokenTree::Ident(i) if i == "include");
        match &t {
            TokenTree::Ident(i) if i == "extern" => in_extern = true,
            TokenTree::Punct(p) if p.as_char() == ';' => in_extern = false,
            _ => {}
        }
        out.push(t);
    }
    out.into_iter().collect()
}

/// `__kane_model_Name!`: replays this model's declaration into a callback macro.
/// Exported (so other crates can include the model) under a unique name, and
/// re-exported as `__kane_model_Name` in the model's module, so that the path
/// `module::__kane_model_Name!` works within the crate and from other crates alike.
pub fn replay_macro(decl: &ast::ModelDecl) -> TokenStream {
    let name = &decl.name;
    let body = &dollar_crate(&decl.body);
    // FNV-1a of the declaration: a stable, unique exported name.
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in format!("{name} {body}").bytes() {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    let hidden = format_ident!("__kane_model_{}_{:016x}", name, hash);
    let alias = format_ident!("__kane_model_{}", name);
    quote! {
        #[doc(hidden)]
        #[macro_export]
        macro_rules! #hidden {
            ($m:path [ $($rest:tt)* ]) => { $m ! { @with #name { #body } $($rest)* } };
        }
        #[doc(hidden)]
        #[allow(unused_imports)]
        pub use #hidden as #alias;
    }
}

/// The span of the model's name (the identifier after `model` or `fragment`), for
/// errors that cannot be placed better; the call site when there is none.
pub fn model_name_span(input: &TokenStream) -> proc_macro2::Span {
    let mut after_model = false;
    for t in input.clone() {
        if let proc_macro2::TokenTree::Ident(i) = t {
            if after_model {
                return i.span();
            }
            after_model = i == "model" || i == "fragment";
        }
    }
    proc_macro2::Span::call_site()
}

/// What a `fragment` expands to: its replay macro, and a documented marker constant
/// (so the docs say what the fragment holds and that models include it).
pub fn fragment_items(decl: &ast::ModelDecl, replay: TokenStream) -> TokenStream {
    let docs = decl.docs.iter().map(|d| quote!(#[doc = #d]));
    let vis = &decl.vis;
    let marker = format_ident!("{}_FRAGMENT", decl.name.to_string().to_uppercase());
    let what = format!(
        " `{}` is a fragment of a model: statements that models take with `include`.",
        decl.name
    );
    quote! {
        #(#docs)*
        #[doc = ""]
        #[doc = #what]
        #[allow(dead_code)]
        #vis const #marker: () = ();
        #replay
    }
}
