//! Engine benchmarks on expressions of at least 100 000 nodes: building,
//! differentiating, truncating, and CSE + printing as Rust.
//!
//! Two shapes: `wide` (a sum of 25 000 mechanics-like terms `p_k sin(x + q_k) cos(y)`,
//! ~100 000 nodes) and `deep` (a chain `sin(y + sin(y + ...))` 50 000 levels deep,
//! 100 000 nodes). Node counts are printed once so the README can quote them.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane_core::{Context, Id, Orders, Role, Symbol};
use quote::quote;
use std::hint::black_box;

struct Built {
    cx: Context,
    root: Id,
    x: Symbol,
}

fn build_wide(terms: usize) -> Built {
    let mut cx = Context::new();
    let xs = cx.symbol("x", Role::Coordinate).unwrap();
    let ys = cx.symbol("y", Role::Coordinate).unwrap();
    let (x, y) = (cx.sym(xs), cx.sym(ys));
    let cy = cx.cos(y);
    let parts: Vec<Id> = (0..terms)
        .map(|k| {
            let p = cx.parameter(&format!("p{k}")).unwrap();
            let q = cx.parameter(&format!("q{k}")).unwrap();
            let arg = cx.add(x, q);
            let s = cx.sin(arg);
            cx.product([p, s, cy])
        })
        .collect();
    let root = cx.sum(parts);
    Built { cx, root, x: xs }
}

fn build_deep(levels: usize) -> Built {
    let mut cx = Context::new();
    let xs = cx.symbol("x", Role::Coordinate).unwrap();
    let y = cx.parameter("y").unwrap();
    let mut e = cx.sym(xs);
    for _ in 0..levels {
        let s = cx.add(y, e);
        e = cx.sin(s);
    }
    Built { cx, root: e, x: xs }
}

fn report(name: &str, b: &mut Built) {
    let nodes = b.cx.dag_size(&[b.root]);
    let before = b.cx.len();
    let d = b.cx.diff(b.root, b.x).unwrap();
    let after_diff = b.cx.len();
    let t =
        b.cx.truncate(b.root, &Orders::new().group("x", 1, &[b.x]))
            .unwrap();
    let after_trunc = b.cx.len();
    let code = b.cx.to_rust_source(&[b.root], &|_| "v".into()).unwrap();
    eprintln!(
        "[{name}] nodes: expr {nodes}, derivative {} ({} created), truncated {} ({} created); \
         rust: {} lets, {} ops",
        b.cx.dag_size(&[d]),
        after_diff - before,
        b.cx.dag_size(&[t]),
        after_trunc - after_diff,
        code.temporaries,
        code.operations
    );
}

fn engine(c: &mut Criterion) {
    type Shape = (&'static str, fn(usize) -> Built, usize);
    let shapes: [Shape; 2] = [("wide", build_wide, 25_000), ("deep", build_deep, 50_000)];
    for (name, build, size) in shapes {
        let mut b = build(size);
        report(name, &mut b);
        let mut g = c.benchmark_group(name);
        g.sample_size(10);
        // The context is dropped outside the timed region: this measures building.
        g.bench_function("build", |bench| bench.iter_with_large_drop(|| build(size)));
        g.bench_function("diff", |bench| {
            bench.iter_batched_ref(
                || build(size),
                |b| black_box(b.cx.diff(b.root, b.x).unwrap()),
                criterion::BatchSize::LargeInput,
            )
        });
        g.bench_function("truncate", |bench| {
            bench.iter_batched_ref(
                || build(size),
                |b| {
                    let o = Orders::new().group("x", 1, &[b.x]);
                    black_box(b.cx.truncate(b.root, &o).unwrap())
                },
                criterion::BatchSize::LargeInput,
            )
        });
        g.bench_function("rust_cse", |bench| {
            bench.iter(|| {
                let code = b.cx.to_rust_source(&[b.root], &|_| "v".into()).unwrap();
                black_box(code.bindings.len())
            })
        });
        g.bench_function("rust_tokens", |bench| {
            bench.iter(|| {
                let code = b.cx.to_rust(&[b.root], &|_| quote! { v }).unwrap();
                black_box(code.temporaries)
            })
        });
        g.finish();
    }
}

/// The same operations at a quarter, half and all of the size: the growth with size
/// (linear, if the engine is right) is read off these.
fn scaling(c: &mut Criterion) {
    type Shape = (&'static str, fn(usize) -> Built, usize);
    let shapes: [Shape; 2] = [("wide", build_wide, 25_000), ("deep", build_deep, 50_000)];
    for (name, build, full) in shapes {
        let mut g = c.benchmark_group(format!("scaling_{name}"));
        g.sample_size(10);
        for size in [full / 4, full / 2, full] {
            let nodes = {
                let b = build(size);
                b.cx.dag_size(&[b.root])
            };
            g.bench_with_input(BenchmarkId::new("diff", nodes), &size, |bench, &n| {
                bench.iter_batched_ref(
                    || build(n),
                    |b| black_box(b.cx.diff(b.root, b.x).unwrap()),
                    criterion::BatchSize::LargeInput,
                )
            });
            g.bench_with_input(BenchmarkId::new("truncate", nodes), &size, |bench, &n| {
                bench.iter_batched_ref(
                    || build(n),
                    |b| {
                        let o = Orders::new().group("x", 1, &[b.x]);
                        black_box(b.cx.truncate(b.root, &o).unwrap())
                    },
                    criterion::BatchSize::LargeInput,
                )
            });
        }
        g.finish();
    }
}

criterion_group!(benches, engine, scaling);
criterion_main!(benches);
