//! The numeric stability analysis, checked against closed forms derived by hand.

use std::f64::consts::PI;

use kane_core::analysis::{
    AnalysisError, Complex, CriticalSpeedOptions, Crossing, DMatrix, Direction, Tolerance,
    characteristic_polynomial, critical_speed, critical_speed_routh, eigenvalues,
    hurwitz_determinants, max_real_part, mode_shape, modes, routh_stable, state_matrix_first_order,
    state_matrix_kinematic, state_matrix_second_order,
};

type Res<T> = Result<T, AnalysisError>;

#[track_caller]
fn close(x: f64, y: f64, rel: f64) {
    assert!(
        (x - y).abs() <= rel * y.abs().max(1e-300),
        "{x} vs {y}: relative error {:e} above {rel:e}",
        (x - y).abs() / y.abs()
    );
}

fn mat(rows: usize, cols: usize, entries: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, entries)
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

    fn matrix(&mut self, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |_, _| self.next())
    }
}

/// The orthogonal reflection `I - 2 w w^T / w^T w`.
fn reflection(w: &[f64]) -> DMatrix<f64> {
    let n = w.len();
    let ww: f64 = w.iter().map(|x| x * x).sum();
    DMatrix::from_fn(n, n, |i, j| {
        f64::from(u8::from(i == j)) - 2.0 * w[i] * w[j] / ww
    })
}

fn block_diag(blocks: &[DMatrix<f64>]) -> DMatrix<f64> {
    let n: usize = blocks.iter().map(|b| b.nrows()).sum();
    let mut a = DMatrix::zeros(n, n);
    let mut at = 0;
    for b in blocks {
        a.view_mut((at, at), b.shape()).copy_from(b);
        at += b.nrows();
    }
    a
}

/// Both routes, with the same options; they must agree with each other too.
fn both(
    state_at: impl Fn(f64) -> Res<DMatrix<f64>>,
    lo: f64,
    hi: f64,
    opts: &CriticalSpeedOptions,
) -> (Crossing, Crossing) {
    let by_eig = critical_speed(&state_at, lo, hi, opts).unwrap();
    let by_routh = critical_speed_routh(&state_at, lo, hi, opts).unwrap();
    assert_eq!(by_eig.direction, by_routh.direction);
    close(by_eig.speed, by_routh.speed, 1e-8);
    (by_eig, by_routh)
}

// ---------------------------------------------------------------------------------
// Modes

#[test]
fn damped_oscillator_modes_match_closed_form() {
    // m x'' + c x' + k x = 0: ω_n = sqrt(k/m), ζ = c / (2 sqrt(k m)),
    // λ = -ζ ω_n ± i ω_n sqrt(1 - ζ^2).
    let (m, c, k) = (2.0_f64, 0.6_f64, 50.0_f64);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let a =
        state_matrix_second_order(&mat(1, 1, &[m]), &mat(1, 1, &[c]), &mat(1, 1, &[k])).unwrap();
    let ev = eigenvalues(&a).unwrap();
    assert_eq!(ev.len(), 2);
    close(ev[0].re, -zeta * wn, 1e-12);
    close(ev[0].im, wd, 1e-12);
    close(ev[1].re, -zeta * wn, 1e-12);
    close(ev[1].im, -wd, 1e-12);
    for mode in modes(&a).unwrap() {
        close(mode.frequency_hz, wd / (2.0 * PI), 1e-12);
        close(mode.damped_frequency, wd, 1e-12);
        close(mode.natural_frequency, wn, 1e-12);
        close(mode.natural_frequency_hz(), wn / (2.0 * PI), 1e-12);
        close(mode.damping_ratio, zeta, 1e-10);
    }
    close(max_real_part(&a).unwrap(), -zeta * wn, 1e-12);

    // The state eigenvector is (1, λ) up to scale; |λ| = ω_n = 5 > 1, so the velocity
    // component is the largest and is normalised to exactly 1.
    let x = mode_shape(&a, ev[0]).unwrap();
    assert_eq!(x[1], Complex::new(1.0, 0.0));
    let back = x[0] * ev[0];
    assert!((back - Complex::new(1.0, 0.0)).norm() < 1e-10, "{back}");
}

