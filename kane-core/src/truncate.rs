//! Truncation by order of small quantities, in several independent groups at once.

use crate::poly::Limits;
use crate::{Context, Error, Id, Result, Symbol};

/// Groups of small quantities, each with its own maximum order.
///
/// `Orders::new().group("states", 1, &[psi, y, u3, u5]).group("lambda", 1, &[lambda])`
/// keeps terms of at most first order in the states *and* at most first order in
/// `lambda`: `lambda * psi` is kept, `psi^2` and `lambda^2` are dropped.
#[derive(Clone, Debug, Default)]
pub struct Orders {
    groups: Vec<(String, u32, Vec<Symbol>)>,
}

impl Orders {
    /// No groups yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a group of symbols that are small of the same order, keeping terms up to
    /// total degree `order` in them.
    pub fn group(mut self, name: &str, order: u32, symbols: &[Symbol]) -> Self {
        self.groups
            .push((name.to_string(), order, symbols.to_vec()));
        self
    }

    /// Add a group by symbol names; an error names the first unknown one.
    pub fn group_named(
        self,
        ctx: &Context,
        name: &str,
        order: u32,
        symbols: &[&str],
    ) -> Result<Self> {
        let syms = symbols
            .iter()
            .map(|s| ctx.lookup(s))
            .collect::<Result<Vec<_>>>()?;
        Ok(self.group(name, order, &syms))
    }

    /// The groups: name, order, symbols.
    pub fn groups(&self) -> &[(String, u32, Vec<Symbol>)] {
        &self.groups
    }

    /// Variables and limits, validated against `ctx`.
    pub(crate) fn limits(&self, ctx: &Context) -> Result<(Vec<Id>, Limits)> {
        let mut vars = Vec::new();
        let mut group_of = Vec::new();
        let mut orders = Vec::new();
        let mut seen: Vec<Symbol> = Vec::new();
        for (g, (name, order, syms)) in self.groups.iter().enumerate() {
            if syms.is_empty() {
                return Err(Error::BadTruncation {
                    reason: format!("group `{name}` has no symbols"),
                });
            }
            for &s in syms {
                ctx.check_symbol(s)?;
                if seen.contains(&s) {
                    return Err(Error::BadTruncation {
                        reason: format!("symbol `{}` is in more than one group", ctx.name(s)),
                    });
                }
                seen.push(s);
                vars.push(ctx.sym(s));
                group_of.push(g);
            }
            orders.push(*order);
        }
        Ok((vars, Limits { group_of, orders }))
    }
}

impl Context {
    /// Truncate `expr` by the orders of its small quantities: the multivariate Taylor
    /// polynomial about the point where every small quantity is zero, keeping only
    /// monomials within every group's order. sin, cos, tan, sqrt and division are
    /// expanded about their constant part; an error when that part is zero where the
    /// function is not analytic (e.g. `1/x` with `x` small).
    pub fn truncate(&mut self, expr: Id, orders: &Orders) -> Result<Id> {
        Ok(self.truncate_all(&[expr], orders)?[0])
    }

    /// [`Context::truncate`] over several expressions sharing one memo.
    pub fn truncate_all(&mut self, exprs: &[Id], orders: &Orders) -> Result<Vec<Id>> {
        for &e in exprs {
            self.check(e)?;
        }
        let (vars, limits) = orders.limits(self)?;
        let polys = self.polys_of(exprs, &vars, limits.clone())?;
        let mut alg = crate::poly::PolyAlgebra { ctx: self, limits };
        Ok(polys.iter().map(|p| alg.expr_of(p, &vars)).collect())
    }
}
