//! The messages of the `compile_error!` invocations in an expansion, for the tests.

use proc_macro2::TokenStream;

/// The messages, in order.
pub fn errors(out: &TokenStream) -> Vec<String> {
    let mut msgs = Vec::new();
    let mut tokens = out.clone().into_iter();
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
