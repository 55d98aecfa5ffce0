//! 100 000-node expressions through every operation, without overflowing the stack.
//!
//! Two shapes: a chain `sin(y + sin(y + ... sin(x)))` nested 100 000 deep, and a sum of
//! 100 000 distinct terms. Sizes are checked so the operations cannot silently skip
//! work; the emitted Rust must stay linear in the DAG size.

use kane_core::{Context, Id, Orders, Role, Symbol};
use quote::quote;

const N: usize = 100_000;

fn chain(cx: &mut Context, x: Id, y: Id) -> Id {
    let mut e = x;
    for _ in 0..N {
        let s = cx.add(y, e);
        e = cx.sin(s);
    }
    e
}

fn wide_sum(cx: &mut Context, x: Id, params: &[Id]) -> Id {
    // sum_k c_k * x^(k mod 3 + 1) * p_k: 100 000 distinct terms.
    let terms: Vec<Id> = (0..N)
        .map(|k| {
            let c = cx.int(k as i64 + 1);
            let xp = cx.pow(x, (k % 3 + 1) as i32).unwrap();
            cx.product([c, xp, params[k]])
        })
        .collect();
    cx.sum(terms)
}

fn symbols(cx: &mut Context) -> (Symbol, Symbol, Id, Id) {
    let xs = cx.symbol("x", Role::Coordinate).unwrap();
    let ys = cx.symbol("y", Role::Parameter).unwrap();
    (xs, ys, cx.sym(xs), cx.sym(ys))
}

fn emit_is_linear(cx: &Context, root: Id) -> usize {
    let code = cx.to_rust(&[root], &|_| quote! { v }).unwrap();
    let tokens = code.bindings.into_iter().count();
    // Each node costs a bounded number of tokens (name, operator, call, ...).
    assert!(
        tokens < 40 * code.dag_nodes,
        "{tokens} tokens for {} nodes",
        code.dag_nodes
    );
    code.temporaries
}

#[test]
fn deep_chain_goes_through_every_operation() {
    let mut cx = Context::new();
    let (xs, _ys, x, y) = symbols(&mut cx);
    let e = chain(&mut cx, x, y);
    assert!(cx.dag_size(&[e]) >= 2 * N);

    let d = cx.diff(e, xs).unwrap();
    assert!(cx.dag_size(&[d]) > 2 * N);

    let z = cx.parameter("z").unwrap();
    let s = cx.subs(e, &[(x, z)]).unwrap();
    assert!(cx.free_symbols(&[s]).contains(&cx.lookup("z").unwrap()));
    assert!(!cx.free_symbols(&[s]).contains(&xs));

    let t = cx.truncate(e, &Orders::new().group("x", 1, &[xs])).unwrap();
    assert!(cx.dag_size(&[t]) > N);

    let ex = cx.expand(e).unwrap();
    assert!(cx.dag_size(&[ex]) >= 2 * N);

    let text = cx.to_text(e);
    assert_eq!(text.matches("sin(").count(), N);

    // A chain of single-use nodes is cut into `let`s every few levels.
    assert!(emit_is_linear(&cx, d) > N / 10);

    // Numerically: the chain at y = 0 is sin applied N times to x.
    let v = cx
        .eval(e, &|s| Some(if s == xs { 0.5 } else { 0.0 }))
        .unwrap();
    let mut r = 0.5f64;
    for _ in 0..N {
        r = r.sin();
    }
    assert!((v - r).abs() < 1e-12);
}

#[test]
fn wide_sum_goes_through_every_operation() {
    let mut cx = Context::new();
    let (xs, _ys, x, _y) = symbols(&mut cx);
    let params: Vec<Id> = (0..N)
        .map(|k| cx.parameter(&format!("p{k}")).unwrap())
        .collect();
    let e = wide_sum(&mut cx, x, &params);
    assert!(cx.dag_size(&[e]) > 2 * N);

    let d = cx.diff(e, xs).unwrap();
    assert!(cx.dag_size(&[d]) > N);

    let two = cx.int(2);
    let s = cx.subs(e, &[(x, two)]).unwrap();
    assert!(!cx.free_symbols(&[s]).contains(&xs));

    // First order in x keeps exactly the terms with x^1: every third one.
    let t = cx.truncate(e, &Orders::new().group("x", 1, &[xs])).unwrap();
    let c1 = cx.coefficient(t, xs, 1).unwrap();
    assert_eq!(cx.dag_size(&[c1]), 1 + N.div_ceil(3));
    assert_eq!(cx.coefficient(t, xs, 2).unwrap(), cx.zero());

    let ex = cx.expand(e).unwrap();
    assert_eq!(ex, e, "an expanded sum of monomials is its own expansion");

    emit_is_linear(&cx, e);
}
