//! Periodic orbits of `x' = f(p, t, x)`: shooting with the period as unknown and a
//! Poincaré section as phase condition, Floquet multipliers from the monodromy
//! matrix (variational equations with the exact Jacobian), the Hopf point of an
//! equilibrium, and pseudo-arclength continuation of the branch of orbits in the
//! parameter `p` (a forward speed) through folds ([`branch`]).
//!
//! **Which components return.** A multibody state holds coordinates that never
//! return (a wheelset's forward position `x = V t`, its spin angle) or that the
//! right-hand side does not depend on at all (cyclic ones). An [`OrbitSpec`] names
//! the components that must return (`periodic`); the others start every shot from
//! the [`OrbitSpec::base`] state and are left out of the periodicity condition. One
//! periodic component is the **section**: it is held at its base value at `t = 0`
//! (for a lateral velocity, the orbit starts at its turning point), which fixes the
//! phase; the unknowns are the other periodic components at `t = 0` and the period.
//!
//! **Newton.** The residual `x_P(T) - x_P(0)` and its Jacobian `[Φ_PP - I, f_P(x(T)),
//! ψ_P]` (Φ the monodromy matrix from the variational equations `Φ' = J Φ`, for the
//! columns the orbit needs, and `ψ = dx(T)/dp` from `ψ' = J ψ + df/dp`, both
//! integrated on the orbit's own steps) are solved, bordered by one more condition
//! (the parameter fixed, an amplitude fixed, or the pseudo-arclength condition), by
//! a column-pivoted QR. Along a branch the previous orbit's Jacobian serves as a
//! chord, improved by Broyden's update after each step; while the residual is large
//! it is integrated at the looser tolerance of the monodromy (inexact Newton), and
//! convergence is judged only on the accurate integration.
//!
//! ```
//! use kane_core::analysis::periodic::{Flow, OrbitOptions, OrbitSpec, orbit};
//! use kane_core::analysis::{DMatrix, DVector};
//! // The Hopf normal form r' = p r - r^3, theta' = 1 in Cartesian coordinates: for
//! // p > 0 a stable circle of radius sqrt(p) and period 2 pi.
//! struct Normal;
//! impl Flow for Normal {
//!     fn rhs(&mut self, p: f64, _t: f64, x: &DVector<f64>) -> Result<DVector<f64>, String> {
//!         let r2 = x[0] * x[0] + x[1] * x[1];
//!         Ok(DVector::from_vec(vec![(p - r2) * x[0] - x[1], x[0] + (p - r2) * x[1]]))
//!     }
//!     fn jacobian(&mut self, p: f64, _t: f64, x: &DVector<f64>) -> Result<DMatrix<f64>, String> {
//!         let (a, b) = (x[0], x[1]);
//!         let r2 = a * a + b * b;
//!         Ok(DMatrix::from_row_slice(2, 2, &[
//!             p - r2 - 2.0 * a * a, -2.0 * a * b - 1.0,
//!             -2.0 * a * b + 1.0, p - r2 - 2.0 * b * b,
//!         ]))
//!     }
//! }
//! let spec = OrbitSpec { periodic: vec![0, 1], section: 1, base: DVector::zeros(2), slaved: vec![] };
//! let guess = DVector::from_vec(vec![0.4, 0.0]);
//! let o = orbit(&mut Normal, &spec, 0.25, &guess, 6.0, &OrbitOptions::default()).unwrap();
//! assert!((o.x0[0] - 0.5).abs() < 1e-8 && (o.period - std::f64::consts::TAU).abs() < 1e-8);
//! assert!(o.stable);
//! ```

pub mod branch;
mod hopf;
mod shoot;

pub use branch::{Branch, BranchOptions, BranchPoint, HopfType, continue_from_hopf};
pub use hopf::{Hopf, hopf_point};
pub use shoot::{Orbit, flow_with_monodromy, orbit};

use super::ode::OdeOptions;
use nalgebra::{DMatrix, DVector};
use std::fmt;

/// A parametrised vector field with its Jacobian in the state: what the periodic-orbit
/// analysis needs of a model. Generated models with `emit { jacobian }` implement it
/// (the parameter is the speed).
pub trait Flow {
    /// `f(p, t, x)`.
    ///
    /// # Errors
    /// Whatever the model reports (a singular mass matrix, a non-finite value).
    fn rhs(&mut self, p: f64, t: f64, x: &DVector<f64>) -> Result<DVector<f64>, String>;

    /// `d f / d x` at `(p, t, x)`.
    ///
    /// # Errors
    /// As [`Flow::rhs`].
    fn jacobian(&mut self, p: f64, t: f64, x: &DVector<f64>) -> Result<DMatrix<f64>, String>;
}