#[test]
fn undamped_two_dof_chain_frequencies_and_shapes() {
    // Ground -k1- m1 -k2- m2. det(K - ω² M) = 0:
    // m1 m2 ω⁴ - (m1 k2 + m2 (k1 + k2)) ω² + k1 k2 = 0,
    // and the shape is φ2 / φ1 = (k1 + k2 - m1 ω²) / k2.
    let (m1, m2, k1, k2) = (1.0_f64, 2.0_f64, 3.0_f64, 1.5_f64);
    let m = mat(2, 2, &[m1, 0.0, 0.0, m2]);
    let k = mat(2, 2, &[k1 + k2, -k2, -k2, k2]);
    let c = DMatrix::zeros(2, 2);
    let a = state_matrix_second_order(&m, &c, &k).unwrap();

    let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let w_low = ((-qb - disc) / (2.0 * qa)).sqrt();
    let w_high = ((-qb + disc) / (2.0 * qa)).sqrt();

    let modes = modes(&a).unwrap();
    let mut freqs: Vec<f64> = modes.iter().map(|m| m.damped_frequency).collect();
    freqs.sort_by(f64::total_cmp);
    close(freqs[0], w_low, 1e-12);
    close(freqs[1], w_low, 1e-12);
    close(freqs[2], w_high, 1e-12);
    close(freqs[3], w_high, 1e-12);
    for mode in &modes {
        assert!(mode.damping_ratio.abs() < 1e-12, "{mode:?}");
        assert!(mode.eigenvalue.re.abs() < 1e-12, "{mode:?}");
    }

    for w in [w_low, w_high] {
        let lambda = Complex::new(0.0, w);
        let x = mode_shape(&a, lambda).unwrap();
        let ratio = x[1] / x[0];
        let expected = (k1 + k2 - m1 * w * w) / k2;
        assert!(
            (ratio - Complex::new(expected, 0.0)).norm() < 1e-9,
            "{ratio}"
        );
        // Velocities are λ times displacements, and the largest component is exactly 1.
        for i in 0..2 {
            assert!((x[i + 2] - x[i] * lambda).norm() < 1e-9);
        }
        let biggest = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert_eq!(biggest, 1.0);
        assert!(x.iter().any(|z| *z == Complex::new(1.0, 0.0)));
    }
}

#[test]
fn kinematic_state_matrix_with_scaled_speed() {
    // q' = t u, m u' + c u + k q = 0  =>  q'' = -(c/m) q' - (t k / m) q:
    // ω_n² = t k / m, 2 ζ ω_n = c / m.
    let (t, m, c, k): (f64, f64, f64, f64) = (0.5, 3.0, 0.9, 24.0);
    let a = state_matrix_kinematic(
        &mat(1, 1, &[t]),
        &mat(1, 1, &[m]),
        &mat(1, 1, &[c]),
        &mat(1, 1, &[k]),
    )
    .unwrap();
    let wn = (t * k / m).sqrt();
    let zeta = c / m / (2.0 * wn);
    let mode = modes(&a).unwrap()[0];
    close(mode.natural_frequency, wn, 1e-12);
    close(mode.damping_ratio, zeta, 1e-12);
}

#[test]
fn first_order_state_matrix_solves_the_mass_matrix() {
    // M x' = A x with M = [[2, 1], [1, 1]] (M^-1 = [[1, -1], [-1, 2]]).
    let m = mat(2, 2, &[2.0, 1.0, 1.0, 1.0]);
    let a = mat(2, 2, &[1.0, 2.0, 3.0, 4.0]);
    let s = state_matrix_first_order(&m, &a).unwrap();
    let expected = mat(2, 2, &[1.0 - 3.0, 2.0 - 4.0, -1.0 + 6.0, -2.0 + 8.0]);
    assert!((s - expected).abs().max() < 1e-14);
}

