//! The macro as a function on `proc_macro2` tokens: parse, lower, emit, with a panic
//! guard. Kept apart from `lib.rs` so the expansion benchmark compiles it too.

use crate::{ast, emit, lower};

/// The macro as a function on `proc_macro2` tokens (unit-testable).
pub fn expand(input: proc_macro2::TokenStream) -> proc_macro2::TokenStream {
    let span = model_name_span(&input);
    let run = move || -> syn::Result<proc_macro2::TokenStream> {
        let decl: ast::ModelDecl = syn::parse2(input)?;
        let lowered = lower::lower(decl)?;
        emit::emit(lowered)
    };
    guarded(span, run).unwrap_or_else(syn::Error::into_compile_error)
}

/// The span of the model's name (the identifier after `model`), for errors that
/// cannot be placed better; the call site when there is none.
fn model_name_span(input: &proc_macro2::TokenStream) -> proc_macro2::Span {
    let mut after_model = false;
    for t in input.clone() {
        if let proc_macro2::TokenTree::Ident(i) = t {
            if after_model {
                return i.span();
            }
            after_model = i == "model";
        }
    }
    proc_macro2::Span::call_site()
}

/// Run the expansion; a panic (a bug: user input must never cause one) becomes a
/// compile error that says so, spanned on the model's name.
pub fn guarded(
    span: proc_macro2::Span,
    run: impl FnOnce() -> syn::Result<proc_macro2::TokenStream>,
) -> syn::Result<proc_macro2::TokenStream> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
        Ok(result) => result,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".to_string());
            Err(syn::Error::new(
                span,
                format!(
                    "internal error in kane::model! (a bug, please report it with this model): \
                     the expansion panicked: {what}"
                ),
            ))
        }
    }
}
