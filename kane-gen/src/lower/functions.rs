//! `extern fn`: a user's Rust function of `f64`s declared in the block, entered in the
//! context's function table so expressions call it like a built-in, the generated
//! code calls it by its path, and the engine differentiates (and so linearises) it
//! through the partial-derivative functions the declaration names. A function that
//! returns a tuple is one table entry per component (`law.0`, `law.1`, ..), each
//! called in the generated code as the path's result's field.

use super::Lowered;
use crate::ast::ExternFnDecl;
use crate::diag::{Lowering, core, err};
use crate::kinds::VectorFn;
use kane_core::{Func, UserFunction};
use proc_macro2::{Group, TokenStream, TokenTree};
use quote::ToTokens;
use std::collections::BTreeMap;

/// A declared `extern fn`: its path and number of arguments, to accept the same
/// declaration again (two includes of one model) and refuse a different one.
#[derive(Clone, Debug)]
pub(crate) struct Extern {
    path: String,
    arity: usize,
    /// The path's tokens, as written (a replayed `$crate` kept as the token it is).
    tokens: TokenStream,
    /// The number of values the function returns (a tuple when more than one).
    outputs: usize,
    /// For the component `k` of a tuple-valued function: `k` (the generated code
    /// calls the path and takes `.k`).
    component: Option<usize>,
}

impl PartialEq for Extern {
    fn eq(&self, o: &Extern) -> bool {
        self.path == o.path && self.arity == o.arity && self.outputs == o.outputs
    }
}

/// The name of component `k` of a tuple-valued function in the function table.
pub fn component_name(name: &str, k: usize) -> String {
    format!("{name}.{k}")
}

/// The name the generated Rust text calls a function by, replaced by its path's
/// tokens after lexing ([`Lowered::with_extern_paths`]): a path written with a
/// replayed `$crate` has no text form that lexes back to it.
fn placeholder(name: &str) -> String {
    format!("__kane_extern_{}", name.replace('.', "__"))
}

/// Replace each placeholder identifier by its path.
fn substitute(ts: TokenStream, paths: &BTreeMap<String, TokenStream>) -> TokenStream {
    ts.into_iter()
        .flat_map(|t| -> Vec<TokenTree> {
            match t {
                TokenTree::Ident(i) => match paths.get(&i.to_string()) {
                    Some(p) => p.clone().into_iter().collect(),
                    None => vec![TokenTree::Ident(i)],
                },
                TokenTree::Group(g) => {
                    let mut n = Group::new(g.delimiter(), substitute(g.stream(), paths));
                    n.set_span(g.span());
                    vec![TokenTree::Group(n)]
                }
                other => vec![other],
            }
        })
        .collect()
}

/// The text of a Rust path, as the generated code writes it.
fn path_text(p: &syn::Path) -> String {
    p.to_token_stream().to_string()
}

