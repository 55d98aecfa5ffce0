//! Rust code generation with common-subexpression elimination.
//!
//! Every DAG node used more than once becomes one `let`; single-use nodes are inlined
//! into their parent up to a bounded nesting depth (deeper chains are cut into `let`s
//! too), so the emitted code is linear in the DAG size and never deeply nested.

use crate::node::Node;
use crate::{Context, Id, Result, Symbol};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use rustc_hash::FxHashMap;

/// Deepest nesting of inlined single-use subexpressions before a `let` is cut.
const MAX_INLINE_DEPTH: u32 = 6;

/// Generated Rust for a set of expressions.
#[derive(Clone, Debug)]
pub struct RustCode {
    /// `let` statements, in dependency order, to place before the outputs are used.
    pub bindings: TokenStream,
    /// One `f64` expression per input expression.
    pub outputs: Vec<TokenStream>,
    /// Number of `let` temporaries.
    pub temporaries: usize,
    /// Floating-point operations in the emitted code (+, -, *, /, powi, sqrt, sin, ...).
    pub operations: usize,
    /// DAG nodes of the input expressions.
    pub dag_nodes: usize,
}

#[derive(Clone, Copy, PartialEq, PartialOrd)]
enum Prec {
    Sum,
    Prod,
    Atom,
}

struct Emitted {
    tokens: TokenStream,
    prec: Prec,
    depth: u32,
}

