//! Multivariate polynomials with expression coefficients, optionally truncated by order
//! in groups of variables. The one algebra behind coefficient extraction (exact) and
//! truncation by order of small quantities (jets).

use crate::memo::IdMap;
use crate::node::Node;
use crate::{Context, Error, Id, Rational, Result};
use rustc_hash::FxHashMap;
use smallvec::SmallVec;
use std::borrow::Cow;

/// A monomial: (variable index, exponent > 0) pairs sorted by variable; the empty
/// monomial is the constant one. Stored inline for up to two variables.
pub(crate) type Mono = SmallVec<[(u16, u16); 2]>;

/// Terms of a polynomial, inline for up to two.
pub(crate) type Terms = SmallVec<[(Mono, Id); 2]>;

/// Triples gathered before summing by monomial.
type Items = SmallVec<[(Mono, Id, Rational); 4]>;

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
        if !self.truncated() {
            return true;
        }
        let mut deg: SmallVec<[u32; 4]> = SmallVec::from_elem(0, self.orders.len());
        for &(v, e) in m {
            let g = self.group_of[usize::from(v)];
            deg[g] += u32::from(e);
            if deg[g] > self.orders[g] {
                return false;
            }
        }
        true
    }

    /// `admits(&mono_mul(a, b))`, without building the product.
    fn admits_product(&self, a: &Mono, b: &Mono) -> bool {
        if !self.truncated() {
            return true;
        }
        let mut deg: SmallVec<[u32; 4]> = SmallVec::from_elem(0, self.orders.len());
        let exponent = |m: &Mono, v: u16| m.iter().find(|p| p.0 == v).map_or(0, |p| p.1);
        // Exponents of a shared variable add as in `mono_mul` (saturating in u16).
        let a_parts = a
            .iter()
            .map(|&(v, e)| (v, e.saturating_add(exponent(b, v))));
        let b_only = b.iter().filter(|p| exponent(a, p.0) == 0).copied();
        for (v, e) in a_parts.chain(b_only) {
            let g = self.group_of[usize::from(v)];
            deg[g] += u32::from(e);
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

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out = Mono::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            out.push((a[i].0, a[i].1.saturating_add(b[j].1)));
            i += 1;
            j += 1;
        }
    }
    out
}

/// A polynomial: (monomial, coefficient) sorted by monomial, no zero coefficients.
#[derive(Clone, Debug, Default)]
pub(crate) struct Poly {
    pub(crate) terms: Terms,
}

impl Poly {
    fn constant_part(&self) -> Option<Id> {
        match self.terms.first() {
            Some((m, c)) if m.is_empty() => Some(*c),
            _ => None,
        }
    }
}

pub(crate) struct PolyAlgebra<'a> {
    pub(crate) ctx: &'a mut Context,
    pub(crate) limits: Limits,
}

