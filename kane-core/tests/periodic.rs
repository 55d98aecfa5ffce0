//! Periodic orbits, Floquet multipliers and branch continuation against the Hopf
//! normal forms, whose orbits are circles known in closed form: supercritical
//! (`r' = mu r - r^3`), subcritical with a fold (`r' = mu r + r^3 - r^5`, fold at
//! `mu = -1/4`), and a linear centre (orbits only at the Hopf point). A third state
//! `w' = 1` never returns and is left out of the periodicity, as a multibody model's
//! forward position is.

use kane_core::analysis::periodic::{
    BranchOptions, Flow, HopfType, OrbitOptions, OrbitSpec, continue_from_hopf, hopf_point, orbit,
};
use kane_core::analysis::{DMatrix, DVector};
use std::f64::consts::TAU;

const P0: f64 = 2.0;
const OMEGA: f64 = 3.0;

/// `g(r^2)`: the radial growth rate over r, of `mu = p - P0`.
#[derive(Clone, Copy)]
enum Law {
    Super,
    Sub,
    Linear,
}

struct Normal(Law);

impl Normal {
    /// `g` and `dg/d(r^2)`.
    fn g(&self, mu: f64, r2: f64) -> (f64, f64) {
        match self.0 {
            Law::Super => (mu - r2, -1.0),
            Law::Sub => (mu + r2 - r2 * r2, 1.0 - 2.0 * r2),
            Law::Linear => (mu, 0.0),
        }
    }
}

impl Flow for Normal {
    fn rhs(&mut self, p: f64, _t: f64, x: &DVector<f64>) -> Result<DVector<f64>, String> {
        let (a, b) = (x[0], x[1]);
        let (g, _) = self.g(p - P0, a * a + b * b);
        Ok(DVector::from_vec(vec![
            g * a - OMEGA * b,
            OMEGA * a + g * b,
            1.0,
        ]))
    }

