//! Models built with kane: the flagship Tu (2020) wheelset ([`wheelset`]), declared
//! with `kane::model!`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod wheelset;

pub use wheelset::{Wheelset, WheelsetLiteral};
