//! Models built with kane. The flagship Tu (2020) wheelset and the bogie arrive with
//! their issues; this crate exists now so the workspace has its final shape.
#![warn(missing_docs)]
#![forbid(unsafe_code)]
