//! The certified stability analysis against closed forms and a brute-force scan: every
//! crossing found, none invented, wrong degree claims caught, marginal cases sampled
//! and said so.

use kane_core::analysis::{
    AnalysisError, CriticalSpeedOptions, DMatrix, Direction, Route, Stability, StabilityOptions,
    Tolerance, critical_speed, eigenvalues, spectral_scale, stability,
};

type R = Result<DMatrix<f64>, AnalysisError>;

/// `x'' + c(v) x' + k(v) x = 0`.
fn oscillator(c: impl Fn(f64) -> f64, k: impl Fn(f64) -> f64) -> impl Fn(f64) -> R {
    move |v| Ok(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k(v), -c(v)]))
}

fn speeds(s: &Stability) -> Vec<f64> {
    s.changes.iter().map(|c| c.crossing.speed).collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn every_root_of_the_damping_is_a_hopf_crossing() {
    // c(v) = (v - 1.5)(v - 2)(v - 7)/10, k = 4: a pair crosses at each root of c.
    let a = oscillator(|v| (v - 1.5) * (v - 2.0) * (v - 7.0) / 10.0, |_| 4.0);
    let s = stability(&a, Some((0, 3)), 1.0, 10.0, &StabilityOptions::default()).unwrap();
    assert!(s.certified(), "{:?}", s.uncertified);
    let got = speeds(&s);
    assert_eq!(got.len(), 3, "{got:?}");
    // The crossings of the threshold 1e-10 * scale lie within about 1e-9 of the roots
    // of c.
    for (g, w) in got.iter().zip([1.5, 2.0, 7.0]) {
        assert!(close(*g, w, 1e-8), "{got:?} {:?}", s.changes);
    }
    // Stable (c > 0) on (1.5, 2) and above 7.
    let counts: Vec<usize> = s.windows.iter().map(|w| w.unstable_roots).collect();
    assert_eq!(counts, [2, 0, 2, 0]);
    for c in &s.changes {
        assert!(close(
            c.crossing.frequency_hz,
            2.0 / (2.0 * std::f64::consts::PI),
            1e-6
        ));
        let (lo, hi) = c.certified_bracket.unwrap();
        assert!(lo <= c.crossing.speed && c.crossing.speed <= hi);
        assert!(hi - lo <= 1e-3 * hi, "{lo} {hi}");
    }
    assert!(close(s.critical_speed().unwrap().speed, 2.0, 1e-8));
    assert_eq!(
        s.first_change().unwrap().direction,
        Direction::BecomesStable
    );
}

#[test]
fn a_real_root_through_zero_is_a_divergence_with_zero_frequency() {
    // k(v) = (v - 3)(v - 5): a real root grows between 3 and 5.
    let a = oscillator(|_| 1.0, |v| (v - 3.0) * (v - 5.0));
    let s = stability(&a, Some((0, 2)), 1.0, 8.0, &StabilityOptions::default()).unwrap();
    let got = speeds(&s);
    assert_eq!(got.len(), 2, "{got:?}");
    assert!(
        close(got[0], 3.0, 1e-9) && close(got[1], 5.0, 1e-8),
        "{got:?}"
    );
    assert_eq!(s.changes[0].unstable_roots, (0, 1));
    assert_eq!(s.changes[0].crossing.frequency_hz, 0.0);
    assert!(s.certified());
}

#[test]
fn a_window_narrower_than_the_sample_spacing_is_found() {
    // Unstable only on (4.2, 4.2004): far narrower than the 16-sample scan's spacing
    // of 0.6 on [1, 10], and with no hint in the margin's curvature there.
    let c = |v: f64| (v - 4.2) * (v - 4.2004) * 1e3 + 0.0;
    let a = oscillator(c, |_| 1.0);
    let sampled = critical_speed(&a, 1.0, 10.0, &CriticalSpeedOptions::default());
    assert!(
        matches!(sampled, Err(AnalysisError::NoCrossing { .. })),
        "{sampled:?}"
    );
    let s = stability(&a, Some((0, 2)), 1.0, 10.0, &StabilityOptions::default()).unwrap();
    let got = speeds(&s);
    assert_eq!(got.len(), 2, "{got:?}");
    assert!(
        close(got[0], 4.2, 1e-9) && close(got[1], 4.2004, 1e-8),
        "{got:?}"
    );
    assert!(close(s.critical_speed().unwrap().speed, 4.2, 1e-8));
}

/// Two oscillators, of 1 and 3 rad/s, whose dampings `2 - v` and `second - v` vanish
/// at 2 and at `second`.
fn two_oscillators(v: f64, second: f64) -> R {
    let mut m = DMatrix::zeros(4, 4);
    m[(0, 1)] = 1.0;
    m[(1, 0)] = -1.0;
    m[(1, 1)] = v - 2.0;
    m[(2, 3)] = 1.0;
    m[(3, 2)] = -9.0;
    m[(3, 3)] = v - second;
    Ok(m)
}

#[test]
fn two_modes_crossing_close_together_are_told_apart() {
    // Two oscillators whose damping vanishes at 2 and at 2.01: 0 -> 2 -> 4 roots.
    let a = |v: f64| two_oscillators(v, 2.01);
    let s = stability(&a, Some((0, 2)), 1.0, 3.0, &StabilityOptions::default()).unwrap();
    let roots: Vec<(usize, usize)> = s.changes.iter().map(|c| c.unstable_roots).collect();
    assert_eq!(roots, [(0, 2), (2, 4)]);
    assert!(close(speeds(&s)[1], 2.01, 1e-8));
    // The second crossing's frequency is the second oscillator's, 3 rad/s.
    let f = s.changes[1].crossing.frequency_hz * 2.0 * std::f64::consts::PI;
    assert!(close(f, 3.0, 1e-6), "{f}");
    assert_eq!(s.changes[1].crossing.direction, Direction::BecomesUnstable);
}

#[test]
fn both_routes_agree_with_the_sampled_searches_on_a_single_crossing() {
    let a = oscillator(|v| 1.0 - v, |_| 4.0);
    for route in [Route::Eigenvalues, Route::Routh] {
        let opts = StabilityOptions {
            route,
            ..StabilityOptions::default()
        };
        let s = stability(&a, Some((0, 1)), 0.5, 2.0, &opts).unwrap();
        let c = s.critical_speed().unwrap();
        let old = critical_speed(&a, 0.5, 2.0, &CriticalSpeedOptions::default()).unwrap();
        assert!(close(c.speed, old.speed, 1e-9), "{route:?}");
        assert!(close(c.frequency_hz, old.frequency_hz, 1e-6), "{route:?}");
    }
}

#[test]
fn a_wrong_degree_claim_is_caught() {
    let a = oscillator(|v| (v - 1.5) * (v - 2.0) * (v - 7.0), |_| 4.0);
    let e = stability(&a, Some((0, 1)), 1.0, 10.0, &StabilityOptions::default()).unwrap_err();
    assert!(
        matches!(e, AnalysisError::SpeedDegrees { lo: 0, hi: 1, .. }),
        "{e}"
    );
    // A wider claim than needed is fine.
    let s = stability(&a, Some((-2, 5)), 1.0, 10.0, &StabilityOptions::default()).unwrap();
    assert_eq!(s.changes.len(), 3);
}

#[test]
fn without_degrees_the_range_is_sampled_and_reported_uncertified() {
    let a = oscillator(|v| (v - 1.5) * (v - 2.0) * (v - 7.0) / 10.0, |_| 4.0);
    let s = stability(&a, None, 1.0, 10.0, &StabilityOptions::default()).unwrap();
    assert_eq!(s.uncertified, [(1.0, 10.0)]);
    assert!(!s.certified());
    assert_eq!(s.changes.len(), 3);
    assert!(s.changes.iter().all(|c| c.certified_bracket.is_none()));
}

#[test]
fn a_conservative_system_is_sampled_where_its_roots_sit_on_the_axis() {
    // x'' + (v^2 - 1) x = 0: a real root grows below 1; above, x oscillates forever
    // (roots on the imaginary axis), which no exclusion separates from the threshold.
    let a = oscillator(|_| 0.0, |v| v * v - 1.0);
    let s = stability(&a, Some((0, 2)), 0.5, 2.0, &StabilityOptions::default()).unwrap();
    assert_eq!(s.changes.len(), 1);
    let c = &s.changes[0];
    assert_eq!(c.unstable_roots, (1, 0));
    assert!(close(c.crossing.speed, 1.0, 1e-8));
    assert!(!s.certified());
    // The uncertified part covers the marginal speeds above 1.
    assert!(s.uncertified.iter().any(|&(lo, hi)| lo <= 1.5 && hi >= 1.5));
    assert!(matches!(
        s.critical_speed(),
        Err(AnalysisError::NoCrossing { .. })
    ));
}

#[test]
fn bad_ranges_and_options_are_typed_errors() {
    let a = oscillator(|v| 1.0 - v, |_| 4.0);
    let d = StabilityOptions::default();
    assert!(matches!(
        stability(&a, Some((0, 1)), 0.0, 2.0, &d),
        Err(AnalysisError::NonPositiveSpeed { .. })
    ));
    assert!(matches!(
        stability(&a, Some((0, 1)), 2.0, 1.0, &d),
        Err(AnalysisError::BadInterval { .. })
    ));
    let bad = StabilityOptions {
        bracket_rel: 0.0,
        ..d
    };
    assert!(matches!(
        stability(&a, Some((0, 1)), 0.5, 2.0, &bad),
        Err(AnalysisError::InvalidOption { .. })
    ));
    assert!(matches!(
        stability(&a, Some((0, 300)), 0.5, 2.0, &d),
        Err(AnalysisError::InvalidOption { .. })
    ));
}

/// A small deterministic generator (xorshift), so the random systems are the same on
/// every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        // Sum of uniforms: enough for test matrices.
        (0..4).map(|_| self.next()).sum::<f64>() - 2.0
    }
}

