//! Multibody kinematics on the expression engine (the start of the mechanics layer):
//! reference frames by chains of simple rotations, and vectors with components in
//! any frame.

mod frame;
mod vector;

pub use frame::{Axis, Frame, Frames};
pub use vector::Vector;
