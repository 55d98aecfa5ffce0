//! Numeric stability analysis of linearised equations of motion.
//!
//! The symbolic side of the crate derives `M q'' + C q' + K q = 0` (or `q' = T u`,
//! `M u' + C u + K q = 0`) with entries that depend on parameters such as a forward
//! speed `v`. This module works on the numbers: it assembles the state matrix `A`
//! of `x' = A x` ([`state_matrix_second_order`], [`state_matrix_kinematic`],
//! [`state_matrix_first_order`]), computes its [`eigenvalues`], [`modes`] and
//! [`mode_shape`]s.

mod check;
mod error;
mod modes;
mod scale;
mod shape;
mod state;

pub use error::{AnalysisError, Result};
pub use modes::{Mode, eigenvalues, leading_eigenvalue, max_real_part, modes};
pub use scale::spectral_scale;
pub use shape::mode_shape;
pub use state::{state_matrix_first_order, state_matrix_kinematic, state_matrix_second_order};

/// The nalgebra types of the analysis API, re-exported so that users need no direct
/// dependency on nalgebra.
pub use nalgebra::{Complex, DMatrix, DVector};
