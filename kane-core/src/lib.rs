//! # kane-core
//!
//! The engine behind [`kane`](https://docs.rs/kane): a small exact computer algebra
//! system built for multibody dynamics by Kane's method.
//!
//! Expressions live in a [`Context`], an arena of hash-consed nodes: equal canonical
//! expressions share one [`Id`]. Nodes are exact rationals, symbols with roles
//! (parameter, coordinate, speed, derivative, time), canonical sums and products,
//! integer powers, `sin`, `cos`, `tan` and `sqrt`. Every operation walks the DAG
//! iteratively in id order and memoises per node.
//!
//! The [`analysis`] module is the numeric runtime: state matrices, eigenvalues and
//! modes over nalgebra matrices, and critical speeds by eigenvalues or Routh–Hurwitz.
//!
//! ```
//! use kane_core::{Context, Orders, Role};
//! let mut cx = Context::new();
//! let psi = cx.symbol("psi", Role::Coordinate).unwrap();
//! let lambda = cx.symbol("lambda", Role::Parameter).unwrap();
//! let (p, l) = (cx.sym(psi), cx.sym(lambda));
//! // sin(psi) * (1 + lambda) / cos(psi), first order in psi and in lambda:
//! let s = cx.sin(p);
//! let c = cx.cos(p);
//! let one = cx.one();
//! let num = cx.add(one, l);
//! let e = cx.product([s, num]);
//! let e = cx.div(e, c).unwrap();
//! let orders = Orders::new().group("states", 1, &[psi]).group("lambda", 1, &[lambda]);
//! let t = cx.truncate(e, &orders).unwrap();
//! assert_eq!(cx.to_text(t), "psi + lambda*psi");
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

#[cfg(feature = "numeric")]
pub mod analysis;
mod build;
mod collect;
mod context;
mod diff;
mod error;
mod eval;
mod expand;
pub mod func;
mod hash;
mod laurent;
mod linsolve;
mod listing;
pub mod mechanics;
mod memo;
mod node;
mod parse;
mod poly;
mod print;
mod rational;
mod rebuild;
pub mod reference;
pub mod runtime;
mod rust;
mod subs;
mod symbol;
mod trig;
mod truncate;
mod units;

pub use build::MAX_NUMBER_BITS;
pub use collect::Monomial;
pub use context::{Context, FOREIGN, Id};
pub use error::{Error, Result};
pub use eval::Tape;
pub use func::{Assumption, Func, Piece, RustForm, UserFunction};
pub use laurent::{Laurent, MAX_LAURENT_DEGREE};
pub use listing::{Definition, Intermediates};
pub use node::{Node, PRODUCT_SPLICE_LIMIT, SUM_SPLICE_LIMIT};
pub use print::latex_name;
pub use rational::Rational;
pub use rust::{RustCode, RustSource, identifier};
pub use symbol::{Role, Symbol, SymbolInfo};
pub use truncate::Orders;
pub use units::Unit;
