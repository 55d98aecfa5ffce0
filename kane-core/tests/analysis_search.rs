//! The critical-speed search itself: the coarse scan, the hint of a window between
//! samples, the root finder, and its agreement with a brute-force scan of the verdict.

use kane_core::analysis::{
    AnalysisError, CriticalSpeedOptions, Crossing, DMatrix, Direction, characteristic_polynomial,
    critical_speed, critical_speed_routh, max_real_part, routh_stable, spectral_scale,
};

type Res<T> = Result<T, AnalysisError>;

fn mat(rows: usize, cols: usize, entries: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, entries)
}

/// `x'' + c(v) x' + 4 x = 0`: unstable exactly where the damping `c(v)` is negative
/// (the roots are complex while `|c| < 4`, with real part `-c/2`).
fn damped(c: impl Fn(f64) -> f64) -> impl Fn(f64) -> Res<DMatrix<f64>> {
    move |v| Ok(mat(2, 2, &[0.0, 1.0, -4.0, -c(v)]))
}

/// Both routes with the same options; they must agree with each other.
fn both(
    state_at: impl Fn(f64) -> Res<DMatrix<f64>>,
    lo: f64,
    hi: f64,
    opts: &CriticalSpeedOptions,
) -> [Crossing; 2] {
    let by_eig = critical_speed(&state_at, lo, hi, opts).unwrap();
    let by_routh = critical_speed_routh(&state_at, lo, hi, opts).unwrap();
    assert_eq!(by_eig.direction, by_routh.direction);
    assert!(
        (by_eig.speed - by_routh.speed).abs() <= 1e-8 * by_eig.speed,
        "{by_eig:?} vs {by_routh:?}"
    );
    [by_eig, by_routh]
}

#[test]
fn of_two_crossings_the_first_is_found() {
    // c(v) = (v - 1)(v - 2): stable below 1, unstable in (1, 2), stable above 2.
    let a = damped(|v| (v - 1.0) * (v - 2.0));
    let opts = CriticalSpeedOptions::default();
    for x in both(&a, 0.5, 3.0, &opts) {
        assert!((x.speed - 1.0).abs() < 1e-9, "{x:?}");
        assert_eq!(x.direction, Direction::BecomesUnstable);
        assert!((x.frequency_hz - 1.0 / std::f64::consts::PI).abs() < 1e-8);
    }
    // From inside the unstable window, the next change is the way back.
    for x in both(&a, 1.5, 3.0, &opts) {
        assert!((x.speed - 2.0).abs() < 2e-9, "{x:?}");
        assert_eq!(x.direction, Direction::BecomesStable);
    }
}

#[test]
fn a_window_that_the_margin_announces_is_found_between_samples() {
    // c(v) = 10 ((v - 1.25)^2 - 0.03^2): unstable only in (1.22, 1.28), strictly
    // between the samples 1.2 and 1.3 of the default scan of [0.5, 2] (spacing 0.1).
    // The margin is a parabola, whose vertex the scan evaluates.
    let a = damped(|v| 10.0 * ((v - 1.25) * (v - 1.25) - 0.03 * 0.03));
    let opts = CriticalSpeedOptions::default();
    assert_eq!(opts.samples, 16);
    for x in both(&a, 0.5, 2.0, &opts) {
        // The threshold moves the crossing by σ / (dg/dv), about 1e-9 here.
        assert!((x.speed - 1.22).abs() < 5e-9, "{x:?}");
        assert_eq!(x.direction, Direction::BecomesUnstable);
    }
}

#[test]
fn a_window_without_a_hint_between_samples_is_missed() {
    // The damping dips below zero in a narrow bump, |v - 1.23| < 0.005 sqrt(ln 2)
    // (about 0.0042), between the samples 1.2 and 1.3, and is flat (1) at every
    // sample: nothing hints at the window, and the documented behaviour is that it is
    // missed.
    let a = damped(|v: f64| 1.0 - 2.0 * (-((v - 1.23) / 0.005).powi(2)).exp());
    let opts = CriticalSpeedOptions::default();
    for result in [
        critical_speed(&a, 0.5, 2.0, &opts),
        critical_speed_routh(&a, 0.5, 2.0, &opts),
    ] {
        assert!(
            matches!(result, Err(AnalysisError::NoCrossing { .. })),
            "{result:?}"
        );
    }
    // A scan finer than the window finds it.
    let fine = CriticalSpeedOptions {
        samples: 1501,
        ..CriticalSpeedOptions::default()
    };
    let edge = 1.23 - 0.005 * 2f64.ln().sqrt();
    for x in both(&a, 0.5, 2.0, &fine) {
        assert!((x.speed - edge).abs() < 1e-9, "{x:?} vs {edge}");
        assert_eq!(x.direction, Direction::BecomesUnstable);
    }
}