/// Roots above the threshold (the verdict's), by the eigenvalues.
fn count(a: &DMatrix<f64>) -> usize {
    let sigma = Tolerance::default().threshold(spectral_scale(a).unwrap());
    eigenvalues(a)
        .unwrap()
        .iter()
        .filter(|z| z.re > sigma)
        .count()
}

#[test]
fn random_laurent_systems_agree_with_a_brute_force_scan() {
    // x'' + (C0 + C1 / v + v G) x' + (K0 + v K1) x = 0 with random C0, C1, K0, K1
    // (near-stable) and skew G: every entry has exponents -1 to 1, so the
    // characteristic polynomial's coefficients have -n to n for n coordinates.
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut crossings, mut systems) = (0, 0);
    for case in 0..60 {
        let n = 2 + case % 2;
        let mut mats: Vec<DMatrix<f64>> = (0..4)
            .map(|_| DMatrix::from_fn(n, n, |_, _| rng.normal() * 0.5))
            .collect();
        for i in 0..n {
            mats[0][(i, i)] += 0.3;
            mats[2][(i, i)] += 3.0;
        }
        let g = DMatrix::from_fn(n, n, |_, _| rng.normal() * 0.2);
        let g = &g - g.transpose();
        let a = move |v: f64| -> R {
            let c = &mats[0] + &mats[1] / v + &g * v;
            let k = &mats[2] + &mats[3] * v;
            let mut a = DMatrix::zeros(2 * n, 2 * n);
            for i in 0..n {
                a[(i, n + i)] = 1.0;
                for j in 0..n {
                    a[(n + i, j)] = -k[(i, j)];
                    a[(n + i, n + j)] = -c[(i, j)];
                }
            }
            Ok(a)
        };
        let (lo, hi) = (0.2, 5.0);
        let n = i32::try_from(n).unwrap();
        let s = stability(&a, Some((-n, n)), lo, hi, &StabilityOptions::default()).unwrap();
        systems += 1;
        crossings += s.changes.len();
        // The brute force: 20 000 speeds; at each one not within 1e-6 of a reported
        // change, the window's count must be the eigenvalues' count.
        for i in 0..20_000 {
            let v = lo * (hi / lo).powf(i as f64 / 19_999.0);
            if s.changes
                .iter()
                .any(|c| (c.crossing.speed - v).abs() <= 1e-6 * v)
            {
                continue;
            }
            let w = s.windows.iter().find(|w| w.from <= v && v <= w.to).unwrap();
            assert_eq!(
                w.unstable_roots,
                count(&a(v).unwrap()),
                "case {case} at v = {v}: {:?}",
                s.changes
            );
        }
    }
    assert_eq!(systems, 60);
    // The random systems do cross (the test would be empty otherwise).
    assert!(crossings >= 20, "{crossings}");
}

