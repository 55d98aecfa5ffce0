//! Numeric stability analysis of linearised equations of motion.
//!
//! The symbolic side of the crate derives `M q'' + C q' + K q = 0` (or `q' = T u`,
//! `M u' + C u + K q = 0`) with entries that depend on parameters such as a forward
//! speed `v`. This module works on the numbers: it assembles the state matrix `A`
//! of `x' = A x` ([`state_matrix_second_order`], [`state_matrix_kinematic`],
//! [`state_matrix_first_order`]).

mod check;
mod error;
mod scale;
mod state;

pub use error::{AnalysisError, Result};
pub use scale::spectral_scale;
pub use state::{state_matrix_first_order, state_matrix_kinematic, state_matrix_second_order};

/// The nalgebra types of the analysis API, re-exported so that users need no direct
/// dependency on nalgebra.
pub use nalgebra::{Complex, DMatrix, DVector};
