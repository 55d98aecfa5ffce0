//! Numeric stability analysis of linearised equations of motion.
//!
//! The symbolic side of the crate derives `M q'' + C q' + K q = 0` (or `q' = T u`,
//! `M u' + C u + K q = 0`) with entries that depend on parameters such as a forward
//! speed `v`. This module works on the numbers: it assembles the state matrix `A`
//! of `x' = A x` ([`state_matrix_second_order`], [`state_matrix_kinematic`],
//! [`state_matrix_first_order`]), computes its [`eigenvalues`], [`modes`] and
//! [`mode_shape`]s, and finds the speed at which stability changes from the
//! eigenvalues ([`critical_speed`]).
//!
//! Relative tolerances refer to the spectral scale of the state matrix
//! ([`spectral_scale`]); roots within the threshold of [`Tolerance`] of the imaginary
//! axis count as not growing, so a marginally stable, conservative system is stable.

mod check;
mod critical;
mod error;
mod modes;
mod options;
mod scale;
mod search;
mod shape;
mod state;

pub use critical::critical_speed;
pub use error::{AnalysisError, Result};
pub use modes::{Mode, eigenvalues, leading_eigenvalue, max_real_part, modes};
pub use options::{CriticalSpeedOptions, Crossing, Direction, Tolerance};
pub use scale::spectral_scale;
pub use shape::mode_shape;
pub use state::{state_matrix_first_order, state_matrix_kinematic, state_matrix_second_order};

/// The nalgebra types of the analysis API, re-exported so that users need no direct
/// dependency on nalgebra.
pub use nalgebra::{Complex, DMatrix, DVector};