/// The companion matrix of `s^4 + a1 s^3 + a2 s^2 + a3 s + a4`.
fn companion(a: [f64; 4]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(4, 4);
    for i in 0..3 {
        m[(i, i + 1)] = 1.0;
    }
    for (j, aj) in a.iter().enumerate() {
        m[(3, 3 - j)] = -aj;
    }
    m
}

#[test]
fn the_one_dimensional_guard_decides_a_quartic_without_boxes() {
    // s^4 + s^3 + 3 s^2 + v s + 1: Δ3 = a1 a2 a3 - a3^2 - a1^2 a4 = 3 v - v^2 - 1, zero
    // at v = (3 ± √5) / 2; stable between. The Hurwitz guard alone decides every
    // speed (no exclusion box).
    let a = |v: f64| -> R { Ok(companion([1.0, 3.0, v, 1.0])) };
    let s = stability(a, Some((0, 1)), 0.1, 5.0, &StabilityOptions::default()).unwrap();
    assert!(s.certified() && s.unresolved.is_empty(), "{s:?}");
    assert_eq!(s.boxes, 0);
    let v = speeds(&s);
    let want = [(3.0 - 5f64.sqrt()) / 2.0, (3.0 + 5f64.sqrt()) / 2.0];
    assert_eq!(v.len(), 2, "{v:?}");
    for (got, want) in v.iter().zip(want) {
        assert!(close(*got, want, 1e-8), "{got} against {want}");
    }
    assert_eq!(s.changes[0].crossing.direction, Direction::BecomesStable);
    assert_eq!(s.changes[1].crossing.direction, Direction::BecomesUnstable);
    // The frequency at a crossing: ω^2 = a3 / a1 = v.
    let f = s.changes[1].crossing.frequency_hz * 2.0 * std::f64::consts::PI;
    assert!(close(f * f, want[1], 1e-6), "{f}");
    for c in &s.changes {
        let (b1, b2) = c.certified_bracket.unwrap();
        assert!(b1 <= c.crossing.speed && c.crossing.speed <= b2 && b2 - b1 <= 1e-6 * b2);
    }
}

