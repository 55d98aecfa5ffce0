//! The critical-speed searches on a 4-state railway wheelset (Tu 2020, eq. (93) with
//! the errata the engine found: the matrices `kane::model!` generates), by each route,
//! and the pieces one evaluation of the stability margin is made of.

use criterion::{Criterion, criterion_group, criterion_main};
use kane_core::analysis::{
    CriticalSpeedOptions, DMatrix, characteristic_polynomial, critical_speed, critical_speed_routh,
    eigenvalues, routh_stable, spectral_scale,
};
use std::hint::black_box;

/// The wheelset's state matrix `[[0, I], [-M^-1 K, -M^-1 C]]` at forward speed `v`.
fn wheelset(v: f64) -> DMatrix<f64> {
    let (a, r0, lambda, m, i1, i2) = (0.7176, 0.533, 0.05, 1800.0, 625.7, 133.92);
    let (f11, f12, f22, f33) = (6.728e6, 1200.0, 1000.0, 6.728e6);
    let (k_x, c_x, k_y, c_y, w_a) = (8.67e4, 2.1e4, 8.67e4, 2.1e4, 38492.4);
    let (k_psi, c_psi) = (2.0 * k_x, 2.0 * c_x);
    let g = 1.0 + lambda / a * r0;
    let c = [
        2.0 / v * (f22 + a * a * f33) + c_psi,
        -2.0 * f12 / v * g + lambda * v / (a * r0) * i2,
        2.0 * f12 / v * g - lambda * v / (a * r0) * i2,
        2.0 * f11 / v * (g + lambda * r0 / a) + 2.0 * c_y,
    ];
    let k = [
        2.0 * f12 + k_psi - a * lambda * w_a,
        2.0 * lambda * a / r0 * f33,
        -2.0 * f11 * g,
        2.0 * k_y + lambda / a * w_a,
    ];
    let mass = [i1, m];
    let mut s = DMatrix::zeros(4, 4);
    s[(0, 2)] = 1.0;
    s[(1, 3)] = 1.0;
    for i in 0..2 {
        for j in 0..2 {
            s[(2 + i, j)] = -k[2 * i + j] / mass[i];
            s[(2 + i, 2 + j)] = -c[2 * i + j] / mass[i];
        }
    }
    s
}

fn bench(c: &mut Criterion) {
    let opts = CriticalSpeedOptions::default();
    let at = |v: f64| Ok(wheelset(v));
    let x = critical_speed(at, 5.0, 150.0, &opts).unwrap();
    let y = critical_speed_routh(at, 5.0, 150.0, &opts).unwrap();
    println!(
        "critical speed: {:.4} km/h by eigenvalues, {:.4} km/h by Routh-Hurwitz",
        x.speed * 3.6,
        y.speed * 3.6
    );
    let a = wheelset(46.0);
    let mut g = c.benchmark_group("critical_speed_pieces");
    g.bench_function("state_matrix", |b| {
        b.iter(|| black_box(wheelset(black_box(46.0))))
    });
    g.bench_function("eigenvalues", |b| {
        b.iter(|| black_box(eigenvalues(black_box(&a))))
    });
    g.bench_function("spectral_scale", |b| {
        b.iter(|| black_box(spectral_scale(black_box(&a))))
    });
    g.bench_function("characteristic_polynomial", |b| {
        b.iter(|| black_box(characteristic_polynomial(black_box(&a))))
    });
    let p = characteristic_polynomial(&a).unwrap();
    g.bench_function("routh_stable", |b| {
        b.iter(|| black_box(routh_stable(black_box(&p), 1e-8)))
    });
    g.finish();
    let mut g = c.benchmark_group("critical_speed_4x4");
    g.bench_function("eigenvalues", |b| {
        b.iter(|| black_box(critical_speed(at, 5.0, 150.0, &opts).unwrap()))
    });
    g.bench_function("routh_hurwitz", |b| {
        b.iter(|| black_box(critical_speed_routh(at, 5.0, 150.0, &opts).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