#[test]
fn eigenvalues_of_cyclic_permutations_are_roots_of_unity() {
    // A cyclic permutation is a classic stall of the unshifted-by-exception QR
    // iteration; its eigenvalues are exp(2πi j / n).
    for n in [3, 4, 5, 6] {
        let p = DMatrix::from_fn(n, n, |i, j| f64::from(u8::from(i == (j + 1) % n)));
        let ev = eigenvalues(&p).unwrap();
        let mut expected: Vec<Complex<f64>> = (0..n)
            .map(|j| Complex::from_polar(1.0, 2.0 * PI * j as f64 / n as f64))
            .collect();
        for z in &ev {
            let best = expected
                .iter()
                .enumerate()
                .map(|(i, e)| (i, (z - e).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert!(best.1 < 1e-10, "n = {n}: {z} is no root of unity");
            expected.remove(best.0);
        }
    }
}

#[test]
fn eigenvalues_are_sorted_by_real_then_imaginary_part_descending() {
    // Block diagonal with eigenvalues 1, -1 ± 2i, -1 ± 3i, 0.
    let a = block_diag(&[
        mat(1, 1, &[1.0]),
        mat(2, 2, &[-1.0, 2.0, -2.0, -1.0]),
        mat(2, 2, &[-1.0, 3.0, -3.0, -1.0]),
        mat(1, 1, &[0.0]),
    ]);
    let ev = eigenvalues(&a).unwrap();
    let expected = [
        (1.0, 0.0),
        (0.0, 0.0),
        (-1.0, 3.0),
        (-1.0, 2.0),
        (-1.0, -2.0),
        (-1.0, -3.0),
    ];
    for (z, (re, im)) in ev.iter().zip(expected) {
        assert!((z - Complex::new(re, im)).norm() < 1e-12, "{ev:?}");
    }
    // The zero root: ζ = 1 by convention, no frequency.
    let zero = modes(&a).unwrap()[1];
    assert_eq!(zero.damping_ratio, 1.0);
    assert!(zero.frequency_hz.abs() < 1e-12);
    // A zero matrix has only zero eigenvalues.
    let ev = eigenvalues(&DMatrix::zeros(4, 4)).unwrap();
    assert!(ev.iter().all(|z| *z == Complex::new(0.0, 0.0)));
}

// ---------------------------------------------------------------------------------
// Characteristic polynomial and Hurwitz determinants

#[test]
fn characteristic_polynomial_of_a_companion_matrix() {
    // The companion matrix of s^5 + a1 s^4 + ... + a5 has exactly that polynomial.
    let coeffs = [1.0, 3.0, -2.0, 5.0, 0.5, -7.0];
    let n = coeffs.len() - 1;
    let c = DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -coeffs[j + 1]
        } else {
            f64::from(u8::from(i == j + 1))
        }
    });
    let p = characteristic_polynomial(&c).unwrap();
    assert_eq!(p.len(), n + 1);
    for (x, y) in p.iter().zip(coeffs) {
        assert!((x - y).abs() < 1e-12, "{p:?}");
    }
}

/// The coefficients of ∏ (s - λ_i), descending, and of ∏ (s + |λ_i|), the scale that
/// bounds the size (and so the rounding error) of each coefficient.
fn from_roots(roots: &[Complex<f64>]) -> (Vec<f64>, Vec<f64>) {
    let mut p = vec![Complex::new(1.0, 0.0)];
    let mut bound = vec![1.0];
    for r in roots {
        let mut next = p.clone();
        next.push(Complex::new(0.0, 0.0));
        let mut next_bound = bound.clone();
        next_bound.push(0.0);
        for k in 0..p.len() {
            next[k + 1] -= r * p[k];
            next_bound[k + 1] += r.norm() * bound[k];
        }
        p = next;
        bound = next_bound;
    }
    assert!(
        p.iter()
            .all(|z| z.im.abs() < 1e-9 * bound.iter().fold(1.0, |m: f64, b| m.max(*b)))
    );
    (p.iter().map(|z| z.re).collect(), bound)
}

#[test]
fn characteristic_polynomial_agrees_with_the_eigenvalues_of_random_matrices() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for n in [8, 12, 16] {
        for _ in 0..3 {
            let a = rng.matrix(n);
            let p = characteristic_polynomial(&a).unwrap();
            let (q, bound) = from_roots(&eigenvalues(&a).unwrap());
            for k in 0..=n {
                assert!(
                    (p[k] - q[k]).abs() <= 1e-10 * bound[k],
                    "n = {n}, coefficient {k}: {} vs {} (scale {})",
                    p[k],
                    q[k],
                    bound[k]
                );
            }
        }
    }
}

#[test]
fn characteristic_polynomial_of_a_badly_scaled_model() {
    // m q'' + k q = 0 with a stiff wheel-rail spring next to a soft suspension:
    // diag(1e3, 1) q'' + diag(1e7, 1e-2) q = 0 has s^4 + (1e4 + 1e-2) s^2 + 1e2.
    let m = mat(2, 2, &[1e3, 0.0, 0.0, 1.0]);
    let k = mat(2, 2, &[1e7, 0.0, 0.0, 1e-2]);
    let a = state_matrix_second_order(&m, &DMatrix::zeros(2, 2), &k).unwrap();
    let p = characteristic_polynomial(&a).unwrap();
    let expected = [1.0, 0.0, 1e4 + 1e-2, 0.0, 1e2];
    for (x, y) in p.iter().zip(expected) {
        assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{p:?}");
    }
}