#[test]
fn the_guard_finds_a_real_root_through_zero_and_a_crossing_by_a_pair() {
    // s^4 + 2 s^3 + 5 s^2 + 3 s + (2 - v) (v - 0.5): the constant coefficient changes
    // sign at v = 0.5 and v = 2 (a real root through zero), and Δ3 = 30 - 9 - 4 a4
    // vanishes where a4 = 21 / 4, which (2 - v)(v - 0.5) never reaches: two crossings.
    let a = |v: f64| -> R { Ok(companion([2.0, 5.0, 3.0, (2.0 - v) * (v - 0.5)])) };
    let s = stability(a, Some((0, 2)), 0.1, 4.0, &StabilityOptions::default()).unwrap();
    assert!(s.certified(), "{s:?}");
    assert_eq!(s.boxes, 0);
    let v = speeds(&s);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(close(v[0], 0.5, 1e-8) && close(v[1], 2.0, 1e-8), "{v:?}");
    for c in &s.changes {
        assert!(c.crossing.frequency_hz.abs() < 1e-6, "{c:?}");
    }
}

/// Two oscillators with nearly equal roots `a(v) ± 0.3i` and `a(v) + δ ± 0.3i` that
/// linger near the axis over the whole range, `a(v) = κ (v - 2)` with a slow
/// `κ`, coupled by a fixed similarity: the exclusion's products over the roots cancel,
/// the eigenvectors keep the two apart. Crossings at `v = 2` and `v = 2 - δ / κ`.
fn near_double_pair(kappa: f64, delta: f64) -> impl Fn(f64) -> R {
    move |v: f64| {
        let a1 = kappa * (v - 2.0);
        let a2 = a1 + delta;
        let w = 0.3;
        let d = DMatrix::from_row_slice(
            4,
            4,
            &[
                a1, -w, 0.0, 0.0, w, a1, 0.0, 0.0, 0.0, 0.0, a2, -w, 0.0, 0.0, w, a2,
            ],
        );
        let s = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 0.3, 0.2, 0.0, 0.0, 1.0, 0.5, 0.1, 0.2, 0.0, 1.0, 0.4, 0.0, 0.1, 0.0, 1.0,
            ],
        );
        let si = s.clone().try_inverse().expect("regular");
        Ok(&s * d * si)
    }
}

