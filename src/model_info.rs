//! What every generated model says about itself, for tools that work on any model
//! (the command line of `kane::cli`, parameter files, reports).

use crate::{Equation, Parameter};

/// A generated model's name, parameter table and equations.
pub trait ModelInfo: Sized + 'static {
    /// The model's name, as declared.
    const NAME: &'static str;

    /// Every parameter by name, with its unit and accessors, in declaration order.
    fn parameters() -> &'static [Parameter<Self>];

    /// Every derived equation, with its kind, as text and LaTeX.
    fn equations() -> &'static [Equation];

    /// The state of the nonlinear `rhs` by name (`NONLINEAR_STATE_NAMES`), empty when
    /// the model does not emit it.
    fn nonlinear_state_names() -> &'static [&'static str] {
        &[]
    }
}
