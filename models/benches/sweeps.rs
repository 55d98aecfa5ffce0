//! The paper's Figures 5-7 (six sweeps, three models, 200 points per curve: 3600
//! critical speeds) and the bogie's three sweeps, each computed whole.

use criterion::{Criterion, criterion_group, criterion_main};
use models::figures::{BOGIE_SWEEPS, bogie_figure, paper_figures};
use std::hint::black_box;

fn sweeps(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweeps");
    g.sample_size(20);
    g.bench_function("figures_5_7_all_200_points", |b| {
        b.iter(|| black_box(paper_figures(black_box(200)).unwrap()))
    });
    g.bench_function("bogie_sweeps_all_200_points", |b| {
        b.iter(|| {
            for s in &BOGIE_SWEEPS {
                black_box(bogie_figure(s, black_box(200)).unwrap());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, sweeps);
criterion_main!(benches);