#[test]
fn the_bracket_meets_rel_tol_and_holds_the_change() {
    let a = damped(|v| 0.5 - 0.25 * v);
    let unstable = |v: f64| {
        let m = a(v).unwrap();
        let sigma = CriticalSpeedOptions::default()
            .tolerance
            .threshold(spectral_scale(&m).unwrap());
        max_real_part(&m).unwrap() > sigma
    };
    for rel_tol in [1e-4, 1e-10, 1e-14, 1e-300] {
        let opts = CriticalSpeedOptions {
            rel_tol,
            ..CriticalSpeedOptions::default()
        };
        for x in both(&a, 0.5, 5.0, &opts) {
            let (l, u) = x.bracket;
            assert!(l < u && l <= x.speed && x.speed <= u, "{x:?}");
            // Narrower than rel_tol, or adjacent floats.
            assert!(u - l <= rel_tol * u || l.next_up() == u, "{x:?}");
            assert!(!unstable(l) && unstable(u), "{x:?}");
        }
    }
    // Too few steps for the tolerance: NotConverged.
    let opts = CriticalSpeedOptions {
        max_bisections: 3,
        ..CriticalSpeedOptions::default()
    };
    assert!(matches!(
        critical_speed(&a, 0.5, 5.0, &opts),
        Err(AnalysisError::NotConverged { .. })
    ));
}

/// A small deterministic generator (xorshift64*), uniform in [-1, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// The first change of a boolean verdict on a grid of `n` speeds, bisected to
/// adjacent floats: the search as it was before the margin and the root finder.
/// Also returns the grid interval where the verdict changes a second time, if any.
fn brute_force(
    unstable: &dyn Fn(f64) -> bool,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<(f64, Option<f64>)> {
    let at = |i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    let u0 = unstable(lo);
    let i = (1..n).find(|&i| unstable(at(i)) != u0)?;
    let (mut a, mut b) = (at(i - 1), at(i));
    let second = (i + 1..n).find(|&j| unstable(at(j)) == u0).map(at);
    loop {
        let m = a + (b - a) / 2.0;
        if m <= a || m >= b {
            break;
        }
        if unstable(m) == u0 {
            a = m;
        } else {
            b = m;
        }
    }
    Some((a, second))
}

#[test]
fn the_root_finder_agrees_with_a_brute_force_scan() {
    // Random pencils A(v) = A0 + v A1 of sizes 2 to 6 that change stability in
    // [0.1, 3]; the searches must find the change that a 4001-point scan of the
    // verdict, bisected, finds, whenever that one is not followed by another within
    // one sample spacing of the default scan (where a window may be missed).
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (lo, hi) = (0.1, 3.0);
    let opts = CriticalSpeedOptions::default();
    let spacing = (hi - lo) / (opts.samples - 1) as f64;
    let mut checked = 0;
    for trial in 0..400 {
        let n = 2 + trial % 5;
        let a0 = DMatrix::from_fn(n, n, |_, _| rng.next());
        let a1 = DMatrix::from_fn(n, n, |_, _| rng.next());
        let shift = -1.5 * rng.next().abs();
        let at = |v: f64| Ok(&a0 + &a1 * v + DMatrix::identity(n, n) * shift);
        let by_eig = |v: f64| {
            let a = at(v).unwrap();
            let sigma = opts.tolerance.threshold(spectral_scale(&a).unwrap());
            max_real_part(&a).unwrap() > sigma
        };
        let by_routh = |v: f64| {
            let a = at(v).unwrap();
            let sigma = opts.tolerance.threshold(spectral_scale(&a).unwrap());
            !routh_stable(&characteristic_polynomial(&a).unwrap(), sigma).unwrap()
        };
        let Some((reference, second)) = brute_force(&by_eig, lo, hi, 4001) else {
            continue;
        };
        if second.is_some_and(|s| s - reference < 2.0 * spacing) {
            continue;
        }
        let Some((reference_routh, _)) = brute_force(&by_routh, lo, hi, 4001) else {
            panic!("trial {trial}: the Routh verdict never changes");
        };
        let x = critical_speed(at, lo, hi, &opts).unwrap();
        let y = critical_speed_routh(at, lo, hi, &opts).unwrap();
        assert!(
            (x.speed - reference).abs() <= 1e-9 * reference,
            "trial {trial}: {} vs brute force {reference}, bracket {:?}",
            x.speed,
            x.bracket
        );
        assert!(
            (y.speed - reference_routh).abs() <= 1e-9 * reference_routh,
            "trial {trial}: {} vs brute force {reference_routh}",
            y.speed
        );
        checked += 1;
    }
    assert!(checked >= 50, "only {checked} pencils checked");
}