    fn jacobian(&mut self, p: f64, _t: f64, x: &DVector<f64>) -> Result<DMatrix<f64>, String> {
        let (a, b) = (x[0], x[1]);
        let (g, dg) = self.g(p - P0, a * a + b * b);
        Ok(DMatrix::from_row_slice(
            3,
            3,
            &[
                g + 2.0 * a * a * dg,
                2.0 * a * b * dg - OMEGA,
                0.0,
                2.0 * a * b * dg + OMEGA,
                g + 2.0 * b * b * dg,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        ))
    }
}

fn spec() -> OrbitSpec {
    // Periodic in (a, b); the section b = 0 starts the orbit on the positive a axis.
    OrbitSpec {
        periodic: vec![0, 1],
        section: 1,
        base: DVector::zeros(3),
        slaved: vec![],
    }
}

#[test]
fn one_orbit_by_shooting_with_its_multipliers() {
    let mut f = Normal(Law::Super);
    let mu = 0.36;
    let guess = DVector::from_vec(vec![0.5, 0.3, 0.0]);
    let o = orbit(
        &mut f,
        &spec(),
        P0 + mu,
        &guess,
        2.0,
        &OrbitOptions::default(),
    )
    .unwrap();
    assert!((o.x0[0] - mu.sqrt()).abs() < 1e-9, "{}", o.x0[0]);
    assert!((o.period - TAU / OMEGA).abs() < 1e-9);
    assert!(o.residual < 1e-9);
    assert!(o.trivial_multiplier_error < 1e-6);
    // The other multiplier: exp(T * d(g r)/dr at r) = exp(-2 mu T).
    let other = o
        .multipliers
        .iter()
        .map(|m| m.norm())
        .fold(f64::INFINITY, f64::min);
    let want = (-2.0 * mu * o.period).exp();
    assert!((other - want).abs() < 1e-6, "{other} vs {want}");
    assert!(o.stable);
    // The orbit is a circle: its extent in a is the radius.
    assert!((o.peak[0] - mu.sqrt()).abs() < 1e-6);
}

#[test]
fn the_hopf_point_and_its_frequency() {
    let h = hopf_point(&mut Normal(Law::Super), &spec(), 0.5, 5.0, 16).unwrap();
    assert!((h.p - P0).abs() < 1e-10);
    assert!((h.omega - OMEGA).abs() < 1e-9);
    assert!(h.destabilising);
    assert!(hopf_point(&mut Normal(Law::Super), &spec(), 2.5, 5.0, 16).is_err());
}

#[test]
fn supercritical_branch_follows_the_closed_form() {
    let mut f = Normal(Law::Super);
    let s = spec();
    let h = hopf_point(&mut f, &s, 0.5, 5.0, 16).unwrap();
    let mut opts = BranchOptions::new(0, 1e-3, (0.5, P0 + 1.0));
    opts.bound = Some((0, 0.9));
    let b = continue_from_hopf(&mut f, &s, &h, &opts).unwrap();
    assert_eq!(b.kind, HopfType::Supercritical);
    assert!(b.points.len() > 5, "{:?}", b.end);
    for pt in &b.points {
        let o = &pt.orbit;
        let mu = o.p - P0;
        assert!(mu > 0.0);
        assert!((mu - o.x0[0] * o.x0[0]).abs() < 1e-9, "{} {}", o.p, o.x0[0]);
        assert!((o.period - TAU / OMEGA).abs() < 1e-8);
        assert!(o.stable);
    }
    assert!(b.folds.is_empty());
    assert!((b.lowest_stable().unwrap() - P0).abs() < 1e-5);
}

#[test]
fn subcritical_branch_turns_at_the_fold() {
    let mut f = Normal(Law::Sub);
    let s = spec();
    let h = hopf_point(&mut f, &s, 0.5, 5.0, 16).unwrap();
    let mut opts = BranchOptions::new(0, 1e-2, (0.5, P0 + 1.0));
    opts.bound = Some((0, 1.15));
    let b = continue_from_hopf(&mut f, &s, &h, &opts).unwrap();
    assert_eq!(b.kind, HopfType::Subcritical);
    for pt in &b.points {
        let o = &pt.orbit;
        let (r2, mu) = (o.x0[0] * o.x0[0], o.p - P0);
        // On the branch: mu + r^2 - r^4 = 0; stable where d(g r)/dr < 0, r^2 > 1/2.
        assert!((mu + r2 - r2 * r2).abs() < 1e-8, "{mu} {r2}");
        if (r2 - 0.5).abs() > 1e-3 {
            assert_eq!(o.stable, r2 > 0.5, "{mu} {r2}");
        }
    }
    assert_eq!(b.folds.len(), 1, "{:?}", b.folds);
    let fold = P0 - 0.25;
    assert!((b.folds[0] - fold).abs() < 1e-7, "{}", b.folds[0]);
    assert!((b.lowest_stable().unwrap() - fold).abs() < 1e-3);
}

#[test]
fn a_linear_centre_has_orbits_only_at_the_hopf_point() {
    let mut f = Normal(Law::Linear);
    let s = spec();
    let h = hopf_point(&mut f, &s, 0.5, 5.0, 16).unwrap();
    // Away from it, no orbit: the iterate grows or collapses.
    let guess = DVector::from_vec(vec![0.5, 0.0, 0.0]);
    assert!(orbit(&mut f, &s, P0 + 0.1, &guess, 2.0, &OrbitOptions::default()).is_err());
    assert!(orbit(&mut f, &s, P0 - 0.1, &guess, 2.0, &OrbitOptions::default()).is_err());
    let mut opts = BranchOptions::new(0, 1e-3, (0.5, P0 + 1.0));
    opts.bound = Some((0, 1.0));
    let b = continue_from_hopf(&mut f, &s, &h, &opts).unwrap();
    for pt in &b.points {
        assert!((pt.orbit.p - P0).abs() < 1e-8, "{}", pt.orbit.p);
    }
}

#[test]
fn bad_specifications_are_refused() {
    let mut f = Normal(Law::Super);
    let g = DVector::from_vec(vec![0.5, 0.0, 0.0]);
    let bad = |periodic: Vec<usize>, section: usize| OrbitSpec {
        periodic,
        section,
        base: DVector::zeros(3),
        slaved: vec![],
    };
    for s in [
        bad(vec![], 0),
        bad(vec![0, 5], 0),
        bad(vec![0], 1),
        bad(vec![0, 0], 0),
    ] {
        assert!(orbit(&mut f, &s, 2.5, &g, 2.0, &OrbitOptions::default()).is_err());
    }
}
