//! Numeric evaluation of derived equations: the nonlinear right-hand side for
//! integration, and the state matrix of the linear forms, as nalgebra values.

use super::{Derivation, KaneEquations, LinearForms};
use crate::analysis;
use crate::{Context, Error, Id, Result, Symbol, Tape};
use nalgebra::{DMatrix, DVector};

/// Values of symbols by name-free lookup: parameters from the caller, states from a
/// slice.
fn lookup(
    slots: &[(Symbol, usize)],
    x: &[f64],
    time: Option<(Symbol, f64)>,
    params: &dyn Fn(Symbol) -> Option<f64>,
    s: Symbol,
) -> Option<f64> {
    if let Some(&(_, i)) = slots.iter().find(|(k, _)| *k == s) {
        return x.get(i).copied();
    }
    if let Some((t, v)) = time
        && t == s
    {
        return Some(v);
    }
    params(s)
}

/// The full nonlinear first-order system `q' = f(q, u, t)`, `M u' = f(q, u, t)` with
/// the state `x = [q (every coordinate); u (independent speeds)]`.
pub struct NonlinearRhs {
    slots: Vec<(Symbol, usize)>,
    n_q: usize,
    n_u: usize,
    time: Option<Symbol>,
    tape: Tape,
    names: Vec<String>,
}

impl NonlinearRhs {
    /// Compile the equations of a derivation.
    pub fn new(cx: &Context, d: &Derivation<'_>, eqs: &KaneEquations) -> Result<Self> {
        let n_q = d.constrained_kinematic.len();
        let n_u = eqs.speeds.len();
        let mut slots: Vec<(Symbol, usize)> = Vec::with_capacity(n_q + n_u);
        let mut roots: Vec<Id> = Vec::with_capacity(n_q + n_u * (n_u + 1));
        for (i, &(q, r)) in d.constrained_kinematic.iter().enumerate() {
            slots.push((q, i));
            roots.push(r);
        }
        for (j, &u) in eqs.speeds.iter().enumerate() {
            slots.push((u, n_q + j));
        }
        roots.extend(eqs.mass.iter().flatten().copied());
        roots.extend(eqs.forcing.iter().copied());
        Ok(NonlinearRhs {
            slots,
            n_q,
            n_u,
            time: d.model.time,
            tape: cx.compile(&roots)?,
            names: eqs.speeds.iter().map(|s| cx.name(*s).to_string()).collect(),
        })
    }

    /// Length of the state vector.
    pub fn len(&self) -> usize {
        self.n_q + self.n_u
    }

    /// True for a system without states.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `x'` at time `t`; `params` gives every parameter's value.
    pub fn eval(
        &self,
        t: f64,
        x: &[f64],
        params: &dyn Fn(Symbol) -> Option<f64>,
    ) -> Result<Vec<f64>> {
        if x.len() != self.len() {
            return Err(Error::ShapeMismatch {
                expected: format!("a state of length {}", self.len()),
                found: format!("length {}", x.len()),
            });
        }
        let time = self.time.map(|s| (s, t));
        let v = self
            .tape
            .eval(&|s| lookup(&self.slots, x, time, params, s))?;
        let (n_q, n_u) = (self.n_q, self.n_u);
        let m = DMatrix::from_row_slice(n_u, n_u, &v[n_q..n_q + n_u * n_u]);
        let f = DVector::from_column_slice(&v[n_q + n_u * n_u..]);
        let accel = m.lu().solve(&f).ok_or_else(|| Error::SingularSystem {
            unknowns: self.names.iter().map(|n| format!("{n}'")).collect(),
            rank: 0,
        })?;
        let mut out = v[..n_q].to_vec();
        out.extend(accel.iter());
        Ok(out)
    }
}

/// The linear forms compiled for evaluation: `x = [q_s; u]`, `x' = A x` with
/// `A = [[R, T], [-M^-1 K, -M^-1 C]]`.
pub struct StateMatrix {
    n_q: usize,
    n_u: usize,
    tape: Tape,
}

impl StateMatrix {
    /// Compile the matrices of `forms`.
    pub fn new(cx: &Context, forms: &LinearForms) -> Result<Self> {
        let mut roots: Vec<Id> = Vec::new();
        for m in [&forms.mass, &forms.damping, &forms.stiffness] {
            roots.extend(m.iter().flatten().copied());
        }
        for m in [&forms.rates_speeds, &forms.rates_coordinates] {
            roots.extend(m.iter().flatten().copied());
        }
        Ok(StateMatrix {
            n_q: forms.coordinates.len(),
            n_u: forms.speeds.len(),
            tape: cx.compile(&roots)?,
        })
    }

    /// The matrices `(M, C, K, T, R)` at the given parameter values.
    pub fn matrices(&self, params: &dyn Fn(Symbol) -> Option<f64>) -> Result<[DMatrix<f64>; 5]> {
        let v = self.tape.eval(params)?;
        let (q, u) = (self.n_q, self.n_u);
        let mut at = 0;
        let mut take = |r: usize, c: usize| {
            let m = DMatrix::from_row_slice(r, c, &v[at..at + r * c]);
            at += r * c;
            m
        };
        let m = take(u, u);
        let c = take(u, u);
        let k = take(u, q);
        let t = take(q, u);
        let r = take(q, q);
        Ok([m, c, k, t, r])
    }

    /// The state matrix `A` at the given parameter values: `E x' = F x` with
    /// `E = diag(I, M)`, `F = [[R, T], [-K, -C]]`, solved for `x'`. A singular mass
    /// matrix is [`analysis::AnalysisError::SingularMassMatrix`].
    pub fn at(&self, params: &dyn Fn(Symbol) -> Option<f64>) -> analysis::Result<DMatrix<f64>> {
        let [m, c, k, t, r] = self.matrices(params)?;
        let (q, u) = (self.n_q, self.n_u);
        let mut e = DMatrix::identity(q + u, q + u);
        e.view_mut((q, q), (u, u)).copy_from(&m);
        let mut f = DMatrix::zeros(q + u, q + u);
        f.view_mut((0, 0), (q, q)).copy_from(&r);
        f.view_mut((0, q), (q, u)).copy_from(&t);
        f.view_mut((q, 0), (u, q)).copy_from(&(-k));
        f.view_mut((q, q), (u, u)).copy_from(&(-c));
        analysis::state_matrix_first_order(&e, &f)
    }
}