#[test]
fn hurwitz_determinants_of_a_quartic() {
    // a0 s^4 + a1 s^3 + a2 s^2 + a3 s + a4 divided by a0 = 2:
    // Δ1 = a1, Δ2 = a1 a2 - a3, Δ3 = a3 Δ2 - a1² a4, Δ4 = a4 Δ3 (monic coefficients).
    let raw = [2.0, 4.0, 10.0, 6.0, 2.0];
    let a: Vec<f64> = raw.iter().map(|x| x / 2.0).collect();
    let d = hurwitz_determinants(&raw).unwrap();
    let d2 = a[1] * a[2] - a[3];
    let d3 = a[3] * d2 - a[1] * a[1] * a[4];
    let expected = [a[1], d2, d3, a[4] * d3];
    for (x, y) in d.iter().zip(expected) {
        close(*x, y, 1e-12);
    }
    assert!(routh_stable(&raw, 0.0).unwrap());
    // Negative leading coefficient: same polynomial, same verdict.
    let neg: Vec<f64> = raw.iter().map(|x| -x).collect();
    assert_eq!(hurwitz_determinants(&neg).unwrap(), d);
}

#[test]
fn routh_verdict_with_threshold() {
    // s^2 + 4: roots ±2i, stable for any positive threshold, not strictly stable.
    assert!(routh_stable(&[1.0, 0.0, 4.0], 1e-9).unwrap());
    assert!(!routh_stable(&[1.0, 0.0, 4.0], 0.0).unwrap());
    // s^4 + 1: every Hurwitz determinant is 0, yet the roots are ±0.707 ± 0.707i.
    assert!(
        hurwitz_determinants(&[1.0, 0.0, 0.0, 0.0, 1.0])
            .unwrap()
            .iter()
            .all(|d| *d == 0.0)
    );
    assert!(!routh_stable(&[1.0, 0.0, 0.0, 0.0, 1.0], 1e-9).unwrap());
    // (s + 1)(s + 2) = s^2 + 3 s + 2: real parts below -0.5 but not below -1.5.
    assert!(routh_stable(&[1.0, 3.0, 2.0], -0.5).unwrap());
    assert!(!routh_stable(&[1.0, 3.0, 2.0], -1.5).unwrap());
    // A constant has no roots.
    assert!(routh_stable(&[3.0], 0.0).unwrap());
}

// ---------------------------------------------------------------------------------
// Critical speeds

#[test]
fn critical_speed_of_negative_damping_growing_with_speed() {
    // x'' + (c - α v) x' + k x = 0: the damping vanishes at v = c / α, where the
    // roots are ±i sqrt(k); stable below, unstable above.
    let (k, c, alpha): (f64, f64, f64) = (4.0, 0.5, 0.25);
    let a = |v: f64| Ok(mat(2, 2, &[0.0, 1.0, -k, -(c - alpha * v)]));
    let (eig, routh) = both(a, 0.5, 5.0, &CriticalSpeedOptions::default());
    for x in [eig, routh] {
        close(x.speed, c / alpha, 1e-8);
        assert_eq!(x.direction, Direction::BecomesUnstable);
        close(x.frequency_hz, k.sqrt() / (2.0 * PI), 1e-8);
        assert!(x.bracket.0 <= x.speed && x.speed <= x.bracket.1);
        assert!(x.bracket.1 - x.bracket.0 <= 1e-10 * x.bracket.1);
    }
    close(eig.frequency_hz, routh.frequency_hz, 1e-8);
}

