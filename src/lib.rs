//! # kane
//!
//! Equations of motion of multibody systems by Kane's method, derived and linearised at
//! compile time. This facade re-exports the symbolic engine ([`core`]) and the
//! `model!` macro.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub use kane_core as core;
pub use kane_derive::model;