impl Context {
    /// Emit Rust for `exprs`. `symbol` gives the tokens for each symbol's `f64` value
    /// (an atomic expression such as `p.a` or `x[3]`). Subexpressions made only of
    /// numbers are folded to literals.
    pub fn to_rust(
        &self,
        exprs: &[Id],
        symbol: &dyn Fn(Symbol) -> TokenStream,
    ) -> Result<RustCode> {
        for &e in exprs {
            self.check(e)?;
        }
        let order = self.topo_order(exprs);
        let mut uses: FxHashMap<Id, u32> = FxHashMap::default();
        for &id in &order {
            for c in self.nodes[id.index()].node.children() {
                *uses.entry(c).or_default() += 1;
            }
        }
        for &e in exprs {
            *uses.entry(e).or_default() += 1;
        }
        let mut constant: FxHashMap<Id, f64> = FxHashMap::default();
        let mut emitted: FxHashMap<Id, Emitted> = FxHashMap::default();
        let mut names: FxHashMap<Id, Ident> = FxHashMap::default();
        let mut taken: rustc_hash::FxHashSet<String> = Default::default();
        let mut bindings = TokenStream::new();
        let mut temporaries = 0usize;
        let mut operations = 0usize;
        for &id in &order {
            if let Some(v) = self.fold_constant(id, &constant) {
                constant.insert(id, v);
                continue;
            }
            let e = self.emit_node(id, symbol, &constant, &names, &mut emitted, &mut operations);
            let hoist = !matches!(self.nodes[id.index()].node, Node::Sym(_))
                && (uses[&id] > 1 || e.depth >= MAX_INLINE_DEPTH);
            if hoist {
                let name = self.temp_name(id, temporaries, &mut taken);
                let tokens = e.tokens;
                bindings.extend(quote! { let #name = #tokens; });
                names.insert(id, name);
                temporaries += 1;
            } else {
                emitted.insert(id, e);
            }
        }
        let mut outputs = Vec::with_capacity(exprs.len());
        for &e in exprs {
            outputs.push(match (constant.get(&e), names.get(&e)) {
                (Some(v), _) => literal(*v),
                (None, Some(n)) => quote! { #n },
                _ => match emitted.get(&e) {
                    Some(em) => em.tokens.clone(),
                    None => symbol_tokens(self, e, symbol),
                },
            });
        }
        Ok(RustCode {
            bindings,
            outputs,
            temporaries,
            operations,
            dag_nodes: order.len(),
        })
    }

    fn fold_constant(&self, id: Id, constant: &FxHashMap<Id, f64>) -> Option<f64> {
        let c = |x: &Id| constant.get(x).copied();
        Some(match &self.nodes[id.index()].node {
            Node::Num(r) => r.to_f64(),
            Node::Sym(_) => return None,
            Node::Add { constant: k, terms } => {
                let mut acc = k.to_f64();
                for (t, q) in terms.iter() {
                    acc += q.to_f64() * c(t)?;
                }
                acc
            }
            Node::Mul { coeff, factors } => {
                let mut acc = coeff.to_f64();
                for (b, e) in factors.iter() {
                    acc *= c(b)?.powi(*e);
                }
                acc
            }
            Node::Sin(a) => c(a)?.sin(),
            Node::Cos(a) => c(a)?.cos(),
            Node::Tan(a) => c(a)?.tan(),
            Node::Sqrt(a) => c(a)?.sqrt(),
        })
    }

    fn temp_name(
        &self,
        id: Id,
        counter: usize,
        taken: &mut rustc_hash::FxHashSet<String>,
    ) -> Ident {
        let readable = match &self.nodes[id.index()].node {
            Node::Sin(a) | Node::Cos(a) | Node::Tan(a) | Node::Sqrt(a) => {
                let f = match &self.nodes[id.index()].node {
                    Node::Sin(_) => "sin",
                    Node::Cos(_) => "cos",
                    Node::Tan(_) => "tan",
                    _ => "sqrt",
                };
                match &self.nodes[a.index()].node {
                    Node::Sym(s) => Some(format!("{f}_{}", identifier(self.name(*s)))),
                    _ => None,
                }
            }
            _ => None,
        };
        let name = match readable {
            Some(n) if !taken.contains(&n) => n,
            _ => format!("t{counter}"),
        };
        taken.insert(name.clone());
        Ident::new(&name, Span::call_site())
    }

    fn emit_node(
        &self,
        id: Id,
        symbol: &dyn Fn(Symbol) -> TokenStream,
        constant: &FxHashMap<Id, f64>,
        names: &FxHashMap<Id, Ident>,
        emitted: &mut FxHashMap<Id, Emitted>,
        ops: &mut usize,
    ) -> Emitted {
        // A child as an operand needing at least `need`, and its inline depth.
        let mut child = |c: Id, need: Prec| -> (TokenStream, u32) {
            let (t, p, d) = if let Some(v) = constant.get(&c) {
                let p = if *v < 0.0 || !v.is_finite() {
                    Prec::Prod
                } else {
                    Prec::Atom
                };
                (literal(*v), p, 0)
            } else if let Some(n) = names.get(&c) {
                (quote! { #n }, Prec::Atom, 0)
            } else if let Some(e) = emitted.remove(&c) {
                (e.tokens, e.prec, e.depth)
            } else {
                (symbol_tokens(self, c, symbol), Prec::Atom, 0)
            };
            if p < need {
                (quote! { (#t) }, d)
            } else {
                (t, d)
            }
        };
        let node = &self.nodes[id.index()].node;
        match node {
            Node::Sym(s) => Emitted {
                tokens: symbol(*s),
                prec: Prec::Atom,
                depth: 0,
            },
            Node::Num(r) => Emitted {
                tokens: literal(r.to_f64()),
                prec: Prec::Atom,
                depth: 0,
            },
            Node::Add { constant: k, terms } => {
                let mut tokens = TokenStream::new();
                let mut depth = 0;
                for (i, (t, q)) in terms.iter().enumerate() {
                    let (ct, d) = child(*t, Prec::Prod);
                    depth = depth.max(d);
                    let neg = q.is_negative();
                    let mag = q.abs();
                    if i == 0 && neg {
                        tokens.extend(quote! { - });
                    } else if i > 0 {
                        *ops += 1;
                        tokens.extend(if neg {
                            quote! { - }
                        } else {
                            quote! { + }
                        });
                    }
                    if mag.is_one() {
                        tokens.extend(ct);
                    } else {
                        *ops += 1;
                        let l = literal(mag.to_f64());
                        tokens.extend(quote! { #l * #ct });
                    }
                }
                if !k.is_zero() {
                    *ops += 1;
                    let l = literal(k.abs().to_f64());
                    tokens.extend(if k.is_negative() {
                        quote! { - #l }
                    } else {
                        quote! { + #l }
                    });
                }
                Emitted {
                    tokens,
                    prec: Prec::Sum,
                    depth: depth + 1,
                }
            }
            Node::Mul { coeff, factors } => {
                let mut num = Vec::new();
                let mut den = Vec::new();
                let mut depth = 0;
                let mag = coeff.abs();
                if !mag.is_one() {
                    num.push(literal(mag.to_f64()));
                }
                for (b, e) in factors.iter() {
                    let single_atom = *e != 1 && *e != -1;
                    let need = if single_atom { Prec::Atom } else { Prec::Prod };
                    let (ct, d) = child(*b, need);
                    depth = depth.max(d);
                    let p = e.unsigned_abs();
                    let tok = if p == 1 {
                        ct
                    } else {
                        *ops += 1;
                        let lit = Literal::i32_unsuffixed(p as i32);
                        quote! { #ct.powi(#lit) }
                    };
                    if *e > 0 { num.push(tok) } else { den.push(tok) }
                }
                let single_den = den.len() == 1;
                let mut tokens = TokenStream::new();
                if coeff.is_negative() {
                    tokens.extend(quote! { - });
                }
                if num.is_empty() {
                    tokens.extend(quote! { 1.0 });
                }
                for (i, t) in num.into_iter().enumerate() {
                    if i > 0 {
                        *ops += 1;
                        tokens.extend(quote! { * });
                    }
                    tokens.extend(t);
                }
                if !den.is_empty() {
                    *ops += den.len();
                    let mut d = TokenStream::new();
                    for (i, t) in den.into_iter().enumerate() {
                        if i > 0 {
                            d.extend(quote! { * });
                        }
                        d.extend(t);
                    }
                    // A single atomic denominator needs no parentheses; any product does.
                    let atomic = single_den
                        && factors.iter().filter(|f| f.1 < 0).all(|f| {
                            f.1 != -1 || {
                                let c = f.0;
                                constant.get(&c).is_some_and(|v| *v >= 0.0)
                                    || names.contains_key(&c)
                                    || matches!(
                                        self.nodes[c.index()].node,
                                        Node::Sym(_)
                                            | Node::Sin(_)
                                            | Node::Cos(_)
                                            | Node::Tan(_)
                                            | Node::Sqrt(_)
                                    )
                            }
                        });
                    if atomic {
                        tokens.extend(quote! { / #d });
                    } else {
                        tokens.extend(quote! { / (#d) });
                    }
                }
                let prec = if !coeff.is_negative()
                    && mag.is_one()
                    && factors.len() == 1
                    && factors[0].1 > 1
                {
                    Prec::Atom
                } else {
                    Prec::Prod
                };
                Emitted {
                    tokens,
                    prec,
                    depth: depth + 1,
                }
            }
            Node::Sin(a) | Node::Cos(a) | Node::Tan(a) | Node::Sqrt(a) => {
                let (ct, d) = child(*a, Prec::Atom);
                *ops += 1;
                let tokens = match node {
                    Node::Sin(_) => quote! { #ct.sin() },
                    Node::Cos(_) => quote! { #ct.cos() },
                    Node::Tan(_) => quote! { #ct.tan() },
                    _ => quote! { #ct.sqrt() },
                };
                Emitted {
                    tokens,
                    prec: Prec::Atom,
                    depth: d + 1,
                }
            }
        }
    }
}

fn symbol_tokens(ctx: &Context, id: Id, symbol: &dyn Fn(Symbol) -> TokenStream) -> TokenStream {
    match ctx.node(id) {
        Node::Sym(s) => symbol(*s),
        _ => quote! { f64::NAN },
    }
}

/// An `f64` literal; non-finite values become `f64::INFINITY` and friends.
fn literal(v: f64) -> TokenStream {
    if v.is_nan() {
        quote! { f64::NAN }
    } else if v == f64::INFINITY {
        quote! { f64::INFINITY }
    } else if v == f64::NEG_INFINITY {
        quote! { f64::NEG_INFINITY }
    } else if v < 0.0 {
        let l = Literal::f64_unsuffixed(-v);
        quote! { -#l }
    } else {
        let l = Literal::f64_unsuffixed(v);
        quote! { #l }
    }
}

/// A valid Rust identifier fragment from a symbol name (`u3'` -> `u3_d`).
pub fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| match c {
            '\'' => 'd',
            c if c.is_ascii_alphanumeric() || c == '_' => c,
            _ => '_',
        })
        .collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) || s.is_empty() {
        s.insert(0, '_');
    }
    s
}