/// Which components of the state an orbit is periodic in, and the phase condition.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitSpec {
    /// Indices of the components that return after a period.
    pub periodic: Vec<usize>,
    /// The periodic component held at its base value at `t = 0` (the Poincaré
    /// section).
    pub section: usize,
    /// The state every shot starts from in the components that are not periodic, and
    /// the section's value (usually the equilibrium).
    pub base: DVector<f64>,
    /// Components that start at `base[i] + c (x0[j] - base[j])` for `(i, j, c)`, `j`
    /// periodic, and are left out of the periodicity: a coordinate whose rate a
    /// constraint ties to another's, so that it starts on the constraint (a
    /// wheelset's roll, `phi = lambda y / a` to first order) instead of on a
    /// neighbouring solution of the conserved quantity. The monodromy and the
    /// multipliers are taken on the slaved initial states.
    pub slaved: Vec<(usize, usize, f64)>,
}

/// Options of the orbit computations.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitOptions {
    /// The integrator's options for the orbit itself, whose residual Newton drives
    /// below [`OrbitOptions::tolerance`] (so tighter than it).
    pub ode: OdeOptions,
    /// The integrator's options for the orbit with its variational equations (the
    /// monodromy matrix steers Newton and gives the multipliers, which need about
    /// `1e-7`; it costs the Jacobian at every stage, so it is integrated more
    /// loosely), and for the residuals of Newton's first iterations, while they are
    /// far above [`OrbitOptions::tolerance`].
    pub monodromy_ode: OdeOptions,
    /// Newton stops when the scaled residual is below this (default `1e-10`).
    pub tolerance: f64,
    /// Newton iterations at most (default 30).
    pub max_iterations: usize,
    /// A Floquet multiplier counts as outside the unit circle above `1 + this`
    /// (default `1e-6`): the trivial multiplier and those of conserved quantities are
    /// 1 to about the integration tolerance.
    pub multiplier_tolerance: f64,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            ode: OdeOptions {
                rtol: 1e-10,
                atol: 1e-12,
                ..OdeOptions::default()
            },
            monodromy_ode: OdeOptions {
                rtol: 1e-8,
                atol: 1e-11,
                ..OdeOptions::default()
            },
            tolerance: 1e-10,
            max_iterations: 30,
            multiplier_tolerance: 1e-6,
        }
    }
}

/// Why an orbit computation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum OrbitError {
    /// A specification that does not fit the state (an index out of range, a section
    /// that is not periodic, an empty periodic set).
    BadSpec {
        /// What is wrong.
        what: String,
    },
    /// The integration of the orbit failed.
    Integration {
        /// The parameter.
        p: f64,
        /// The integrator's error.
        error: super::ode::OdeError,
    },
    /// Newton did not converge.
    NotConverged {
        /// The parameter at the last iterate.
        p: f64,
        /// Iterations taken.
        iterations: usize,
        /// The last scaled residual.
        residual: f64,
    },
    /// The Newton matrix is singular (a degenerate orbit, or the equilibrium itself).
    Singular {
        /// The parameter.
        p: f64,
    },
    /// The period went non-positive: the iterate collapsed onto the equilibrium.
    Collapsed {
        /// The parameter.
        p: f64,
    },
    /// No Hopf point in the parameter range.
    NoHopf {
        /// Lower end of the range.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// An eigenvalue computation failed.
    Eigen {
        /// What failed.
        what: String,
    },
}

impl fmt::Display for OrbitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OrbitError::BadSpec { what } => write!(f, "bad orbit specification: {what}"),
            OrbitError::Integration { p, error } => {
                write!(f, "integrating the orbit at p = {p} failed: {error}")
            }
            OrbitError::NotConverged {
                p,
                iterations,
                residual,
            } => write!(
                f,
                "the periodic orbit did not converge at p = {p}: residual {residual:e} after \
                 {iterations} Newton iterations"
            ),
            OrbitError::Singular { p } => write!(
                f,
                "the shooting matrix is singular at p = {p} (a degenerate orbit, or the \
                 equilibrium)"
            ),
            OrbitError::Collapsed { p } => write!(
                f,
                "the orbit collapsed onto the equilibrium at p = {p} (period not positive)"
            ),
            OrbitError::NoHopf { lo, hi } => write!(
                f,
                "no Hopf point in [{lo}, {hi}]: no complex pair of the Jacobian crosses the \
                 imaginary axis there, so no branch of orbits starts there"
            ),
            OrbitError::Eigen { what } => write!(f, "eigenvalues failed: {what}"),
        }
    }
}

impl std::error::Error for OrbitError {}

