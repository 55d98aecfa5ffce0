//! The trait every generated model implements, so analysis code is generic over models.

use nalgebra::DMatrix;

/// A model linearised about an operating point that depends on one speed parameter
/// (the forward speed `V` of a rail vehicle, say).
pub trait LinearModel {
    /// Number of states of the linear first-order form.
    const STATES: usize;

    /// Names of the states, in order: the state coordinates, then the speeds.
    fn state_names(&self) -> &'static [&'static str];

    /// The state matrix `A` of `x' = A x` at the given speed parameter.
    fn state_matrix_dyn(&self, speed: f64) -> Result<DMatrix<f64>, kane_core::Error>;
}