impl PolyAlgebra<'_> {
    pub(crate) fn constant(&self, c: Id) -> Poly {
        let mut p = Poly::default();
        if !self.ctx.is_zero(c) {
            p.terms.push((Mono::new(), c));
        }
        p
    }

    pub(crate) fn var(&mut self, v: usize) -> Poly {
        let mut m = Mono::new();
        m.push((v as u16, 1));
        let mut p = Poly::default();
        if self.limits.admits(&m) {
            p.terms.push((m, self.ctx.one()));
        }
        p
    }

    fn constant_of(&self, p: &Poly) -> Id {
        p.constant_part().unwrap_or(self.ctx.zero())
    }

    fn without_constant(&self, p: &Poly) -> Poly {
        Poly {
            terms: p
                .terms
                .iter()
                .filter(|(m, _)| !m.is_empty())
                .cloned()
                .collect(),
        }
    }

    /// Group `(monomial, coefficient, factor)` triples by monomial and sum each group.
    fn gather(&mut self, mut items: Items) -> Poly {
        items.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out = Poly::default();
        let mut i = 0;
        while i < items.len() {
            let mut j = i + 1;
            while j < items.len() && items[j].0 == items[i].0 {
                j += 1;
            }
            let c = if j == i + 1 && items[i].2.is_one() {
                items[i].1
            } else {
                let group: SmallVec<[(Id, Rational); 4]> = items[i..j]
                    .iter()
                    .map(|(_, c, k)| (*c, k.clone()))
                    .collect();
                self.ctx.linear_combination(&Rational::zero(), &group)
            };
            if !self.ctx.is_zero(c) {
                out.terms.push((items[i].0.clone(), c));
            }
            i = j;
        }
        out
    }

    /// `sum(k_i * p_i)`.
    pub(crate) fn combine(&mut self, parts: &[(&Poly, Rational)]) -> Poly {
        if let [(p, k)] = parts
            && k.is_one()
        {
            return (*p).clone();
        }
        let items = parts
            .iter()
            .flat_map(|(p, k)| p.terms.iter().map(move |(m, c)| (m.clone(), *c, k.clone())))
            .collect();
        self.gather(items)
    }

    pub(crate) fn mul(&mut self, a: &Poly, b: &Poly) -> Poly {
        let mut items = Items::with_capacity(a.terms.len() * b.terms.len());
        for (ma, ca) in &a.terms {
            for (mb, cb) in &b.terms {
                let m = mono_mul(ma, mb);
                if !self.limits.admits(&m) {
                    continue;
                }
                let c = self.ctx.mul(*ca, *cb);
                items.push((m, c, Rational::one()));
            }
        }
        self.gather(items)
    }

    pub(crate) fn scale(&mut self, p: &Poly, c: Id) -> Poly {
        let mut out = Poly::default();
        for (m, k) in &p.terms {
            let v = self.ctx.mul(*k, c);
            if !self.ctx.is_zero(v) {
                out.terms.push((m.clone(), v));
            }
        }
        out
    }

    pub(crate) fn pow(&mut self, p: &Poly, e: u32) -> Poly {
        if e == 1 {
            return p.clone();
        }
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

    /// Powers `h^1 .. h^K` of a nilpotent part, up to the last non-zero one.
    fn powers(&mut self, h: &Poly) -> Vec<Poly> {
        let max = self.limits.max_total();
        let mut out: Vec<Poly> = Vec::new();
        if h.terms.is_empty() {
            return out;
        }
        out.push(h.clone());
        while (out.len() as u32) < max {
            let next = {
                let last = &out[out.len() - 1];
                self.mul(last, h)
            };
            if next.terms.is_empty() {
                break;
            }
            out.push(next);
        }
        out
    }

    /// `c_0 + sum_k c_k h^k` from precomputed powers, with `coeffs(k)` giving `c_k`.
    fn series(&mut self, powers: &[Poly], coeffs: &mut dyn FnMut(&mut Context, u32) -> Id) -> Poly {
        let mut items = Items::new();
        let c0 = coeffs(self.ctx, 0);
        if !self.ctx.is_zero(c0) {
            items.push((Mono::new(), c0, Rational::one()));
        }
        for (i, p) in powers.iter().enumerate() {
            let c = coeffs(self.ctx, i as u32 + 1);
            if self.ctx.is_zero(c) {
                continue;
            }
            for (m, k) in &p.terms {
                let v = self.ctx.mul(*k, c);
                items.push((m.clone(), v, Rational::one()));
            }
        }
        self.gather(items)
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

    /// True when every product of two monomials of `terms` is beyond the limits, so the
    /// square of their sum is zero whatever the coefficients.
    fn square_truncates(&self, terms: &[(Mono, Id)]) -> bool {
        terms.iter().enumerate().all(|(i, (a, _))| {
            terms[i..]
                .iter()
                .all(|(b, _)| !self.limits.admits_product(a, b))
        })
    }

    /// sin or cos of `c0 + h` when `h^2 = 0`, given `h`'s terms:
    /// `sin(c0 + h) = sin c0 + cos c0 h`, `cos(c0 + h) = cos c0 - sin c0 h`.
    fn trig_first_order(
        &mut self,
        h_terms: &[(Mono, Id)],
        kind: &Node,
        sin_c0: Id,
        cos_c0: Id,
    ) -> Poly {
        let (c, d, negate) = match kind {
            Node::Sin(_) => (sin_c0, cos_c0, false),
            _ => (cos_c0, sin_c0, true),
        };
        // The monomials are distinct and sorted after the constant one, so this is what
        // `gather` makes of them, without sorting or grouping.
        let mut out = self.constant(c);
        for (m, k) in h_terms {
            let mut v = self.ctx.mul(*k, d);
            if negate {
                v = self
                    .ctx
                    .linear_combination(&Rational::zero(), &[(v, Rational::from_int(-1))]);
            }
            if !self.ctx.is_zero(v) {
                out.terms.push((m.clone(), v));
            }
        }
        out
    }

    /// `1 / p` as a series about the constant part.
    /// Only called for expressions that mention a variable: in exact mode that is not a
    /// polynomial; truncated, it needs a non-zero constant part (the point of expansion
    /// must not be a pole, even when the truncated argument vanishes entirely).
    pub(crate) fn inverse(&mut self, p: &Poly, what: Id) -> Result<Poly> {
        self.need_truncation(what)?;
        let c0 = self.constant_of(p);
        let h = self.without_constant(p);
        if self.ctx.is_zero(c0) {
            return Err(Error::NotAnalytic {
                expr: self.ctx.to_text_short(what),
            });
        }
        if h.terms.is_empty() {
            let r = self.ctx.recip(c0)?;
            return Ok(self.constant(r));
        }
        let inv = self.ctx.recip(c0)?;
        let powers = self.powers(&h);
        Ok(self.series(&powers, &mut |ctx, k| {
            let sign = if k % 2 == 0 { 1 } else { -1 };
            let p = ctx.pow(inv, k as i32 + 1).unwrap_or(inv);
            ctx.scale(p, &Rational::from_int(sign))
        }))
    }

    /// sin, cos or tan of `p` as a series about the constant part.
    pub(crate) fn trig(&mut self, p: &Poly, kind: &Node, what: Id) -> Result<Poly> {
        self.need_truncation(what)?;
        let c0 = self.constant_of(p);
        // sin(c0 + h) = sin c0 cos h + cos c0 sin h
        let sin_c0 = self.ctx.sin(c0);
        let cos_c0 = self.ctx.cos(c0);
        let linear = !matches!(kind, Node::Tan(_));
        let h_terms = &p.terms[usize::from(p.constant_part().is_some())..];
        if linear && !h_terms.is_empty() && self.square_truncates(h_terms) {
            // The common case (first order), decided without computing h^2.
            return Ok(self.trig_first_order(h_terms, kind, sin_c0, cos_c0));
        }
        let h = self.without_constant(p);
        let powers = self.powers(&h);
        if powers.len() == 1 && linear {
            return Ok(self.trig_first_order(&h.terms, kind, sin_c0, cos_c0));
        }
        let even = self.series(&powers, &mut |ctx, k| {
            if k % 2 == 1 {
                return ctx.zero();
            }
            let sign = if (k / 2) % 2 == 0 { 1 } else { -1 };
            let r = Rational::from_int(sign)
                .mul(&Rational::factorial(k).recip().unwrap_or_else(Rational::one));
            ctx.num(r)
        });
        let odd = self.series(&powers, &mut |ctx, k| {
            if k % 2 == 0 {
                return ctx.zero();
            }
            let sign = if ((k - 1) / 2) % 2 == 0 { 1 } else { -1 };
            let r = Rational::from_int(sign)
                .mul(&Rational::factorial(k).recip().unwrap_or_else(Rational::one));
            ctx.num(r)
        });
        let sin_p = |alg: &mut Self| {
            let a = alg.scale(&even, sin_c0);
            let b = alg.scale(&odd, cos_c0);
            alg.combine(&[(&a, Rational::one()), (&b, Rational::one())])
        };
        let cos_p = |alg: &mut Self| {
            let a = alg.scale(&even, cos_c0);
            let b = alg.scale(&odd, sin_c0);
            alg.combine(&[(&a, Rational::one()), (&b, Rational::from_int(-1))])
        };
        match kind {
            Node::Sin(_) => Ok(sin_p(self)),
            Node::Cos(_) => Ok(cos_p(self)),
            _ => {
                if h.terms.is_empty() {
                    let t = self.ctx.tan(c0);
                    return Ok(self.constant(t));
                }
                let s = sin_p(self);
                let c = cos_p(self);
                let inv = self.inverse(&c, what)?;
                Ok(self.mul(&s, &inv))
            }
        }
    }

    /// `sqrt(p)` as a series about the constant part.
    /// Like [`PolyAlgebra::inverse`]: a branch point at a zero constant part is not
    /// analytic, whatever the truncated argument looks like.
    pub(crate) fn sqrt(&mut self, p: &Poly, what: Id) -> Result<Poly> {
        self.need_truncation(what)?;
        let c0 = self.constant_of(p);
        let h = self.without_constant(p);
        if self.ctx.is_zero(c0) {
            return Err(Error::NotAnalytic {
                expr: self.ctx.to_text_short(what),
            });
        }
        let s0 = self.ctx.sqrt(c0)?;
        if h.terms.is_empty() {
            return Ok(self.constant(s0));
        }
        let inv = self.ctx.recip(c0)?;
        // sqrt(c0 + h) = sqrt(c0) * sum binom(1/2, k) (h / c0)^k
        let powers = self.powers(&h);
        Ok(self.series(&powers, &mut |ctx, k| {
            let p = ctx.pow(inv, k as i32).unwrap_or(inv);
            let m = ctx.mul(s0, p);
            ctx.scale(m, &Rational::binom_half(k))
        }))
    }

    /// Back to an expression: `sum(c_m * prod(v_i ^ m_i))`.
    pub(crate) fn expr_of(&mut self, p: &Poly, vars: &[Id]) -> Id {
        let mut parts = Vec::with_capacity(p.terms.len());
        for (m, c) in &p.terms {
            let mut items: SmallVec<[(Id, i64); 4]> = smallvec::smallvec![(*c, 1)];
            items.extend(m.iter().map(|&(v, e)| (vars[usize::from(v)], i64::from(e))));
            // Positive powers only: cannot divide by zero.
            let t = self.ctx.power_product(&items).unwrap_or(*c);
            parts.push(t);
        }
        self.ctx.sum(parts)
    }
}

impl Context {
    /// Convert expressions to polynomials in `vars` (symbol nodes), truncated by `limits`.
    pub(crate) fn polys_of(
        &mut self,
        exprs: &[Id],
        vars: &[Id],
        limits: Limits,
    ) -> Result<Vec<Poly>> {
        let var_index: FxHashMap<Id, usize> =
            vars.iter().enumerate().map(|(i, v)| (*v, i)).collect();
        let order = self.topo_order(exprs);
        // Only nodes that mention a variable get a polynomial (possibly zero after
        // truncation); a node without one is a constant coefficient.
        let mut polys: IdMap<Poly> = self.id_map(order.len());
        let mut alg = PolyAlgebra { ctx: self, limits };
        for &id in &order {
            let node = &alg.ctx.nodes[id.index()].node;
            let p = match node {
                Node::Num(_) => continue,
                Node::Sym(_) => match var_index.get(&id) {
                    Some(&v) => alg.var(v),
                    None => continue,
                },
                _ if !node.children().any(|c| polys.contains(c)) => continue,
                Node::Add { constant, terms } => {
                    let mut items = Items::new();
                    if !constant.is_zero() {
                        items.push((Mono::new(), alg.ctx.one(), constant.clone()));
                    }
                    for (t, k) in terms.iter() {
                        match polys.get(*t) {
                            Some(pt) => items
                                .extend(pt.terms.iter().map(|(m, c)| (m.clone(), *c, k.clone()))),
                            // A term is never a number, so its constant polynomial is itself.
                            None => items.push((Mono::new(), *t, k.clone())),
                        }
                    }
                    alg.gather(items)
                }
                Node::Mul { coeff, factors } => {
                    let (coeff, factors) = (coeff.clone(), factors.clone());
                    alg.product_poly(&coeff, &factors, &polys, vars)?
                }
                Node::Sin(a) | Node::Cos(a) | Node::Tan(a) => {
                    let kind = node.clone();
                    let pa = polys.get(*a).cloned().unwrap_or_else(|| alg.constant(*a));
                    alg.trig(&pa, &kind, id)
                        .map_err(|err| with_symbol(err, alg.ctx, id, vars))?
                }
                Node::Sqrt(a) => {
                    let a = *a;
                    let pa = polys.get(a).cloned().unwrap_or_else(|| alg.constant(a));
                    alg.sqrt(&pa, id)
                        .map_err(|err| with_symbol(err, alg.ctx, id, vars))?
                }
            };
            polys.insert(id, p);
        }
        let out = exprs
            .iter()
            .map(|e| match polys.get(*e) {
                Some(p) => p.clone(),
                None => alg.constant(*e),
            })
            .collect();
        self.release(polys);
        Ok(out)
    }
}

impl PolyAlgebra<'_> {
    /// The polynomial of `coeff * prod(factor ^ e)`, given the polynomials of the
    /// factors that mention a variable.
    fn product_poly(
        &mut self,
        coeff: &Rational,
        factors: &[(Id, i32)],
        polys: &IdMap<Poly>,
        vars: &[Id],
    ) -> Result<Poly> {
        let mut acc: Option<Cow<'_, Poly>> = None;
        // Constant factors (and the coefficient) multiply every coefficient.
        let mut consts: SmallVec<[(Id, i64); 4]> = SmallVec::new();
        if !coeff.is_one() {
            consts.push((self.ctx.num(coeff.clone()), 1));
        }
        for &(b, e) in factors {
            let Some(pb) = polys.get(b) else {
                consts.push((b, i64::from(e)));
                continue;
            };
            let pe = if e == 1 {
                Cow::Borrowed(pb)
            } else if e > 0 {
                Cow::Owned(self.pow(pb, e as u32))
            } else {
                let inv = self
                    .inverse(pb, b)
                    .map_err(|err| with_symbol(err, self.ctx, b, vars))?;
                Cow::Owned(self.pow(&inv, e.unsigned_abs()))
            };
            acc = Some(match acc {
                None => pe,
                Some(a) => Cow::Owned(self.mul(&a, &pe)),
            });
        }
        let Some(acc) = acc else {
            return Ok(Poly::default());
        };
        if consts.is_empty() {
            return Ok(acc.into_owned());
        }
        let mut out = Poly::default();
        let mut items = consts.clone();
        for (m, c) in &acc.terms {
            items.truncate(consts.len());
            items.push((*c, 1));
            let v = self.ctx.power_product(&items)?;
            if !self.ctx.is_zero(v) {
                out.terms.push((m.clone(), v));
            }
        }
        Ok(out)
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
