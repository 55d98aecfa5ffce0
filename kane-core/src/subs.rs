//! Substitution of subexpressions (usually symbols) by other expressions.

use crate::{Context, Id, Result};
use rustc_hash::FxHashMap;

impl Context {
    /// Replace every occurrence of each `from` by its `to` in `expr`, simultaneously.
    ///
    /// `from` is matched by identity, so any interned subexpression can be replaced, not
    /// only symbols. Fails when the result divides by zero (e.g. `1/x` with `x -> 0`).
    pub fn subs(&mut self, expr: Id, pairs: &[(Id, Id)]) -> Result<Id> {
        Ok(self.subs_all(&[expr], pairs)?[0])
    }

    /// [`Context::subs`] over several expressions sharing one memo.
    pub fn subs_all(&mut self, exprs: &[Id], pairs: &[(Id, Id)]) -> Result<Vec<Id>> {
        for &(a, b) in pairs {
            self.check(a)?;
            self.check(b)?;
        }
        for &e in exprs {
            self.check(e)?;
        }
        let targets: FxHashMap<Id, Id> = pairs.iter().copied().collect();
        let order = self.topo_order_until(exprs, |id| targets.contains_key(&id));
        let mut done: FxHashMap<Id, Id> = FxHashMap::default();
        for id in order {
            let r = match targets.get(&id) {
                Some(&to) => to,
                None => self.rebuild(id, &done)?,
            };
            if r != id {
                done.insert(id, r);
            }
        }
        Ok(exprs
            .iter()
            .map(|e| done.get(e).copied().unwrap_or(*e))
            .collect())
    }
}