/// Every speed certified, and the pair's two crossings at their closed-form speeds,
/// destabilising, in certified brackets narrower than `1e-4` relative.
fn assert_pair_crossings(s: &Stability, kappa: f64, delta: f64) {
    assert!(s.certified() && s.unresolved.is_empty(), "{s:?}");
    let want = [2.0 - delta / kappa, 2.0];
    let got = speeds(s);
    assert_eq!(got.len(), 2, "{got:?}");
    for ((c, g), w) in s.changes.iter().zip(&got).zip(want) {
        assert!(close(*g, w, 1e-8), "{g} against {w}");
        let (lo, hi) = c.certified_bracket.expect("certified");
        assert!(lo <= w && w <= hi && hi - lo <= 1e-4 * hi, "[{lo}, {hi}]");
        assert_eq!(c.crossing.direction, Direction::BecomesUnstable);
    }
    assert_eq!(s.changes[0].unstable_roots, (0, 2));
    assert_eq!(s.changes[1].unstable_roots, (2, 4));
}

#[test]
fn nearly_equal_slow_roots_are_certified_by_their_eigenvectors() {
    // The threshold at zero itself, so that the crossings are where the closed form
    // puts them.
    // The root inclusion off: this is the eigenvector test's case.
    let exact = StabilityOptions {
        tolerance: Tolerance::Absolute(0.0),
        max_inclusion_tests: 0,
        ..StabilityOptions::default()
    };
    let without = StabilityOptions {
        max_eigen_tests: 0,
        ..exact
    };
    let width = |s: &Stability| -> f64 {
        s.changes
            .iter()
            .filter_map(|c| c.certified_bracket)
            .map(|(a, b)| b - a)
            .sum()
    };
    for (kappa, delta) in [(1e-7, 1e-8), (1e-6, 1e-9)] {
        let model = near_double_pair(kappa, delta);
        let s = stability(&model, Some((0, 4)), 1.0, 4.0, &exact).unwrap();
        assert!(s.eigen_tests > 0);
        assert_pair_crossings(&s, kappa, delta);
        // The exclusion alone leaves the pair in runs of brackets several times wider
        // (on the second case one run holding both crossings, a single change 0 -> 4).
        let alone = stability(&model, Some((0, 4)), 1.0, 4.0, &without).unwrap();
        assert_eq!(alone.eigen_tests, 0);
        assert!(
            width(&alone) > 4.0 * width(&s),
            "{} {}",
            width(&alone),
            width(&s)
        );
    }
}

