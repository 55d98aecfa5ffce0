//! The macro as a function on `proc_macro2` tokens: bounds checked, parsed, replayed
//! includes, lowered, emitted, with a panic guard that turns a bug into a spanned
//! error (a proc macro must never take the compiler down).

use crate::compose::replay;
use crate::{ast, emit, lower, parse};
use proc_macro2::TokenStream;

/// The macro as a function on `proc_macro2` tokens.
pub fn expand(input: TokenStream) -> TokenStream {
    let span = replay::model_name_span(&input);
    let run = move || -> syn::Result<TokenStream> {
        parse::guard::check(&input)?;
        let decl: ast::ModelDecl = syn::parse2(input.clone())?;
        if let Some(call) = replay::replay_call(&decl, &input)? {
            return Ok(call);
        }
        let replay = replay::replay_macro(&decl);
        if decl.fragment {
            // Its statements are lowered where a model includes it (they may use
            // names the including model declares); alone it is only its replay.
            return Ok(replay::fragment_items(&decl, replay));
        }
        let lowered = lower::lower(decl)?;
        let mut out = emit::emit(lowered)?;
        out.extend(replay);
        Ok(out)
    };
    guarded(span, run).unwrap_or_else(syn::Error::into_compile_error)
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