impl OrbitSpec {
    /// The specification a multibody equilibrium suggests, read off the Jacobian `j`
    /// there: a component whose column is zero (the right-hand side does not depend
    /// on it: a forward position, a spin angle, a height nothing acts on) is left out;
    /// a component whose row is `c` times another's (its rate tied to that one's by a
    /// constraint, as a wheelset's roll rate is to its lateral rate, so that
    /// `x_i - c x_j` is conserved) is slaved to it; the rest are periodic. `section`
    /// must be among them.
    ///
    /// # Errors
    /// [`OrbitError::BadSpec`] for a Jacobian of the wrong size or a section that is
    /// not periodic.
    pub fn from_equilibrium(
        j: &DMatrix<f64>,
        base: DVector<f64>,
        section: usize,
    ) -> Result<OrbitSpec, OrbitError> {
        let n = base.len();
        if j.shape() != (n, n) {
            return Err(OrbitError::BadSpec {
                what: format!("a {:?} Jacobian for a state of size {n}", j.shape()),
            });
        }
        let scale = j.amax().max(1e-300);
        let zero_col = |c: usize| j.column(c).iter().all(|v| v.abs() <= 1e-14 * scale);
        let zero_row = |r: usize| j.row(r).iter().all(|v| v.abs() <= 1e-14 * scale);
        // `row_i = c row_k`, `k` a component with a nonzero row of its own.
        let tied = |i: usize| -> Option<(usize, f64)> {
            (0..n)
                .filter(|&k| k != i && !zero_row(k) && !zero_col(k))
                .find_map(|k| {
                    let (ri, rk) = (j.row(i), j.row(k));
                    let piv = (0..n).max_by(|&a, &b| rk[a].abs().total_cmp(&rk[b].abs()))?;
                    let c = ri[piv] / rk[piv];
                    let fits = (0..n).all(|q| {
                        (ri[q] - c * rk[q]).abs()
                            <= 1e-12 * (ri[q].abs() + (c * rk[q]).abs()).max(1e-14 * scale)
                    });
                    (fits && c != 0.0).then_some((k, c))
                })
        };
        let mut periodic = Vec::new();
        let mut slaved = Vec::new();
        for i in 0..n {
            if zero_col(i) {
                continue;
            }
            // The component with the simpler rate stays periodic: the one tied to is
            // `k`; a pair tied both ways slaves the later one.
            if i != section
                && !zero_row(i)
                && let Some((k, c)) = tied(i)
                && tied(k).is_none_or(|(back, _)| back != i || k < i)
            {
                slaved.push((i, k, c));
                continue;
            }
            periodic.push(i);
        }
        // A slaved component's source must itself be periodic.
        slaved.retain(|&(_, k, _)| periodic.contains(&k));
        let spec = OrbitSpec {
            periodic,
            section,
            base,
            slaved,
        };
        spec.check()?;
        Ok(spec)
    }

    /// Check the indices against the state size.
    pub(crate) fn check(&self) -> Result<(), OrbitError> {
        let n = self.base.len();
        let bad = |what: String| Err(OrbitError::BadSpec { what });
        if self.periodic.is_empty() {
            return bad("no periodic component".into());
        }
        if let Some(&i) = self.periodic.iter().find(|&&i| i >= n) {
            return bad(format!("component {i} of a state of size {n}"));
        }
        if !self.periodic.contains(&self.section) {
            return bad(format!(
                "the section {} is not among the periodic components",
                self.section
            ));
        }
        for (k, i) in self.periodic.iter().enumerate() {
            if self.periodic[..k].contains(i) {
                return bad(format!("component {i} listed twice"));
            }
        }
        for &(i, j, c) in &self.slaved {
            if i >= n || j >= n || !c.is_finite() {
                return bad(format!(
                    "a slaved component ({i} from {j}, {c}) out of range"
                ));
            }
            if self.periodic.contains(&i) || !self.periodic.contains(&j) {
                return bad(format!(
                    "slaved component {i} must not be periodic and {j} must be"
                ));
            }
        }
        if let Some(i) = self.base.iter().position(|v| !v.is_finite()) {
            return bad(format!("component {i} of the base state is not finite"));
        }
        Ok(())
    }

    /// The columns of the monodromy matrix the orbit needs: the periodic components
    /// and the slaved ones (whose columns are added to their sources'), ascending.
    pub(crate) fn monodromy_columns(&self) -> Vec<usize> {
        let mut cols: Vec<usize> = self.periodic.clone();
        cols.extend(self.slaved.iter().map(|&(i, _, _)| i));
        cols.sort_unstable();
        cols.dedup();
        cols
    }

    /// The periodic components other than the section: the unknowns with the period.
    pub(crate) fn free(&self) -> Vec<usize> {
        self.periodic
            .iter()
            .copied()
            .filter(|&i| i != self.section)
            .collect()
    }
}
