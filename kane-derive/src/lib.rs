//! The `kane::model!` procedural macro (in development: the model grammar arrives with
//! the macro issue; today the macro reports that clearly instead of expanding).
#![warn(missing_docs)]
#![forbid(unsafe_code)]

use proc_macro::TokenStream;

/// Declare a multibody model. Not implemented yet: every use is a compile error that
/// says so, spanned on the invocation.
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    let input = proc_macro2::TokenStream::from(input);
    let span = input
        .clone()
        .into_iter()
        .next()
        .map_or_else(proc_macro2::Span::call_site, |t| t.span());
    syn::Error::new(
        span,
        "kane::model! is not implemented yet in this version of kane",
    )
    .to_compile_error()
    .into()
}
