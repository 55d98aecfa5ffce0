//! The trait every generated model implements, so analysis code is generic over models.

use kane_core::analysis::{
    self, AnalysisError, CriticalSpeedOptions, Crossing, Mode, critical_speed, critical_speed_routh,
};
use nalgebra::DMatrix;

/// A model linearised about an operating point that depends on one speed parameter
/// (the forward speed `V` of a rail vehicle, say).
pub trait LinearModel {
    /// Number of states of the linear first-order form.
    const STATES: usize;

    /// Names of the states, in order: the state coordinates, then the speeds.
    fn state_names(&self) -> &'static [&'static str];

    /// The state matrix `A` of `x' = A x` at the given speed parameter.
    fn state_matrix_dyn(&self, speed: f64) -> Result<DMatrix<f64>, AnalysisError>;

    /// Eigenvalues, frequencies and damping ratios at a speed.
    fn modes(&self, speed: f64) -> Result<Vec<Mode>, AnalysisError> {
        analysis::modes(&self.state_matrix_dyn(speed)?)
    }

    /// The speed in `[lo, hi]` where the largest real part of the eigenvalues crosses
    /// zero (see [`critical_speed`]).
    fn critical_speed(&self, lo: f64, hi: f64) -> Result<Crossing, AnalysisError> {
        critical_speed(
            |v| self.state_matrix_dyn(v),
            lo,
            hi,
            &CriticalSpeedOptions::default(),
        )
    }

    /// [`LinearModel::critical_speed`] with explicit options (a looser tolerance for
    /// marginally stable, conservative models, say).
    fn critical_speed_with(
        &self,
        lo: f64,
        hi: f64,
        opts: &CriticalSpeedOptions,
    ) -> Result<Crossing, AnalysisError> {
        critical_speed(|v| self.state_matrix_dyn(v), lo, hi, opts)
    }

    /// [`LinearModel::critical_speed_routh`] with explicit options.
    fn critical_speed_routh_with(
        &self,
        lo: f64,
        hi: f64,
        opts: &CriticalSpeedOptions,
    ) -> Result<Crossing, AnalysisError> {
        critical_speed_routh(|v| self.state_matrix_dyn(v), lo, hi, opts)
    }

    /// The same crossing by the Routh-Hurwitz criterion on the characteristic
    /// polynomial (see [`critical_speed_routh`]).
    fn critical_speed_routh(&self, lo: f64, hi: f64) -> Result<Crossing, AnalysisError> {
        critical_speed_routh(
            |v| self.state_matrix_dyn(v),
            lo,
            hi,
            &CriticalSpeedOptions::default(),
        )
    }
}
