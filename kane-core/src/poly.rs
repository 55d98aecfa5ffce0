//! Multivariate polynomials with expression coefficients, optionally truncated by order
//! in groups of variables. The one algebra behind coefficient extraction (exact) and
//! truncation by order of small quantities (jets).

use crate::node::Node;
use crate::{Context, Error, Id, Rational, Result};
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;

/// Exponents of the variables, in the order the variables were given.
pub(crate) type Mono = Vec<u16>;

/// Degree limits: each variable belongs to one group; each group has a maximum degree.
#[derive(Clone, Debug)]
pub(crate) struct Limits {
    /// Group index of each variable.
    pub(crate) group_of: Vec<usize>,
    /// Maximum total degree per group (`u32::MAX` for unlimited).
    pub(crate) orders: Vec<u32>,
}

impl Limits {
    /// Unlimited degrees for `n` variables (exact polynomial arithmetic).
    pub(crate) fn exact(n: usize) -> Self {
        Limits {
            group_of: vec![0; n],
            orders: vec![u32::MAX],
        }
    }

    fn admits(&self, m: &Mono) -> bool {
        let mut deg = vec![0u32; self.orders.len()];
        for (v, &e) in m.iter().enumerate() {
            deg[self.group_of[v]] += u32::from(e);
        }
        deg.iter().zip(&self.orders).all(|(d, o)| d <= o)
    }

    /// Highest total degree a kept monomial can have (bounds the series lengths).
    fn max_total(&self) -> u32 {
        self.orders
            .iter()
            .fold(0u32, |acc, &o| acc.saturating_add(o))
    }

    fn truncated(&self) -> bool {
        self.orders.iter().any(|&o| o != u32::MAX)
    }
}

/// A polynomial: monomial -> coefficient, zero coefficients never stored.
#[derive(Clone, Debug, Default)]
pub(crate) struct Poly {
    pub(crate) terms: BTreeMap<Mono, Id>,
}

pub(crate) struct PolyAlgebra<'a> {
    pub(crate) ctx: &'a mut Context,
    pub(crate) nvars: usize,
    pub(crate) limits: Limits,
}