impl Lowered {
    /// Generated code with every `extern fn`'s placeholder replaced by its path.
    pub fn with_extern_paths(&self, code: TokenStream) -> TokenStream {
        if self.externs.is_empty() {
            return code;
        }
        let paths: BTreeMap<String, TokenStream> = self
            .externs
            .iter()
            .map(|(n, e)| {
                let tokens = match e.component {
                    // `(|a0: f64, ..| -> f64 { path(a0, ..).k })(args)`.
                    Some(k) => {
                        let path = &e.tokens;
                        let args: Vec<proc_macro2::Ident> = (0..e.arity)
                            .map(|i| quote::format_ident!("__a{}", i))
                            .collect();
                        let idx = syn::Index::from(k);
                        quote::quote!((|#(#args: f64),*| -> f64 { #path(#(#args),*).#idx }))
                    }
                    None => e.tokens.clone(),
                };
                (placeholder(n), tokens)
            })
            .collect();
        substitute(code, &paths)
    }

    /// `extern fn name(x, ..) = path where d(x) = f, ..;` (or `-> (f64, ..)`: one
    /// function of the table per component, `name.k`).
    pub(super) fn extern_fn(&mut self, decl: ExternFnDecl) -> Lowering<()> {
        let name = decl.name.to_string();
        let path = path_text(&decl.path);
        let arity = decl.args.len();
        let outputs = decl.outputs;
        let me = Extern {
            path: path.clone(),
            arity,
            tokens: decl.path.to_token_stream(),
            outputs,
            component: None,
        };
        if let Some(was) = self.externs.get(&name) {
            if *was == me {
                return Ok(());
            }
            return Err(err(
                &decl.name,
                format!(
                    "`extern fn {name}` is declared twice, differently (`{}` of {} \
                     argument(s) and {} result(s) before): give one of them another name",
                    was.path, was.arity, was.outputs
                ),
            ));
        }
        if VectorFn::of(&name).is_some() || self.scope.cx.function(&name).is_some() {
            return Err(err(
                &decl.name,
                format!("`{name}` is a built-in function: give the `extern fn` another name"),
            ));
        }
        for (i, a) in decl.args.iter().enumerate() {
            if decl.args[..i].iter().any(|b| b == a) {
                return Err(err(a, format!("argument `{a}` is named twice")));
            }
        }
        let mut given: Vec<Option<&syn::Path>> = vec![None; arity];
        for (arg, dpath) in &decl.partials {
            let Some(i) = decl.args.iter().position(|a| a == arg) else {
                return Err(err(
                    arg,
                    format!(
                        "`{arg}` is not an argument of `{name}`: `d(..)` names one of {}",
                        decl.args
                            .iter()
                            .map(|a| format!("`{a}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            };
            if given[i].is_some() {
                return Err(err(
                    arg,
                    format!("the derivative in `{arg}` is given twice"),
                ));
            }
            given[i] = Some(dpath);
        }
        let components: Vec<Option<usize>> = if outputs == 1 {
            vec![None]
        } else {
            (0..outputs).map(Some).collect()
        };
        for comp in components {
            let mut partials: Vec<Option<Func>> = vec![None; arity];
            for (slot, dpath) in partials.iter_mut().zip(&given) {
                if let Some(dp) = dpath {
                    *slot = Some(self.partial_function(dp, arity, comp.map(|k| (k, outputs)))?);
                }
            }
            let fname = comp.map_or_else(|| name.clone(), |k| component_name(&name, k));
            let f = UserFunction {
                name: fname.clone(),
                arity,
                rust_path: placeholder(&fname),
                partials,
                eval: None,
            };
            self.scope
                .cx
                .user_function(f)
                .map_err(|e| core(&decl.name, e))?;
            if comp.is_some() {
                self.externs.insert(
                    fname.clone(),
                    Extern {
                        component: comp,
                        ..me.clone()
                    },
                );
            }
            self.sites.functions.insert(fname, decl.name.span());
        }
        self.externs.insert(name, me);
        Ok(())
    }

    /// The function a `d(x) = path` names (for a tuple-valued `extern fn`, its
    /// component `k` of `n`: the path returns the tuple of the components'
    /// derivatives): an `extern fn` declared before (by name, with the same number of
    /// arguments and results, so its own derivatives are known too), or a new
    /// function of that path, named by its last segment, whose derivatives are not
    /// given.
    fn partial_function(
        &mut self,
        p: &syn::Path,
        arity: usize,
        comp: Option<(usize, usize)>,
    ) -> Lowering<Func> {
        let text = path_text(p);
        let Some(last) = p.segments.last().map(|s| s.ident.to_string()) else {
            return Err(err(p, "expected the path of a Rust function"));
        };
        let outputs = comp.map_or(1, |c| c.1);
        let fname = comp.map_or_else(|| last.clone(), |(k, _)| component_name(&last, k));
        if let Some(was) = self.externs.get(&last).cloned() {
            let same = p.get_ident().is_some() || was.path == text;
            if same
                && was.arity == arity
                && was.outputs == outputs
                && let Some(f) = self.scope.cx.function(&fname)
            {
                return Ok(f);
            }
            return Err(err(
                p,
                format!(
                    "`{last}` is already an `extern fn` of {} argument(s) and {} result(s) \
                     at `{}`: a derivative takes the function's {arity} argument(s) and \
                     returns as many results as it ({outputs}); name another function, or \
                     declare this one as `extern fn` first",
                    was.arity, was.outputs, was.path
                ),
            ));
        }
        if self.scope.cx.function(&last).is_some() || VectorFn::of(&last).is_some() {
            return Err(err(
                p,
                format!(
                    "`{last}` is a built-in function: a derivative of an `extern fn` is a \
                     Rust function of its own (declare it as `extern fn` to name it)"
                ),
            ));
        }
        let base = Extern {
            path: text,
            arity,
            tokens: p.to_token_stream(),
            outputs,
            component: None,
        };
        let mut found = None;
        let comps: Vec<Option<usize>> = match comp {
            None => vec![None],
            Some((_, n)) => (0..n).map(Some).collect(),
        };
        for c in comps {
            let cname = c.map_or_else(|| last.clone(), |k| component_name(&last, k));
            let f = UserFunction {
                name: cname.clone(),
                arity,
                rust_path: placeholder(&cname),
                partials: vec![None; arity],
                eval: None,
            };
            let h = self.scope.cx.user_function(f).map_err(|e| core(p, e))?;
            if c.is_some() {
                self.externs.insert(
                    cname.clone(),
                    Extern {
                        component: c,
                        ..base.clone()
                    },
                );
            }
            if cname == fname {
                found = Some(h);
            }
            self.sites.functions.insert(cname, p.span_of_last());
        }
        self.externs.insert(last, base);
        found.ok_or_else(|| crate::diag::internal(p, "no component function").into())
    }
}

/// The span of a path's last segment.
trait LastSpan {
    fn span_of_last(&self) -> proc_macro2::Span;
}

impl LastSpan for syn::Path {
    fn span_of_last(&self) -> proc_macro2::Span {
        self.segments
            .last()
            .map_or_else(proc_macro2::Span::call_site, |s| s.ident.span())
    }
}