#[test]
fn nearly_equal_slow_roots_are_certified_by_root_inclusion() {
    // The same pairs, now with the root inclusion before the exclusion: every speed
    // certified with the crossings at their closed-form speeds, in brackets as narrow
    // as the eigenvector test's, and about as many exclusion boxes as the exclusion
    // needs alone at most (none where the inclusion decides).
    let exact = StabilityOptions {
        tolerance: Tolerance::Absolute(0.0),
        ..StabilityOptions::default()
    };
    let alone = StabilityOptions {
        max_inclusion_tests: 0,
        max_eigen_tests: 0,
        ..exact
    };
    for (kappa, delta) in [(1e-7, 1e-8), (1e-6, 1e-9), (1e-3, 1e-6)] {
        let model = near_double_pair(kappa, delta);
        let s = stability(&model, Some((0, 4)), 1.0, 4.0, &exact).unwrap();
        assert!(s.inclusion_tests > 0);
        assert_pair_crossings(&s, kappa, delta);
        let boxes = stability(&model, Some((0, 4)), 1.0, 4.0, &alone)
            .unwrap()
            .boxes;
        // Where the inclusion is at its floor it hands the part on in two stretches
        // at most, so the exclusion does about the work it does alone.
        assert!(4 * s.boxes <= 5 * boxes, "{} > {boxes}", s.boxes);
    }
}

#[test]
fn crossings_narrowed_on_the_guard_agree_with_the_eigenvalue_search_in_their_brackets() {
    // Where the guard on the node polynomials decides a piece, each change between two
    // certified counts is narrowed on the guard itself, with a matrix at the bracket's
    // middle (its threshold) and the eigenvalues at its unstable end only. A second
    // path: the sampled eigenvalue search inside each certified bracket.
    let cubic = oscillator(|v| (v - 1.5) * (v - 2.0) * (v - 7.0) / 10.0, |_| 4.0);
    let real = oscillator(|_| 1.0, |v| (v - 3.0) * (v - 5.0));
    let quartic = |v: f64| -> R { Ok(companion([1.0, 3.0, v, 1.0])) };
    let two = |v: f64| two_oscillators(v, 2.5);
    // The last (0 -> 2 -> 4 roots) is left in part to the root inclusion: only its
    // changes are checked.
    type Case<'a> = (&'a dyn Fn(f64) -> R, (i32, i32), f64, f64, Option<usize>);
    let cases: [Case; 4] = [
        (&cubic, (0, 3), 1.0, 10.0, Some(4)),
        (&real, (0, 2), 1.0, 8.0, Some(3)),
        (&quartic, (0, 1), 0.1, 5.0, Some(2)),
        (&two, (0, 2), 1.0, 3.0, None),
    ];
    let opts = StabilityOptions::default();
    for (i, (a, deg, lo, hi, nodes)) in cases.into_iter().enumerate() {
        let s = stability(a, Some(deg), lo, hi, &opts).unwrap();
        assert!(s.certified() && s.unresolved.is_empty(), "case {i}: {s:?}");
        assert!(!s.changes.is_empty(), "case {i}");
        for c in &s.changes {
            let (b1, b2) = c.certified_bracket.unwrap();
            let (x1, x2) = c.crossing.bracket;
            assert!(b1 <= x1 && x2 <= b2, "case {i}: {c:?}");
            assert!(x2 - x1 <= opts.rel_tol * x2, "case {i}: {c:?}");
            // The eigenvalues' counts at the narrowed bracket's ends.
            let ends = (count(&a(x1).unwrap()), count(&a(x2).unwrap()));
            assert_eq!(ends, c.unstable_roots, "case {i}: {c:?}");
            // A change of the verdict: the eigenvalue search on the certified
            // bracket, from a little outside.
            if c.destabilises() || c.stabilises() {
                let (w1, w2) = (b1 * (1.0 - 1e-7), b2 * (1.0 + 1e-7));
                let e = critical_speed(a, w1, w2, &CriticalSpeedOptions::default()).unwrap();
                assert!(
                    close(c.crossing.speed, e.speed, 1e-9),
                    "case {i}: {c:?} {e:?}"
                );
                assert!(
                    close(c.crossing.frequency_hz, e.frequency_hz, 1e-6),
                    "case {i}"
                );
            }
            let up = c.unstable_roots.1 > c.unstable_roots.0;
            assert_eq!(up, c.crossing.direction == Direction::BecomesUnstable);
        }
        // One piece decided by the guard: its nodes and check speed, both ends, and
        // per change a matrix for the threshold and the eigenvalues at one end; none
        // at the brackets' other ends.
        if let Some(nodes) = nodes {
            assert_eq!((s.boxes, s.inclusion_tests), (0, 0), "case {i}");
            let most = nodes + 1 + 2 + 2 * s.changes.len();
            assert!(
                s.evaluations <= most,
                "case {i}: {} > {most}",
                s.evaluations
            );
        }
    }
}