impl PolyAlgebra<'_> {
    fn zero_mono(&self) -> Mono {
        vec![0; self.nvars]
    }

    pub(crate) fn constant(&self, c: Id) -> Poly {
        let mut p = Poly::default();
        if !self.ctx.is_zero(c) {
            p.terms.insert(self.zero_mono(), c);
        }
        p
    }

    pub(crate) fn var(&mut self, v: usize) -> Poly {
        let mut m = self.zero_mono();
        m[v] = 1;
        let mut p = Poly::default();
        if self.limits.admits(&m) {
            p.terms.insert(m, self.ctx.one());
        }
        p
    }

    fn constant_part(&self, p: &Poly) -> Id {
        p.terms
            .get(&self.zero_mono())
            .copied()
            .unwrap_or(self.ctx.zero())
    }

    fn without_constant(&self, p: &Poly) -> Poly {
        let mut q = p.clone();
        q.terms.remove(&self.zero_mono());
        q
    }

    /// `sum(k_i * p_i)`.
    pub(crate) fn combine(&mut self, parts: &[(&Poly, Rational)]) -> Poly {
        let mut acc: BTreeMap<Mono, Vec<(Id, Rational)>> = BTreeMap::new();
        for (p, k) in parts {
            for (m, c) in &p.terms {
                acc.entry(m.clone()).or_default().push((*c, k.clone()));
            }
        }
        self.finish(acc)
    }

    fn finish(&mut self, acc: BTreeMap<Mono, Vec<(Id, Rational)>>) -> Poly {
        let mut out = Poly::default();
        for (m, items) in acc {
            let c = if items.len() == 1 && items[0].1.is_one() {
                items[0].0
            } else {
                self.ctx.linear_combination(&Rational::zero(), &items)
            };
            if !self.ctx.is_zero(c) {
                out.terms.insert(m, c);
            }
        }
        out
    }

    pub(crate) fn mul(&mut self, a: &Poly, b: &Poly) -> Poly {
        let mut acc: BTreeMap<Mono, Vec<(Id, Rational)>> = BTreeMap::new();
        for (ma, ca) in &a.terms {
            for (mb, cb) in &b.terms {
                let m: Mono = ma
                    .iter()
                    .zip(mb)
                    .map(|(x, y)| x.saturating_add(*y))
                    .collect();
                if !self.limits.admits(&m) {
                    continue;
                }
                let c = self.ctx.mul(*ca, *cb);
                acc.entry(m).or_default().push((c, Rational::one()));
            }
        }
        self.finish(acc)
    }

    pub(crate) fn scale(&mut self, p: &Poly, c: Id) -> Poly {
        let mut out = Poly::default();
        for (m, k) in &p.terms {
            let v = self.ctx.mul(*k, c);
            if !self.ctx.is_zero(v) {
                out.terms.insert(m.clone(), v);
            }
        }
        out
    }

    pub(crate) fn pow(&mut self, p: &Poly, e: u32) -> Poly {
        let one = self.ctx.one();
        let mut result = self.constant(one);
        let mut base = p.clone();
        let mut n = e;
        while n > 0 {
            if n & 1 == 1 {
                result = self.mul(&result, &base);
            }
            n >>= 1;
            if n > 0 {
                base = self.mul(&base, &base);
            }
        }
        result
    }

    /// `sum_k coeffs[k] * h^k` for the nilpotent part `h` (series in a truncated algebra).
    fn series(&mut self, h: &Poly, coeffs: &mut dyn FnMut(&mut Context, u32) -> Id) -> Poly {
        let one = self.ctx.one();
        let mut power = self.constant(one);
        let mut parts: Vec<Poly> = Vec::new();
        let max = self.limits.max_total();
        let mut k = 0u32;
        loop {
            let c = coeffs(self.ctx, k);
            if !self.ctx.is_zero(c) {
                parts.push(self.scale(&power, c));
            }
            if k >= max {
                break;
            }
            power = self.mul(&power, h);
            if power.terms.is_empty() {
                break;
            }
            k += 1;
        }
        let refs: Vec<(&Poly, Rational)> = parts.iter().map(|p| (p, Rational::one())).collect();
        self.combine(&refs)
    }

    fn need_truncation(&self, what: Id) -> Result<()> {
        if self.limits.truncated() {
            Ok(())
        } else {
            Err(self.not_polynomial(what))
        }
    }

    fn not_polynomial(&self, what: Id) -> Error {
        Error::NotPolynomial {
            expr: self.ctx.to_text_short(what),
            symbol: String::new(),
        }
    }

    /// `1 / p` as a series about the constant part.
    pub(crate) fn inverse(&mut self, p: &Poly, what: Id) -> Result<Poly> {
        let c0 = self.constant_part(p);
        let h = self.without_constant(p);
        if h.terms.is_empty() {
            let r = self.ctx.recip(c0)?;
            return Ok(self.constant(r));
        }
        self.need_truncation(what)?;
        if self.ctx.is_zero(c0) {
            return Err(Error::NotAnalytic {
                expr: self.ctx.to_text_short(what),
            });
        }
        let inv = self.ctx.recip(c0)?;
        Ok(self.series(&h, &mut |ctx, k| {
            let sign = if k % 2 == 0 { 1 } else { -1 };
            let p = ctx.pow(inv, k as i32 + 1).unwrap_or(inv);
            ctx.scale(p, &Rational::from_int(sign))
        }))
    }

    /// sin, cos or tan of `p` as a series about the constant part.
    pub(crate) fn trig(&mut self, p: &Poly, kind: &Node, what: Id) -> Result<Poly> {
        let c0 = self.constant_part(p);
        let h = self.without_constant(p);
        if !h.terms.is_empty() {
            self.need_truncation(what)?;
        }
        // sin(c0 + h) = sin c0 cos h + cos c0 sin h
        let sin_c0 = self.ctx.sin(c0);
        let cos_c0 = self.ctx.cos(c0);
        let even = self.series(&h, &mut |ctx, k| {
            if k % 2 == 1 {
                return ctx.zero();
            }
            let sign = if (k / 2) % 2 == 0 { 1 } else { -1 };
            let r = Rational::from_int(sign)
                .mul(&Rational::factorial(k).recip().unwrap_or_else(Rational::one));
            ctx.num(r)
        });
        let odd = self.series(&h, &mut |ctx, k| {
            if k % 2 == 0 {
                return ctx.zero();
            }
            let sign = if ((k - 1) / 2) % 2 == 0 { 1 } else { -1 };
            let r = Rational::from_int(sign)
                .mul(&Rational::factorial(k).recip().unwrap_or_else(Rational::one));
            ctx.num(r)
        });
        let sin_p = {
            let a = self.scale(&even, sin_c0);
            let b = self.scale(&odd, cos_c0);
            self.combine(&[(&a, Rational::one()), (&b, Rational::one())])
        };
        let cos_p = {
            let a = self.scale(&even, cos_c0);
            let b = self.scale(&odd, sin_c0);
            self.combine(&[(&a, Rational::one()), (&b, Rational::from_int(-1))])
        };
        match kind {
            Node::Sin(_) => Ok(sin_p),
            Node::Cos(_) => Ok(cos_p),
            _ => {
                if h.terms.is_empty() {
                    let t = self.ctx.tan(c0);
                    return Ok(self.constant(t));
                }
                let inv = self.inverse(&cos_p, what)?;
                Ok(self.mul(&sin_p, &inv))
            }
        }
    }

    /// `sqrt(p)` as a series about the constant part.
    pub(crate) fn sqrt(&mut self, p: &Poly, what: Id) -> Result<Poly> {
        let c0 = self.constant_part(p);
        let h = self.without_constant(p);
        let s0 = self.ctx.sqrt(c0)?;
        if h.terms.is_empty() {
            return Ok(self.constant(s0));
        }
        self.need_truncation(what)?;
        if self.ctx.is_zero(c0) {
            return Err(Error::NotAnalytic {
                expr: self.ctx.to_text_short(what),
            });
        }
        let inv = self.ctx.recip(c0)?;
        // sqrt(c0 + h) = sqrt(c0) * sum binom(1/2, k) (h / c0)^k
        Ok(self.series(&h, &mut |ctx, k| {
            let p = ctx.pow(inv, k as i32).unwrap_or(inv);
            let m = ctx.mul(s0, p);
            ctx.scale(m, &Rational::binom_half(k))
        }))
    }

    /// Back to an expression: `sum(c_m * prod(v_i ^ m_i))`.
    pub(crate) fn to_expr(&mut self, p: &Poly, vars: &[Id]) -> Id {
        let mut parts = Vec::with_capacity(p.terms.len());
        for (m, c) in &p.terms {
            let mut items: Vec<Id> = vec![*c];
            for (v, &e) in m.iter().enumerate() {
                for _ in 0..e {
                    items.push(vars[v]);
                }
            }
            parts.push(self.ctx.product(items));
        }
        self.ctx.sum(parts)
    }
}

