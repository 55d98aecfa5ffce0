//! Numeric stability analysis of linearised equations of motion.
//!
//! The symbolic side of the crate derives `M q'' + C q' + K q = 0` (or `q' = T u`,
//! `M u' + C u + K q = 0`) with entries that depend on parameters such as a forward
//! speed `v`. This module works on the numbers: it assembles the state matrix `A`
//! of `x' = A x` ([`state_matrix_second_order`], [`state_matrix_kinematic`],
//! [`state_matrix_first_order`]), computes its [`eigenvalues`], [`modes`] and
//! [`mode_shape`]s, and finds the speed at which stability changes by two independent
//! routes:
//!
//! * [`critical_speed`]: from the eigenvalues (Hessenberg QR iteration);
//! * [`critical_speed_routh`]: from the [`characteristic_polynomial`] (Hessenberg
//!   reduction and La Budde's recurrence, no eigenvalue solver) by the Routh–Hurwitz
//!   criterion ([`hurwitz_determinants`], [`routh_stable`]).
//!
//! # Tolerances
//!
//! Every relative tolerance refers to the **spectral scale** of the state matrix
//! ([`spectral_scale`]): the Frobenius norm of its *balanced* form `D^-1 A D`, where
//! `D` is the diagonal matrix of powers of two that equalises row and column sizes
//! (the eigenvalues are unchanged). It bounds every eigenvalue modulus, and the
//! rounding noise of the computed real parts is about `ε` times it.
//!
//! Both searches use one verdict: a speed is *unstable* when some root has real part
//! above the threshold `σ` of [`Tolerance`] (default `1e-10 · spectral_scale`). The
//! eigenvalue route compares the largest real part with `σ`; the Routh route tests the
//! polynomial shifted by `σ`, `p(s + σ)`, for strict Hurwitz stability. Roots within
//! `σ` of the imaginary axis therefore count as *not growing* on both routes, which is
//! what makes a marginally stable, conservative system (a rolling disc above its
//! critical speed, whose computed real parts are `±1e-15` noise) come out stable.
//!
//! Both searches scan a continuous stability margin whose sign is that verdict at
//! [`CriticalSpeedOptions::samples`] speeds (16 by default) from the lower end up, and
//! narrow the first change by the ITP root finder, with reused buffers: after the
//! first speed, an evaluation allocates nothing beyond the matrix `state_at` returns.
//!
//! ```
//! use kane_core::analysis::{CriticalSpeedOptions, DMatrix, Direction, critical_speed,
//!     critical_speed_routh};
//! // x'' + (v^2 - 1) x = 0: a real root grows below v = 1; above, x oscillates forever.
//! let a = |v: f64| Ok(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0 - v * v, 0.0]));
//! let opts = CriticalSpeedOptions::default();
//! let by_eig = critical_speed(a, 0.5, 2.0, &opts).unwrap();
//! let by_routh = critical_speed_routh(a, 0.5, 2.0, &opts).unwrap();
//! assert_eq!(by_eig.direction, Direction::BecomesStable);
//! assert!((by_eig.speed - 1.0).abs() < 1e-9 && (by_routh.speed - 1.0).abs() < 1e-9);
//! ```

mod certify;
mod charpoly;
mod check;
mod critical;
mod error;
mod illinois;
mod kernel;
mod modes;
pub mod ode;
mod options;
pub mod periodic;
pub mod response;
mod roots;
mod routh;
mod scale;
mod search;
mod shape;
mod spare;
mod state;
pub mod steady;

pub use certify::{Change, Route, Stability, StabilityOptions, Window, stability};
pub use charpoly::characteristic_polynomial;
pub use critical::critical_speed;
pub use error::{AnalysisError, Result};
pub use modes::{Mode, eigenvalues, leading_eigenvalue, max_real_part, modes};
pub use options::{CriticalSpeedOptions, Crossing, Direction, Tolerance};
pub use routh::{critical_speed_routh, hurwitz_determinants, routh_stable};
pub use scale::spectral_scale;
pub use shape::mode_shape;
pub use state::{state_matrix_first_order, state_matrix_kinematic, state_matrix_second_order};

/// The nalgebra types of the analysis API, re-exported so that users need no direct
/// dependency on nalgebra.
pub use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};