#[test]
fn critical_speed_with_an_absolute_threshold() {
    // As above, with σ = 0.1: the real part -(c - α v)/2 reaches 0.1 at
    // v = (c + 0.2) / α (the roots are complex there since k > 0.01).
    let (k, c, alpha): (f64, f64, f64) = (4.0, 0.5, 0.25);
    let a = |v: f64| Ok(mat(2, 2, &[0.0, 1.0, -k, -(c - alpha * v)]));
    let opts = CriticalSpeedOptions {
        tolerance: Tolerance::Absolute(0.1),
        ..CriticalSpeedOptions::default()
    };
    let (eig, routh) = both(a, 0.5, 5.0, &opts);
    for x in [eig, routh] {
        close(x.speed, (c + 0.2) / alpha, 1e-9);
        // The critical root is 0.1 ± i sqrt(k - 0.01).
        close(x.frequency_hz, (k - 0.01_f64).sqrt() / (2.0 * PI), 1e-8);
        close(x.eigenvalue.re, 0.1, 1e-6);
    }
}

/// The circulatory ("follower force") 2-dof system, in state form via the mass matrix:
///
/// ```text
/// m x'' + m c x' + m k x + m v y = 0
/// m y'' + m c y' + m k y - m v x = 0
/// ```
fn follower(m: f64, c: f64, k: f64, v: f64) -> Res<DMatrix<f64>> {
    state_matrix_second_order(
        &mat(2, 2, &[m, 0.0, 0.0, m]),
        &mat(2, 2, &[m * c, 0.0, 0.0, m * c]),
        &mat(2, 2, &[m * k, m * v, -m * v, m * k]),
    )
}

#[test]
fn critical_speed_of_a_circulatory_two_dof_system() {
    // With z = x + i y the system is z'' + c z' + (k - i v) z = 0, so the real 4x4
    // characteristic polynomial is |s² + c s + k - i v|² =
    //   (s² + c s + k)² + v² = s⁴ + 2c s³ + (c² + 2k) s² + 2ck s + (k² + v²).
    // Hurwitz: Δ1 = 2c > 0, Δ2 = a1 a2 - a3 = 2c(c² + 2k) - 2ck = 2c(c² + k) > 0,
    // Δ3 = a1 a2 a3 - a1² a4 - a3² = 4c²k(c² + 2k) - 4c²(k² + v²) - 4c²k²
    //    = 4c² (k c² - v²),
    // which changes sign at v = c sqrt(k): stable below, flutter above. There the root
    // s = iω of z's equation has -ω² + k = 0 and c ω = v, so ω = sqrt(k).
    let (m, c, k): (f64, f64, f64) = (1.5, 0.4, 9.0);
    let a = |v: f64| follower(m, c, k, v);
    let (eig, routh) = both(a, 0.1, 4.0, &CriticalSpeedOptions::default());
    for x in [eig, routh] {
        close(x.speed, c * k.sqrt(), 1e-8);
        assert_eq!(x.direction, Direction::BecomesUnstable);
        close(x.frequency_hz, k.sqrt() / (2.0 * PI), 1e-7);
    }
}

#[test]
fn critical_speed_with_marginal_modes_on_both_sides() {
    // The circulatory system next to six undamped oscillators (roots ±i ω_j at every
    // speed), n = 16, all mixed by an orthogonal similarity so that every computed real
    // part is rounding noise of either sign. The marginal modes must count as stable on
    // both routes, so the crossing is still v = c sqrt(k), ω = sqrt(k). (Six marginal
    // pairs make the Hurwitz determinants of the shifted polynomial as small as σ^6:
    // their LU determinants lose the sign here, the Routh array does not.)
    let (m, c, k): (f64, f64, f64) = (1.5, 0.4, 9.0);
    let n = 16;
    let mut q: DMatrix<f64> = DMatrix::identity(n, n);
    for s in 0..3 {
        let w: Vec<f64> = (0..n)
            .map(|i| ((i * 7 + s * 13 + 3) as f64 * 0.618_034).fract() - 0.5)
            .collect();
        q *= reflection(&w);
    }
    let a = |v: f64| {
        let mut blocks = vec![follower(m, c, k, v)?];
        for j in 0..6 {
            let w = 0.5 + 0.37 * j as f64;
            blocks.push(mat(2, 2, &[0.0, 1.0, -w * w, 0.0]));
        }
        Ok(&q * block_diag(&blocks) * q.transpose())
    };
    let (eig, routh) = both(a, 0.1, 4.0, &CriticalSpeedOptions::default());
    for x in [eig, routh] {
        close(x.speed, c * k.sqrt(), 1e-8);
        assert_eq!(x.direction, Direction::BecomesUnstable);
        close(x.frequency_hz, k.sqrt() / (2.0 * PI), 1e-8);
    }
}