#[test]
fn the_largest_real_parts_at_the_ends_are_the_closed_form_ones() {
    // x'' + c x' + 4 x = 0 with c = v - 3 on [1, 2]: stable throughout, the roots a
    // pair of real part -c/2 (|c| < 4), so 1 at v = 1 and 0.5 at v = 2 below zero.
    let a = oscillator(|v| 3.0 - v, |_| 4.0);
    let s = stability(&a, Some((0, 1)), 1.0, 2.0, &StabilityOptions::default()).unwrap();
    assert!(s.certified() && s.changes.is_empty());
    let (lo, hi) = s.max_real().unwrap();
    assert!(
        close(lo, -1.0, 1e-12) && close(hi, -0.5, 1e-12),
        "{lo} {hi}"
    );
    // The error for a range without a crossing carries the same margins.
    match s.critical_speed() {
        Err(AnalysisError::NoCrossing {
            max_real_lo,
            max_real_hi,
            ..
        }) => assert_eq!((max_real_lo, max_real_hi), (lo, hi)),
        other => panic!("expected NoCrossing, got {other:?}"),
    }
}

#[test]
fn a_model_too_large_for_the_guard_gets_no_wide_pieces() {
    // Four uncoupled oscillators x'' + (a_i + v / 10) x' + k_i x = 0 (8 states),
    // declared degrees (0, 7): a guard of degree 7 * 7 = 49, above what is tried,
    // and no root at zero. Stable on [1, 10] (every damping positive).
    let (a, k) = ([0.5, 1.0, 2.0, 3.0], [1.0, 4.0, 9.0, 16.0]);
    let m = |v: f64| {
        let mut m = DMatrix::zeros(8, 8);
        for i in 0..4 {
            m[(2 * i, 2 * i + 1)] = 1.0;
            m[(2 * i + 1, 2 * i)] = -k[i];
            m[(2 * i + 1, 2 * i + 1)] = -(a[i] + v / 10.0);
        }
        Ok(m)
    };
    let s = stability(m, Some((0, 7)), 1.0, 10.0, &StabilityOptions::default()).unwrap();
    assert!(s.certified() && s.changes.is_empty());
    assert_eq!(s.windows.len(), 1);
    assert_eq!(s.windows[0].unstable_roots, 0);
    // Standard pieces only (ratio at most 10^(4/7) each: two on [1, 10]), each its 8
    // nodes and a check speed, and the range's two ends; a wide piece would have
    // added 9 more.
    assert_eq!(s.evaluations, 2 * 9 + 2, "{}", s.evaluations);
}
