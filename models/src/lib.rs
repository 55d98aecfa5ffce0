//! Models built with kane: the flagship Tu (2020) wheelset ([`wheelset`]) and a bogie
//! of two of them ([`bogie`]), declared with `kane::model!`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod bogie;
pub mod onset;
pub mod reference;
pub mod wheelset;

pub use bogie::Bogie;
pub use reference::{CorrectedEq93, GargDukkipatiEq97, GargDukkipatiEq97Reported, PrintedEq93};
pub use wheelset::{Wheelset, WheelsetLiteral, WheelsetOnRails};