#[test]
fn steep_crossing_next_to_a_marginal_mode() {
    // x'' + (c - α v) x' + k x = 0 with c = 1000, α = 1, next to an undamped oscillator
    // of 0.8 rad/s, mixed by a reflection. The crossing is at v = c / α = 1000 with
    // ω = sqrt(k). The margin g = (α v - c) / 2 changes by α v / 2 = 500 per unit of
    // ln v, so across a bracket of relative width 1e-10 the crossing root's real part
    // moves by 5e-8, far more than the threshold (about 1e-10 · 3): at the bracket's
    // midpoint it may be well below the marginal root. The reported root must still be
    // the crossing one.
    let (k, c, alpha): (f64, f64, f64) = (4.0, 1000.0, 1.0);
    let q = reflection(&[0.4, -0.9, 1.1, 0.3]);
    let a = |v: f64| {
        let blocks = [
            mat(2, 2, &[0.0, 1.0, -k, -(c - alpha * v)]),
            mat(2, 2, &[0.0, 1.0, -0.64, 0.0]),
        ];
        Ok(&q * block_diag(&blocks) * &q)
    };
    let (eig, routh) = both(a, 500.0, 2000.0, &CriticalSpeedOptions::default());
    for x in [eig, routh] {
        close(x.speed, c / alpha, 1e-8);
        assert_eq!(x.direction, Direction::BecomesUnstable);
        close(x.frequency_hz, k.sqrt() / (2.0 * PI), 1e-8);
    }
}

#[test]
fn marginal_conservative_system_becomes_stable() {
    // x'' + (v² - 1) x = 0: a growing real root sqrt(1 - v²) below v = 1, purely
    // imaginary roots ±i sqrt(v² - 1) above: only marginally stable, which the
    // threshold counts as stable. A real root crosses: frequency 0.
    let a = |v: f64| Ok(mat(2, 2, &[0.0, 1.0, 1.0 - v * v, 0.0]));
    let (eig, routh) = both(a, 0.3, 3.0, &CriticalSpeedOptions::default());
    for x in [eig, routh] {
        close(x.speed, 1.0, 1e-8);
        assert_eq!(x.direction, Direction::BecomesStable);
        // Within the final bracket the roots are ±sqrt(1 - v²) ~ 1e-5 or less.
        assert!(x.frequency_hz < 1e-4, "{x:?}");
    }
    assert_eq!(routh.frequency_hz, 0.0);
}

#[test]
fn gyroscopic_stabilisation_of_a_sleeping_top() {
    // x'' - v y' - x = 0, y'' + v x' - y = 0 (an inverted, spinning top): with
    // z = x + i y, z'' + i v z' - z = 0, roots λ = (-i v ± sqrt(4 - v²)) / 2.
    // Below v = 2 a root has real part sqrt(4 - v²)/2 > 0; above, all four roots are
    // purely imaginary: the system is conservative and only marginally stable. At
    // v = 2 the roots collide at λ = ∓i: frequency 1 rad/s. The real characteristic
    // polynomial is (s² - 1)² + v² s² = s⁴ + (v² - 2) s² + 1 (odd part zero).
    let a = |v: f64| {
        state_matrix_second_order(
            &DMatrix::identity(2, 2),
            &mat(2, 2, &[0.0, -v, v, 0.0]),
            &mat(2, 2, &[-1.0, 0.0, 0.0, -1.0]),
        )
    };
    let p = characteristic_polynomial(&a(3.0).unwrap()).unwrap();
    for (x, y) in p.iter().zip([1.0, 0.0, 7.0, 0.0, 1.0]) {
        assert!((x - y).abs() < 1e-12, "{p:?}");
    }
    let (eig, routh) = both(a, 0.5, 5.0, &CriticalSpeedOptions::default());
    for x in [eig, routh] {
        close(x.speed, 2.0, 1e-8);
        assert_eq!(x.direction, Direction::BecomesStable);
        close(x.frequency_hz, 1.0 / (2.0 * PI), 1e-6);
    }
}

// ---------------------------------------------------------------------------------
// Errors

fn stable_oscillator(_v: f64) -> Res<DMatrix<f64>> {
    // x'' + 0.2 x' + 4 x = 0: λ = -0.1 ± i sqrt(3.99) at every speed.
    Ok(mat(2, 2, &[0.0, 1.0, -4.0, -0.2]))
}

