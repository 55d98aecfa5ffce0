//! SVG plots: `kane::plot` (the command line's figures), re-exported for the reports
//! and figures of this crate.

pub use kane::plot::{Panel, PlotError, Series, svg};