impl Context {
    /// Convert expressions to polynomials in `vars` (symbol nodes), truncated by `limits`.
    pub(crate) fn to_polys(
        &mut self,
        exprs: &[Id],
        vars: &[Id],
        limits: Limits,
    ) -> Result<Vec<Poly>> {
        let var_index: FxHashMap<Id, usize> =
            vars.iter().enumerate().map(|(i, v)| (*v, i)).collect();
        let order = self.topo_order(exprs);
        // Which nodes mention a variable at all: the others are constants.
        let mut depends: FxHashMap<Id, bool> = FxHashMap::default();
        for &id in &order {
            let dep = var_index.contains_key(&id)
                || self.nodes[id.index()]
                    .node
                    .children()
                    .any(|c| depends.get(&c).copied().unwrap_or(false));
            depends.insert(id, dep);
        }
        let nvars = vars.len();
        let mut alg = PolyAlgebra {
            ctx: self,
            nvars,
            limits,
        };
        let mut polys: FxHashMap<Id, Poly> = FxHashMap::default();
        for &id in &order {
            if !depends[&id] {
                continue;
            }
            let node = alg.ctx.nodes[id.index()].node.clone();
            let get = |polys: &FxHashMap<Id, Poly>, alg: &PolyAlgebra, c: Id| -> Poly {
                polys.get(&c).cloned().unwrap_or_else(|| alg.constant(c))
            };
            let p = match &node {
                Node::Num(_) => continue,
                Node::Sym(_) => alg.var(var_index[&id]),
                Node::Add { constant, terms } => {
                    let cst = alg.ctx.num(constant.clone());
                    let mut owned: Vec<(Poly, Rational)> =
                        vec![(alg.constant(cst), Rational::one())];
                    for (t, k) in terms.iter() {
                        owned.push((get(&polys, &alg, *t), k.clone()));
                    }
                    let refs: Vec<(&Poly, Rational)> =
                        owned.iter().map(|(p, k)| (p, k.clone())).collect();
                    alg.combine(&refs)
                }
                Node::Mul { coeff, factors } => {
                    let c = alg.ctx.num(coeff.clone());
                    let mut acc = alg.constant(c);
                    // Constant factors are multiplied in as one coefficient.
                    let mut consts: Vec<(Id, i64)> = Vec::new();
                    for (b, e) in factors.iter() {
                        if !depends[b] {
                            consts.push((*b, i64::from(*e)));
                            continue;
                        }
                        let pb = get(&polys, &alg, *b);
                        let pe = if *e > 0 {
                            alg.pow(&pb, *e as u32)
                        } else {
                            let inv = alg
                                .inverse(&pb, *b)
                                .map_err(|err| with_symbol(err, alg.ctx, *b, vars))?;
                            alg.pow(&inv, e.unsigned_abs())
                        };
                        acc = alg.mul(&acc, &pe);
                    }
                    if !consts.is_empty() {
                        let k = alg.ctx.power_product(&consts)?;
                        acc = alg.scale(&acc, k);
                    }
                    acc
                }
                Node::Sin(a) | Node::Cos(a) | Node::Tan(a) => {
                    let pa = get(&polys, &alg, *a);
                    alg.trig(&pa, &node, id)
                        .map_err(|err| with_symbol(err, alg.ctx, id, vars))?
                }
                Node::Sqrt(a) => {
                    let pa = get(&polys, &alg, *a);
                    alg.sqrt(&pa, id)
                        .map_err(|err| with_symbol(err, alg.ctx, id, vars))?
                }
            };
            polys.insert(id, p);
        }
        Ok(exprs
            .iter()
            .map(|e| polys.get(e).cloned().unwrap_or_else(|| alg.constant(*e)))
            .collect())
    }
}

/// Fill in which variable a `NotPolynomial` error is about.
fn with_symbol(err: Error, ctx: &Context, at: Id, vars: &[Id]) -> Error {
    match err {
        Error::NotPolynomial { expr, .. } => {
            let syms = ctx.free_symbols(&[at]);
            let name = syms
                .iter()
                .find(|s| vars.contains(&ctx.sym(**s)))
                .map(|s| ctx.name(*s).to_string())
                .unwrap_or_default();
            Error::NotPolynomial { expr, symbol: name }
        }
        other => other,
    }
}