#[test]
fn speed_interval_errors() {
    let opts = CriticalSpeedOptions::default();
    for lo in [0.0, -1.0] {
        assert_eq!(
            critical_speed(stable_oscillator, lo, 2.0, &opts),
            Err(AnalysisError::NonPositiveSpeed { speed: lo })
        );
        assert_eq!(
            critical_speed_routh(stable_oscillator, lo, 2.0, &opts),
            Err(AnalysisError::NonPositiveSpeed { speed: lo })
        );
    }
    assert_eq!(
        critical_speed(stable_oscillator, 2.0, 2.0, &opts),
        Err(AnalysisError::BadInterval { lo: 2.0, hi: 2.0 })
    );
    assert_eq!(
        critical_speed_routh(stable_oscillator, 3.0, 2.0, &opts),
        Err(AnalysisError::BadInterval { lo: 3.0, hi: 2.0 })
    );
    assert!(matches!(
        critical_speed(stable_oscillator, 1.0, f64::NAN, &opts),
        Err(AnalysisError::BadInterval { .. })
    ));
    let one_sample = CriticalSpeedOptions { samples: 1, ..opts };
    assert!(matches!(
        critical_speed(stable_oscillator, 1.0, 2.0, &one_sample),
        Err(AnalysisError::InvalidOption { .. })
    ));
    let bad_tol = CriticalSpeedOptions {
        tolerance: Tolerance::Relative(-1.0),
        ..opts
    };
    assert!(matches!(
        critical_speed_routh(stable_oscillator, 1.0, 2.0, &bad_tol),
        Err(AnalysisError::InvalidOption { .. })
    ));
}

#[test]
fn no_crossing_reports_the_margins() {
    let opts = CriticalSpeedOptions::default();
    for result in [
        critical_speed(stable_oscillator, 1.0, 2.0, &opts),
        critical_speed_routh(stable_oscillator, 1.0, 2.0, &opts),
    ] {
        let Err(AnalysisError::NoCrossing {
            lo,
            hi,
            max_real_lo,
            max_real_hi,
        }) = result
        else {
            panic!("expected NoCrossing, got {result:?}");
        };
        assert_eq!((lo, hi), (1.0, 2.0));
        close(max_real_lo, -0.1, 1e-12);
        close(max_real_hi, -0.1, 1e-12);
    }
    let err = critical_speed(stable_oscillator, 1.0, 2.0, &opts).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("no change of stability in [1, 2]")
    );
}

#[test]
fn singular_mass_matrices() {
    let c = DMatrix::zeros(2, 2);
    let k = DMatrix::identity(2, 2);
    for m in [
        mat(2, 2, &[1.0, 2.0, 2.0, 4.0]),
        DMatrix::zeros(2, 2),
        // Singular, with an entry (1/3) that is not exact in binary: the pivot is rounding.
        mat(2, 2, &[1.0 / 3.0, 1.0, 1.0, 3.0]),
    ] {
        let err = state_matrix_second_order(&m, &c, &k).unwrap_err();
        assert!(
            matches!(err, AnalysisError::SingularMassMatrix { size: 2, .. }),
            "{err:?}"
        );
        assert!(err.to_string().starts_with("singular 2x2 mass matrix"));
        assert!(matches!(
            state_matrix_first_order(&m, &k),
            Err(AnalysisError::SingularMassMatrix { .. })
        ));
    }
    // A badly scaled but regular mass matrix is accepted.
    let m = mat(2, 2, &[1e-8, 0.0, 0.0, 1e8]);
    assert!(state_matrix_second_order(&m, &c, &k).is_ok());
}

#[test]
fn non_finite_inputs() {
    let m = DMatrix::identity(2, 2);
    let c = DMatrix::zeros(2, 2);
    let mut k = DMatrix::identity(2, 2);
    k[(1, 0)] = f64::NAN;
    let err = state_matrix_second_order(&m, &c, &k).unwrap_err();
    assert_eq!(
        err,
        AnalysisError::NotFinite {
            what: "entry (1, 0) of the stiffness matrix K is NaN".into()
        }
    );
    let mut a = DMatrix::identity(3, 3);
    a[(0, 2)] = f64::INFINITY;
    for err in [
        eigenvalues(&a).unwrap_err(),
        characteristic_polynomial(&a).unwrap_err(),
        max_real_part(&a).unwrap_err(),
        mode_shape(&a, Complex::new(1.0, 0.0)).unwrap_err(),
    ] {
        assert!(matches!(err, AnalysisError::NotFinite { .. }), "{err:?}");
    }
    assert!(matches!(
        hurwitz_determinants(&[1.0, f64::NAN]),
        Err(AnalysisError::NotFinite { .. })
    ));
    // A NaN from the model at some speed stops the search with that error.
    let nan_above_one = |v: f64| {
        let x = if v > 1.0 { f64::NAN } else { -4.0 };
        Ok(mat(2, 2, &[0.0, 1.0, x, -0.2]))
    };
    assert!(matches!(
        critical_speed(nan_above_one, 0.5, 2.0, &CriticalSpeedOptions::default()),
        Err(AnalysisError::NotFinite { .. })
    ));
}

