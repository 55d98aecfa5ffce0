//! Coefficient extraction and collection with respect to chosen symbols.

use crate::poly::Limits;
use crate::{Context, Error, Id, Result, Symbol};

/// One monomial of a polynomial: exponents (in the order the symbols were given) and
/// the coefficient expression.
pub type Monomial = (Vec<u32>, Id);

impl Context {
    /// The coefficients of `expr` as a polynomial in `vars`, sorted by total degree and
    /// then with earlier symbols first. Coefficients are not expanded (products of sums
    /// stay factored). An error when `expr` is not polynomial in `vars` (a variable in a
    /// denominator or inside a function).
    pub fn coefficients(&mut self, expr: Id, vars: &[Symbol]) -> Result<Vec<Monomial>> {
        self.check(expr)?;
        for &v in vars {
            self.check_symbol(v)?;
        }
        let var_ids: Vec<Id> = vars.iter().map(|s| self.sym(*s)).collect();
        let poly = self
            .polys_of(&[expr], &var_ids, Limits::exact(vars.len()))?
            .pop()
            .unwrap_or_default();
        let mut out: Vec<Monomial> = poly
            .terms
            .into_iter()
            .map(|(m, c)| {
                let mut dense = vec![0u32; vars.len()];
                for (v, e) in m {
                    dense[usize::from(v)] = u32::from(e);
                }
                (dense, c)
            })
            .collect();
        out.sort_by(|(a, _), (b, _)| {
            let (da, db): (u32, u32) = (a.iter().sum(), b.iter().sum());
            da.cmp(&db).then_with(|| b.cmp(a))
        });
        Ok(out)
    }

    /// The coefficient of `var^degree` in `expr` (other symbols are coefficients).
    pub fn coefficient(&mut self, expr: Id, var: Symbol, degree: u32) -> Result<Id> {
        Ok(self
            .coefficients(expr, &[var])?
            .into_iter()
            .find(|(m, _)| m[0] == degree)
            .map(|(_, c)| c)
            .unwrap_or(self.zero()))
    }

    /// Split an expression that is affine in `vars` into the coefficient of each
    /// variable and the remainder: `expr = sum(coeffs[i] * vars[i]) + rest`.
    /// An error naming the offending term when `expr` is not affine in `vars`.
    pub fn linear_coefficients(&mut self, expr: Id, vars: &[Symbol]) -> Result<(Vec<Id>, Id)> {
        for &v in vars {
            self.check_symbol(v)?;
        }
        let names: Vec<String> = vars.iter().map(|v| self.name(*v).to_string()).collect();
        let monos = match self.coefficients(expr, vars) {
            Ok(m) => m,
            Err(Error::NotPolynomial { expr, .. }) => {
                return Err(Error::NotLinear {
                    term: expr,
                    symbols: names.clone(),
                });
            }
            Err(e) => return Err(e),
        };
        let mut coeffs = vec![self.zero(); vars.len()];
        let mut rest = self.zero();
        for (m, c) in monos {
            let deg: u32 = m.iter().sum();
            match deg {
                0 => rest = c,
                1 => {
                    let i = m.iter().position(|&e| e == 1).unwrap_or(0);
                    coeffs[i] = c;
                }
                _ => {
                    let term = self.monomial_expr(&m, c, vars);
                    return Err(Error::NotLinear {
                        term: self.to_text_short(term),
                        symbols: names.clone(),
                    });
                }
            }
        }
        Ok((coeffs, rest))
    }

    /// Collect `expr` in powers of `vars`: `sum(coefficient * monomial)`, in the order
    /// of [`Context::coefficients`].
    pub fn collect(&mut self, expr: Id, vars: &[Symbol]) -> Result<Id> {
        let monos = self.coefficients(expr, vars)?;
        let parts: Vec<Id> = monos
            .into_iter()
            .map(|(m, c)| self.monomial_expr(&m, c, vars))
            .collect();
        Ok(self.sum(parts))
    }

    fn monomial_expr(&mut self, m: &[u32], c: Id, vars: &[Symbol]) -> Id {
        let mut items = vec![c];
        for (i, &e) in m.iter().enumerate() {
            for _ in 0..e {
                items.push(self.sym(vars[i]));
            }
        }
        self.product(items)
    }
}
