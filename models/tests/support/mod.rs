//! Checks shared by the model tests.

use kane::LinearModel;
use kane::core::analysis::Crossing;

/// The critical speed in 5-150 m/s by both analysis routes, agreeing to `tol`
/// relative; a Hopf crossing (hunting, not a divergence); every mode decaying 1 %
/// below it and one growing 1 % above. Returns the eigenvalue route's crossing.
pub fn hunting_by_both_routes<M: LinearModel>(m: &M, tol: f64) -> Crossing {
    let eig = m.critical_speed(5.0, 150.0).unwrap();
    let routh = m.critical_speed_routh(5.0, 150.0).unwrap();
    assert!(
        (eig.speed - routh.speed).abs() < tol * eig.speed,
        "eigenvalues {} m/s, Routh {} m/s",
        eig.speed,
        routh.speed
    );
    assert!(
        eig.frequency_hz > 0.0,
        "a Hopf crossing (hunting), not a divergence"
    );
    let growth = |v: f64| {
        m.modes(v)
            .unwrap()
            .iter()
            .map(|x| x.eigenvalue.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(growth(0.99 * eig.speed) < 0.0);
    assert!(growth(1.01 * eig.speed) > 0.0);
    eig
}