#[test]
fn shape_and_polynomial_errors() {
    let m = DMatrix::identity(2, 2);
    let err = state_matrix_second_order(&m, &DMatrix::zeros(2, 3), &m).unwrap_err();
    assert_eq!(
        err,
        AnalysisError::ShapeMismatch {
            expected: "damping matrix C of size 2x2".into(),
            found: "2x3".into()
        }
    );
    assert!(matches!(
        eigenvalues(&DMatrix::zeros(2, 3)),
        Err(AnalysisError::ShapeMismatch { .. })
    ));
    assert!(matches!(
        characteristic_polynomial(&DMatrix::zeros(0, 0)),
        Err(AnalysisError::ShapeMismatch { .. })
    ));
    assert!(matches!(
        state_matrix_kinematic(&DMatrix::zeros(2, 3), &m, &m, &m),
        Err(AnalysisError::ShapeMismatch { .. })
    ));
    assert_eq!(
        hurwitz_determinants(&[0.0, 1.0, 2.0]),
        Err(AnalysisError::ZeroLeadingCoefficient)
    );
    assert!(matches!(
        routh_stable(&[], 0.0),
        Err(AnalysisError::ShapeMismatch { .. })
    ));
    // Not an eigenvalue: inverse iteration cannot converge to a small residual.
    let a = mat(2, 2, &[0.0, 1.0, -4.0, 0.0]);
    assert!(matches!(
        mode_shape(&a, Complex::new(0.3, 0.7)),
        Err(AnalysisError::NotConverged { .. })
    ));
}

// ---------------------------------------------------------------------------------
// Nothing panics

mod no_panics {
    use super::*;
    use proptest::prelude::*;

    fn entry() -> impl Strategy<Value = f64> {
        prop_oneof![
            4 => -10.0..10.0f64,
            1 => Just(0.0),
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(-1e300),
            1 => Just(1e300),
            1 => Just(1e-300),
        ]
    }

    /// Two square matrices of one size (1 to 5) and a third of a size that may differ.
    fn matrices() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
        (1usize..6, 1usize..6).prop_flat_map(|(n, m)| {
            (
                proptest::collection::vec(entry(), n * n),
                proptest::collection::vec(entry(), n * n),
                proptest::collection::vec(entry(), m * m),
            )
                .prop_map(move |(a, b, c)| {
                    (
                        DMatrix::from_row_slice(n, n, &a),
                        DMatrix::from_row_slice(n, n, &b),
                        DMatrix::from_row_slice(m, m, &c),
                    )
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

        #[test]
        fn analysis_routines_return_errors_instead_of_panicking(
            (a, b, other) in matrices(),
            lambda_re in -3.0..3.0f64,
        ) {
            let _ = eigenvalues(&a);
            let _ = modes(&a);
            let _ = max_real_part(&a);
            let _ = characteristic_polynomial(&a).map(|p| {
                let _ = hurwitz_determinants(&p);
                let _ = routh_stable(&p, 1e-9);
            });
            let _ = mode_shape(&a, Complex::new(lambda_re, 1.0));
            if let Ok(ev) = eigenvalues(&a) {
                let _ = mode_shape(&a, ev[0]);
            }
            let _ = state_matrix_first_order(&a, &b);
            let _ = state_matrix_first_order(&a, &other);
            let _ = state_matrix_second_order(&a, &b, &a);
            let _ = state_matrix_kinematic(&other, &a, &b, &a);
            let opts = CriticalSpeedOptions { samples: 5, ..CriticalSpeedOptions::default() };
            let along = |v: f64| Ok(&a + &b * v);
            let _ = critical_speed(along, 0.5, 2.0, &opts);
            let _ = critical_speed_routh(along, 0.5, 2.0, &opts);
        }
    }
}
