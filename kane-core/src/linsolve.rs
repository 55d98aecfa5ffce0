//! Symbolic linear systems `A X = B` by Gaussian elimination on the DAG.
//!
//! Entries are combined as shared DAG nodes, so the result grows like `n^3` nodes
//! (not exponentially, as cofactor expansion or tree-expanded elimination would).
//! Pivots are chosen by magnitude at a fixed pseudo-random probe point: an entry that is
//! not canonically zero but vanishes identically (say `sin(x)^2 + cos(x)^2 - 1`) is never
//! taken as a pivot, and a singular system is reported instead of dividing by zero.

use crate::hash::StructHasher;
use crate::{Context, Error, Id, Result, Symbol};

/// Relative size below which a probed pivot counts as zero.
const PIVOT_TOL: f64 = 1e-9;

impl Context {
    /// Deterministic probe value of a symbol, in [0.55, 1.45], a function of its name.
    pub(crate) fn probe_value(&self, s: Symbol) -> f64 {
        let mut h = StructHasher::new(0x5eed);
        h.bytes(self.name(s).as_bytes());
        let bits = (h.finish128() >> 75) as u64; // 53 bits
        0.55 + 0.9 * (bits as f64 / (1u64 << 53) as f64)
    }

    /// Solve `A X = B` for `X` (`A` is `n x n`, `B` is `n x m`). `names` labels the
    /// unknowns in a singular-system error (defaults to `x0, x1, ...`).
    pub fn solve_linear(
        &mut self,
        a: &[Vec<Id>],
        b: &[Vec<Id>],
        names: Option<&[String]>,
    ) -> Result<Vec<Vec<Id>>> {
        self.solve_linear_probed(a, b, names, &|_| None)
    }

    /// [`Context::solve_linear`] with pivots chosen by magnitude at a given point:
    /// `probe(s)` overrides the pseudo-random probe value of `s`. Passing an operating
    /// point (states at zero, say) picks pivots that do not vanish there, so the
    /// solution can be expanded about it.
    pub fn solve_linear_probed(
        &mut self,
        a: &[Vec<Id>],
        b: &[Vec<Id>],
        names: Option<&[String]>,
        probe: &dyn Fn(Symbol) -> Option<f64>,
    ) -> Result<Vec<Vec<Id>>> {
        let n = a.len();
        if b.len() != n || a.iter().any(|row| row.len() != n) {
            return Err(Error::ShapeMismatch {
                expected: format!("square A ({n} x {n}) and B with {n} rows"),
                found: format!(
                    "A rows of lengths {:?}, B with {} rows",
                    a.iter().map(Vec::len).collect::<Vec<_>>(),
                    b.len()
                ),
            });
        }
        let m = b.first().map_or(0, Vec::len);
        if b.iter().any(|row| row.len() != m) {
            return Err(Error::ShapeMismatch {
                expected: format!("B rows of equal length {m}"),
                found: format!("{:?}", b.iter().map(Vec::len).collect::<Vec<_>>()),
            });
        }
        for &id in a.iter().flatten().chain(b.iter().flatten()) {
            self.check(id)?;
        }
        let mut a: Vec<Vec<Id>> = a.to_vec();
        let mut b: Vec<Vec<Id>> = b.to_vec();
        // Numerical shadow of A at the probe point.
        let flat: Vec<Id> = a.iter().flatten().copied().collect();
        let tape = self.compile(&flat)?;
        let vals = tape.eval(&|s| probe(s).or_else(|| Some(self.probe_value(s))))?;
        let mut na: Vec<Vec<f64>> = vals.chunks(n.max(1)).map(<[f64]>::to_vec).collect();
        na.truncate(n);
        let scale = vals
            .iter()
            .filter(|v| v.is_finite())
            .fold(1.0f64, |acc, v| acc.max(v.abs()));
        let mut singular: Vec<usize> = Vec::new();
        let mut pivot_row_of: Vec<Option<usize>> = vec![None; n];
        let mut row = 0usize;
        for k in 0..n {
            let mut best: Option<(usize, f64)> = None;
            for (r, nrow) in na.iter().enumerate().skip(row) {
                if self.is_zero(a[r][k]) {
                    continue;
                }
                let v = nrow[k].abs();
                if v.is_finite() && v > PIVOT_TOL * scale && best.is_none_or(|(_, bv)| v > bv) {
                    best = Some((r, v));
                }
            }
            let Some((p, _)) = best else {
                singular.push(k);
                continue;
            };
            a.swap(row, p);
            b.swap(row, p);
            na.swap(row, p);
            let piv = a[row][k];
            for i in row + 1..n {
                if self.is_zero(a[i][k]) {
                    continue;
                }
                let f = self.div(a[i][k], piv)?;
                let nf = na[i][k] / na[row][k];
                for j in k + 1..n {
                    if !self.is_zero(a[row][j]) {
                        let t = self.mul(f, a[row][j]);
                        a[i][j] = self.sub(a[i][j], t);
                        na[i][j] -= nf * na[row][j];
                    }
                }
                let pivot_rhs = b[row].clone();
                for (bij, &brj) in b[i].iter_mut().zip(&pivot_rhs) {
                    if !self.is_zero(brj) {
                        let t = self.mul(f, brj);
                        *bij = self.sub(*bij, t);
                    }
                }
                a[i][k] = self.zero();
                na[i][k] = 0.0;
            }
            pivot_row_of[k] = Some(row);
            row += 1;
        }
        if !singular.is_empty() {
            let unknowns = singular
                .iter()
                .map(|&k| match names {
                    Some(ns) if k < ns.len() => ns[k].clone(),
                    _ => format!("x{k}"),
                })
                .collect();
            return Err(Error::SingularSystem {
                unknowns,
                rank: n - singular.len(),
            });
        }
        let mut x: Vec<Vec<Id>> = vec![vec![self.zero(); m]; n];
        for k in (0..n).rev() {
            let r = pivot_row_of[k].unwrap_or(k);
            for j in 0..m {
                let mut parts = vec![b[r][j]];
                for c in k + 1..n {
                    if !self.is_zero(a[r][c]) && !self.is_zero(x[c][j]) {
                        let t = self.mul(a[r][c], x[c][j]);
                        parts.push(self.neg(t));
                    }
                }
                let s = self.sum(parts);
                x[k][j] = self.div(s, a[r][k])?;
            }
        }
        Ok(x)
    }

    /// Solve the equations `eqs[i] = 0`, affine in `unknowns`, for the unknowns.
    /// Errors name a term that is not linear, or the unknowns left undetermined.
    pub fn solve_affine(&mut self, eqs: &[Id], unknowns: &[Symbol]) -> Result<Vec<Id>> {
        if eqs.len() != unknowns.len() {
            return Err(Error::ShapeMismatch {
                expected: format!(
                    "{} equations for {} unknowns",
                    unknowns.len(),
                    unknowns.len()
                ),
                found: format!("{} equations", eqs.len()),
            });
        }
        let mut a = Vec::with_capacity(eqs.len());
        let mut b = Vec::with_capacity(eqs.len());
        for &e in eqs {
            let (coeffs, rest) = self.linear_coefficients(e, unknowns)?;
            a.push(coeffs);
            b.push(vec![self.neg(rest)]);
        }
        let names: Vec<String> = unknowns.iter().map(|s| self.name(*s).to_string()).collect();
        let x = self.solve_linear(&a, &b, Some(&names))?;
        Ok(x.into_iter().map(|row| row[0]).collect())
    }
}
