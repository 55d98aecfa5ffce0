//! Models built with kane: the flagship Tu (2020) wheelset ([`wheelset`]), declared
//! with `kane::model!`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod reference;
pub mod wheelset;

pub use reference::{CorrectedEq93, GargDukkipatiEq97, GargDukkipatiEq97Reported, PrintedEq93};
pub use wheelset::{Wheelset, WheelsetLiteral, WheelsetOnRails};
