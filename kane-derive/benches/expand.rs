//! The macro's own compile-time cost: expanding the wheelset blocks of
//! `models/src/wheelset.rs` (parse, lower onto kane-core, derive, linearise by both
//! routes, form, emit), outside the compiler. The macro's modules are compiled into
//! this benchmark directly (a proc-macro crate exports nothing else).

#![allow(dead_code)]

#[path = "../src/ast.rs"]
mod ast;
#[path = "../src/emit.rs"]
mod emit;
#[path = "../src/expand.rs"]
mod expand;
#[path = "../src/lower.rs"]
mod lower;
#[path = "../src/parse.rs"]
mod parse;
#[path = "../src/rename.rs"]
mod rename;
#[path = "../src/value.rs"]
mod value;

use criterion::{Criterion, criterion_group, criterion_main};
use expand::expand;
use std::hint::black_box;

/// The braced body of a `model Name { .. }` block.
fn body_of(tokens: &proc_macro2::TokenStream) -> proc_macro2::TokenStream {
    tokens
        .clone()
        .into_iter()
        .filter_map(|t| match t {
            proc_macro2::TokenTree::Group(g) if g.delimiter() == proc_macro2::Delimiter::Brace => {
                Some(g.stream())
            }
            _ => None,
        })
        .last()
        .unwrap_or_default()
}

/// The token bodies of every `kane::model! { ... }` in a source file.
fn blocks(path: &str) -> Vec<(String, proc_macro2::TokenStream)> {
    let text = std::fs::read_to_string(path).expect("models/src/wheelset.rs");
    let file = syn::parse_file(&text).expect("the models source parses");
    file.items
        .into_iter()
        .filter_map(|item| match item {
            syn::Item::Macro(m)
                if m.mac
                    .path
                    .segments
                    .last()
                    .is_some_and(|s| s.ident == "model") =>
            {
                let name = m
                    .mac
                    .tokens
                    .clone()
                    .into_iter()
                    .find_map(|t| match t {
                        proc_macro2::TokenTree::Ident(i) if i != "pub" && i != "model" => {
                            Some(i.to_string())
                        }
                        _ => None,
                    })
                    .unwrap_or_default();
                Some((name, m.mac.tokens))
            }
            _ => None,
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/src/wheelset.rs");
    let mut g = c.benchmark_group("expand");
    let all = blocks(path);
    for (name, tokens) in &all {
        // A model that includes others is expanded with their declarations prepended,
        // as their replay macros would do: the cost of the real expansion, not of the
        // first step that calls a replay macro.
        let mut withs = proc_macro2::TokenStream::new();
        for (other, body) in &all {
            let included = format!("include crate :: wheelset :: {other}");
            if other != name && tokens.to_string().contains(&included) {
                let ident = proc_macro2::Ident::new(other, proc_macro2::Span::call_site());
                let inner = body_of(body);
                withs.extend(quote::quote!(@with #ident { #inner }));
            }
        }
        let tokens: proc_macro2::TokenStream = withs.into_iter().chain(tokens.clone()).collect();
        let name = name.clone();
        let out = expand(tokens.clone());
        let text = out.to_string();
        assert!(
            !text.contains("compile_error"),
            "{name} does not expand: {text:.300}"
        );
        eprintln!("{name}: {} bytes of generated tokens", text.len());
        g.bench_function(&name, |b| b.iter(|| black_box(expand(tokens.clone()))));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
