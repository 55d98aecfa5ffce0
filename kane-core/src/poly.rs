//! Multivariate polynomials with expression coefficients, optionally truncated by order
//! in groups of variables. The one algebra behind coefficient extraction (exact) and
//! truncation by order of small quantities (jets).

use crate::build::SumBuilder;
use crate::memo::IdMap;
use crate::node::{Node, PRODUCT_SPLICE_LIMIT};
use crate::{Context, Error, Id, Rational, Result, Symbol};
use rustc_hash::FxHashMap;
use smallvec::SmallVec;
use std::cell::Cell;
use std::cmp::Ordering;
use std::collections::BTreeMap;
use std::rc::Rc;

/// A monomial: (variable index, exponent > 0) pairs sorted by variable; the empty
/// monomial is the constant one. Stored inline for up to two variables.
pub(crate) type Mono = SmallVec<[(u16, u16); 2]>;

/// Terms of a polynomial, inline for up to two.
pub(crate) type Terms<C = Id> = SmallVec<[(Mono, C); 2]>;

/// Triples gathered before summing by monomial.
type Items = SmallVec<[(Mono, Coef, Rational); 4]>;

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

/// A copy of a monomial (`Clone` on a `SmallVec` goes element by element).
fn mono_copy(m: &Mono) -> Mono {
    Mono::from_slice(m)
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
/// Coefficients are expressions ([`Id`]) outside this module, and [`Coef`]s (possibly
/// products not interned yet) inside the algebra.
#[derive(Debug)]
pub(crate) struct Poly<C = Id> {
    pub(crate) terms: Terms<C>,
}

impl<C: Clone> Clone for Poly<C> {
    fn clone(&self) -> Self {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, c)| (mono_copy(m), c.clone()))
                .collect(),
        }
    }
}

impl<C> Default for Poly<C> {
    fn default() -> Self {
        Poly {
            terms: Terms::new(),
        }
    }
}

impl<C> Poly<C> {
    fn constant_part(&self) -> Option<&C> {
        match self.terms.first() {
            Some((m, c)) if m.is_empty() => Some(c),
            _ => None,
        }
    }

    /// The terms after the constant one.
    fn nonconstant(&self) -> &[(Mono, C)] {
        &self.terms[usize::from(self.constant_part().is_some())..]
    }
}

/// A coefficient inside the algebra: an interned expression, or a product that is not
/// interned until something needs its id.
///
/// Series multiply coefficients one factor at a time (`c * cos(u)` at every level of a
/// nested `sin(y + sin(y + ...))`), and most of those partial products are only ever
/// multiplied again: interning each would cost a hash, a table probe and a node for
/// expressions that the result never mentions. A [`Coef::Prod`] holds exactly the parts
/// of the canonical `Mul` node that the eager product would have interned, so interning
/// it later gives the same node; while one polynomial owns it, the next factor is
/// inserted in place.
#[derive(Clone, Debug)]
pub(crate) enum Coef {
    Id(Id),
    Prod(Rc<Prod>),
}

/// The parts of a canonical product node `coeff * prod(factors)` (as `intern_mul` stores
/// them), not interned yet.
#[derive(Clone, Debug)]
pub(crate) struct Prod {
    coeff: Rational,
    /// Room for a spliceable product and one more factor.
    factors: SmallVec<[(Id, i32); PRODUCT_SPLICE_LIMIT + 1]>,
    /// The node, once interned.
    id: Cell<Option<Id>>,
}

impl Coef {
    fn is(&self, id: Id) -> bool {
        matches!(self, Coef::Id(c) if *c == id)
    }
}

/// True for a base that `Context::mul_fast` inserts into a product as it is.
fn plain(n: &Node) -> bool {
    !matches!(
        n,
        Node::Num(_) | Node::Mul { .. } | Node::Call(crate::Func::SQRT, _)
    )
}

/// Which trigonometric function.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Trig {
    Sin,
    Cos,
    Tan,
}

/// The coefficients of one monomial, each with its rational factor.
type Group = SmallVec<[(Coef, Rational); 2]>;

/// Coefficients grouped by monomial, in the order of the monomials; within a group, in
/// the order they came.
#[derive(Default)]
struct Groups {
    /// Sorted by monomial: the usual few groups, without allocating a tree.
    few: SmallVec<[(Mono, Group); 4]>,
    /// All the groups instead, once there are more than [`Groups::FEW`].
    many: BTreeMap<Mono, Group>,
}

impl Groups {
    /// Past this many distinct monomials, insertion in a sorted vector costs too much.
    const FEW: usize = 16;

    fn push(&mut self, m: Mono, c: Coef, k: Rational) {
        if !self.many.is_empty() {
            self.many.entry(m).or_default().push((c, k));
            return;
        }
        match self.few.binary_search_by(|g| g.0.cmp(&m)) {
            Ok(i) => self.few[i].1.push((c, k)),
            Err(_) if self.few.len() == Self::FEW => {
                self.many = std::mem::take(&mut self.few).into_iter().collect();
                self.many.entry(m).or_default().push((c, k));
            }
            Err(i) => self.few.insert(i, (m, smallvec::smallvec![(c, k)])),
        }
    }

    /// The groups in the order of their monomials.
    fn into_groups(self) -> impl Iterator<Item = (Mono, Group)> {
        self.few.into_iter().chain(self.many)
    }
}

pub(crate) struct PolyAlgebra<'a> {
    pub(crate) ctx: &'a mut Context,
    pub(crate) limits: Limits,
}

impl PolyAlgebra<'_> {
    fn zero_coef(&self) -> Coef {
        Coef::Id(self.ctx.zero())
    }

    fn coef_is_zero(&self, c: &Coef) -> bool {
        // A product is never zero: its coefficient is not.
        c.is(self.ctx.zero())
    }

    /// The expression of a coefficient, interning a pending product.
    fn id(&mut self, c: &Coef) -> Id {
        match c {
            Coef::Id(id) => *id,
            Coef::Prod(p) => {
                if let Some(id) = p.id.get() {
                    return id;
                }
                let id = self.ctx.intern_mul(p.coeff.clone(), &p.factors);
                p.id.set(Some(id));
                id
            }
        }
    }

    fn prod(coeff: Rational, factors: SmallVec<[(Id, i32); PRODUCT_SPLICE_LIMIT + 1]>) -> Coef {
        Coef::Prod(Rc::new(Prod {
            coeff,
            factors,
            id: Cell::new(None),
        }))
    }

    /// The product `a * b` of two distinct bases that are not spliced into each other
    /// (`b` plain, `a` plain or a product too large to splice).
    fn pair(&self, a: Id, b: Id) -> Coef {
        let factors = match self.ctx.canonical_cmp(a, b) {
            Ordering::Less => smallvec::smallvec![(a, 1), (b, 1)],
            _ => smallvec::smallvec![(b, 1), (a, 1)],
        };
        Self::prod(Rational::one(), factors)
    }

    /// `k * d`, the same expression as `Context::mul(k, d)`, left uninterned where the
    /// product inserts a plain base into a product (or pairs two plain bases).
    fn mul_coef(&mut self, k: Coef, d: Id) -> Coef {
        let (zero, one) = (self.ctx.zero(), self.ctx.one());
        if d == one {
            return k;
        }
        if d == zero || k.is(zero) {
            return Coef::Id(zero);
        }
        if k.is(one) {
            return Coef::Id(d);
        }
        // Below: what `Context::product([k, d])` does, up to interning, for a plain `d`.
        if !plain(self.ctx.node(d)) {
            let a = self.id(&k);
            return Coef::Id(self.ctx.mul(a, d));
        }
        let ctx = &*self.ctx;
        let find =
            |factors: &[(Id, i32)]| factors.binary_search_by(|(f, _)| ctx.canonical_cmp(*f, d));
        match k {
            Coef::Prod(mut p) => {
                if p.factors.len() > PRODUCT_SPLICE_LIMIT {
                    // Too large to splice: `k` becomes a factor of its own.
                    let a = self.id(&Coef::Prod(p));
                    return self.pair(a, d);
                }
                match find(&p.factors) {
                    Err(pos) => {
                        let q = Rc::make_mut(&mut p);
                        q.factors.insert(pos, (d, 1));
                        q.id.set(None);
                        self.settled(Coef::Prod(p))
                    }
                    // `d` is already a factor: exponents add, the general product decides.
                    Ok(_) => {
                        let a = self.id(&Coef::Prod(p));
                        Coef::Id(self.ctx.mul(a, d))
                    }
                }
            }
            Coef::Id(a) => match ctx.node(a) {
                Node::Mul { factors, .. } if factors.len() > PRODUCT_SPLICE_LIMIT => {
                    self.pair(a, d)
                }
                Node::Mul { coeff, factors } => match find(factors) {
                    Err(pos) => {
                        let mut fs = SmallVec::with_capacity(factors.len() + 1);
                        fs.extend_from_slice(&factors[..pos]);
                        fs.push((d, 1));
                        fs.extend_from_slice(&factors[pos..]);
                        let c = Self::prod(coeff.clone(), fs);
                        self.settled(c)
                    }
                    Ok(_) => Coef::Id(self.ctx.mul(a, d)),
                },
                n if plain(n) && a != d => self.pair(a, d),
                _ => Coef::Id(self.ctx.mul(a, d)),
            },
        }
    }

    /// `c`, interned now if it is a product too large to splice. Its node is needed
    /// anyway (the next factor makes it a factor of its own, else it is a coefficient of
    /// the result), and interning it where the eager product did keeps the nodes in the
    /// order they had: ids order the `let`s of emitted Rust.
    fn settled(&mut self, c: Coef) -> Coef {
        if let Coef::Prod(p) = &c
            && p.factors.len() > PRODUCT_SPLICE_LIMIT
        {
            self.id(&c);
        }
        c
    }

    /// `-v`: the same expression as `Context::linear_combination(0, [(v, -1)])`.
    fn neg_coef(&mut self, v: Coef) -> Coef {
        if let Coef::Prod(mut p) = v {
            // That sum of the single term `-v` is the product with its coefficient
            // negated, except for `c * x` (one factor, exponent one), which the sum
            // rewrites through `x`.
            if !matches!(p.factors[..], [(_, 1)]) {
                let q = Rc::make_mut(&mut p);
                q.coeff = q.coeff.neg();
                q.id.set(None);
                return self.settled(Coef::Prod(p));
            }
            let id = self.id(&Coef::Prod(p));
            return self.neg_coef(Coef::Id(id));
        }
        let id = self.id(&v);
        Coef::Id(
            self.ctx
                .linear_combination(&Rational::zero(), &[(id, Rational::from_int(-1))]),
        )
    }

    pub(crate) fn constant(&self, c: Id) -> Poly<Coef> {
        let mut p = Poly::default();
        if !self.ctx.is_zero(c) {
            p.terms.push((Mono::new(), Coef::Id(c)));
        }
        p
    }

    pub(crate) fn var(&mut self, v: usize) -> Poly<Coef> {
        let mut m = Mono::new();
        m.push((v as u16, 1));
        let mut p = Poly::default();
        if self.limits.admits(&m) {
            p.terms.push((m, Coef::Id(self.ctx.one())));
        }
        p
    }

    fn constant_of(&mut self, p: &Poly<Coef>) -> Id {
        match p.constant_part() {
            Some(c) => self.id(c),
            None => self.ctx.zero(),
        }
    }

    fn without_constant(&self, p: &Poly<Coef>) -> Poly<Coef> {
        Poly {
            terms: p
                .nonconstant()
                .iter()
                .map(|(m, c)| (mono_copy(m), c.clone()))
                .collect(),
        }
    }

    /// The sum of one monomial's coefficients, each times its factor: what
    /// `Context::linear_combination(0, group)` makes of them.
    fn sum_group(&mut self, group: Group) -> Coef {
        if let [(_, k)] = &group[..]
            && k.is_one()
        {
            let mut group = group;
            return group.pop().map_or_else(|| self.zero_coef(), |(c, _)| c);
        }
        let mut b = SumBuilder::new();
        for (c, k) in &group {
            let id = self.id(c);
            self.ctx.push_term(&mut b, id, k);
        }
        Coef::Id(self.ctx.finish_sum(b))
    }

    /// Sum each monomial's coefficients.
    fn finish(&mut self, groups: Groups) -> Poly<Coef> {
        let mut out = Poly::default();
        for (m, group) in groups.into_groups() {
            let c = self.sum_group(group);
            if !self.coef_is_zero(&c) {
                out.terms.push((m, c));
            }
        }
        out
    }

    /// Group `(monomial, coefficient, factor)` triples by monomial and sum each group.
    fn gather(&mut self, items: Items) -> Poly<Coef> {
        let mut groups = Groups::default();
        for (m, c, k) in items {
            groups.push(m, c, k);
        }
        self.finish(groups)
    }

    /// `sum(k_i * p_i)`.
    pub(crate) fn combine(&mut self, parts: &[(&Poly<Coef>, Rational)]) -> Poly<Coef> {
        if let [(p, k)] = parts
            && k.is_one()
        {
            return (*p).clone();
        }
        let items = parts
            .iter()
            .flat_map(|(p, k)| {
                p.terms
                    .iter()
                    .map(move |(m, c)| (mono_copy(m), c.clone(), k.clone()))
            })
            .collect();
        self.gather(items)
    }

    pub(crate) fn mul(&mut self, a: &Poly<Coef>, b: &Poly<Coef>) -> Poly<Coef> {
        let mut items = Items::with_capacity(a.terms.len() * b.terms.len());
        for (ma, ca) in &a.terms {
            for (mb, cb) in &b.terms {
                let m = mono_mul(ma, mb);
                if !self.limits.admits(&m) {
                    continue;
                }
                let cb = self.id(cb);
                let c = self.mul_coef(ca.clone(), cb);
                items.push((m, c, Rational::one()));
            }
        }
        self.gather(items)
    }

    pub(crate) fn scale(&mut self, p: &Poly<Coef>, c: Id) -> Poly<Coef> {
        let mut out = Poly::default();
        for (m, k) in &p.terms {
            let v = self.mul_coef(k.clone(), c);
            if !self.coef_is_zero(&v) {
                out.terms.push((mono_copy(m), v));
            }
        }
        out
    }

    pub(crate) fn pow(&mut self, p: &Poly<Coef>, e: u32) -> Poly<Coef> {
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
    fn powers(&mut self, h: &Poly<Coef>) -> Vec<Poly<Coef>> {
        let max = self.limits.max_total();
        let mut out: Vec<Poly<Coef>> = Vec::new();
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
    fn series(
        &mut self,
        powers: &[Poly<Coef>],
        coeffs: &mut dyn FnMut(&mut Context, u32) -> Id,
    ) -> Poly<Coef> {
        let mut items = Items::new();
        let c0 = coeffs(self.ctx, 0);
        if !self.ctx.is_zero(c0) {
            items.push((Mono::new(), Coef::Id(c0), Rational::one()));
        }
        for (i, p) in powers.iter().enumerate() {
            let c = coeffs(self.ctx, i as u32 + 1);
            if self.ctx.is_zero(c) {
                continue;
            }
            for (m, k) in &p.terms {
                let v = self.mul_coef(k.clone(), c);
                items.push((mono_copy(m), v, Rational::one()));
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
    fn square_truncates(&self, terms: &[(Mono, Coef)]) -> bool {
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
        h_terms: impl IntoIterator<Item = (Mono, Coef)>,
        kind: Trig,
        sin_c0: Id,
        cos_c0: Id,
    ) -> Poly<Coef> {
        let (c, d, negate) = match kind {
            Trig::Sin => (sin_c0, cos_c0, false),
            _ => (cos_c0, sin_c0, true),
        };
        // The monomials are distinct and sorted after the constant one, so this is what
        // `gather` makes of them, without sorting or grouping.
        let mut out = self.constant(c);
        for (m, k) in h_terms {
            let mut v = self.mul_coef(k, d);
            if self.coef_is_zero(&v) {
                continue;
            }
            if negate {
                v = self.neg_coef(v);
            }
            out.terms.push((m, v));
        }
        out
    }

    /// `1 / p` as a series about the constant part.
    /// Only called for expressions that mention a variable: in exact mode that is not a
    /// polynomial; truncated, it needs a non-zero constant part (the point of expansion
    /// must not be a pole, even when the truncated argument vanishes entirely).
    pub(crate) fn inverse(&mut self, p: &Poly<Coef>, what: Id) -> Result<Poly<Coef>> {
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
    pub(crate) fn trig(&mut self, p: Poly<Coef>, kind: Trig, what: Id) -> Result<Poly<Coef>> {
        self.need_truncation(what)?;
        let c0 = self.constant_of(&p);
        // sin(c0 + h) = sin c0 cos h + cos c0 sin h
        let sin_c0 = self.ctx.sin(c0);
        let cos_c0 = self.ctx.cos(c0);
        let linear = kind != Trig::Tan;
        let h_terms = p.nonconstant();
        if linear && !h_terms.is_empty() && self.square_truncates(h_terms) {
            // The common case (first order), decided without computing h^2.
            let skip = p.terms.len() - h_terms.len();
            let h_terms = p.terms.into_iter().skip(skip);
            return Ok(self.trig_first_order(h_terms, kind, sin_c0, cos_c0));
        }
        let h = self.without_constant(&p);
        let powers = self.powers(&h);
        if powers.len() == 1 && linear {
            return Ok(self.trig_first_order(h.terms, kind, sin_c0, cos_c0));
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
            Trig::Sin => Ok(sin_p(self)),
            Trig::Cos => Ok(cos_p(self)),
            Trig::Tan => {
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
    pub(crate) fn sqrt(&mut self, p: &Poly<Coef>, what: Id) -> Result<Poly<Coef>> {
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

    /// `f(p_1, .., p_n)` as a series about the arguments' constant parts: the fast
    /// paths for sin, cos, tan and sqrt, the Taylor series of the partial derivatives
    /// otherwise. `what` is the call (for messages).
    fn call(
        &mut self,
        f: crate::Func,
        args: &[Id],
        mut polys: Vec<Poly<Coef>>,
        what: Id,
    ) -> Result<Poly<Coef>> {
        use crate::func::Series;
        match self.ctx.series_kind(f) {
            Series::Sin | Series::Cos | Series::Tan if polys.len() == 1 => {
                let kind = match self.ctx.series_kind(f) {
                    Series::Sin => Trig::Sin,
                    Series::Cos => Trig::Cos,
                    _ => Trig::Tan,
                };
                let p = polys.pop().unwrap_or_default();
                self.trig(p, kind, what)
            }
            Series::Sqrt if polys.len() == 1 => self.sqrt(&polys[0], what),
            Series::Deadzone if polys.len() == 2 => {
                self.need_truncation(what)?;
                let cx0 = self.constant_of(&polys[0]);
                let cd = self.constant_of(&polys[1]);
                if self.ctx.is_zero(cx0) && !self.ctx.is_zero(cd) {
                    // Inside the band: zero to every order, while the width is positive.
                    let why = format!(
                        "`{}` is zero near the operating point only for a positive width",
                        self.ctx.to_text_short(what)
                    );
                    self.ctx.assume_positive(cd, why);
                    return Ok(Poly::default());
                }
                self.taylor(f, args, &polys, what)
            }
            Series::Drop => {
                self.need_truncation(what)?;
                Ok(Poly::default())
            }
            _ => self.taylor(f, args, &polys, what),
        }
    }

    /// The Taylor series of `f` about the arguments' constant parts `c`, to the
    /// total order the limits admit: `sum over alpha of d^alpha f(c) h^alpha / alpha!`,
    /// the derivatives taken of `f` at placeholder arguments (once per function and
    /// multi-index) and evaluated at `c`. A kink of `f` at `c` (one of its kink
    /// expressions identically zero there) is [`Error::Kink`].
    fn taylor(
        &mut self,
        f: crate::Func,
        args: &[Id],
        polys: &[Poly<Coef>],
        what: Id,
    ) -> Result<Poly<Coef>> {
        self.need_truncation(what)?;
        let c: Vec<Id> = polys.iter().map(|p| self.constant_of(p)).collect();
        let h: Vec<Poly<Coef>> = polys.iter().map(|p| self.without_constant(p)).collect();
        let kinks_at = self.ctx.kinks(f, &c)?;
        if let Some(k) = kinks_at.iter().position(|&k| self.ctx.is_zero(k)) {
            let written = self.ctx.kinks(f, args)?;
            let at = written.get(k).copied().unwrap_or(what);
            return Err(Error::Kink {
                expr: self.ctx.to_text_short(what),
                at: self.ctx.to_text_short(at),
            });
        }
        let f0 = self.ctx.call(f, &c)?;
        let mut acc = self.constant(f0);
        if h.iter().all(|p| p.terms.is_empty()) {
            return Ok(acc);
        }
        let n = args.len();
        let xs: Vec<Symbol> = (0..n)
            .map(|i| self.ctx.placeholder(i))
            .collect::<Result<_>>()?;
        let pairs: Vec<(Id, Id)> = xs
            .iter()
            .map(|s| self.ctx.sym(*s))
            .zip(c.iter().copied())
            .collect();
        // (multi-index, index of its last differentiation, derivative at the placeholders)
        let mut level: Vec<(SmallVec<[u8; 4]>, usize, Id)> = Vec::new();
        let xe: Vec<Id> = pairs.iter().map(|p| p.0).collect();
        level.push((smallvec::smallvec![0; n], 0, self.ctx.call(f, &xe)?));
        for _ in 0..self.limits.max_total() {
            let mut next = Vec::new();
            for (alpha, last, e) in &level {
                for i in *last..n {
                    if h[i].terms.is_empty() {
                        continue;
                    }
                    let mut a2 = alpha.clone();
                    a2[i] += 1;
                    let key = (f, a2.clone());
                    let d = match self.ctx.taylor_cache.get(&key) {
                        Some(&d) => d,
                        None => {
                            let d = self.ctx.diff(*e, xs[i])?;
                            self.ctx.taylor_cache.insert(key, d);
                            d
                        }
                    };
                    if !self.ctx.is_zero(d) {
                        next.push((a2, i, d));
                    }
                }
            }
            for (alpha, _, d) in &next {
                let mut term = self.constant(self.ctx.one());
                let mut factorial = Rational::one();
                for (i, &k) in alpha.iter().enumerate() {
                    if k == 0 {
                        continue;
                    }
                    let hk = self.pow(&h[i], u32::from(k));
                    term = self.mul(&term, &hk);
                    factorial = factorial.mul(&Rational::factorial(u32::from(k)));
                }
                if term.terms.is_empty() {
                    continue;
                }
                let dc = self.ctx.subs(*d, &pairs)?;
                let inv = factorial.recip().unwrap_or_else(Rational::one);
                let coef = self.ctx.scale(dc, &inv);
                if self.ctx.is_zero(coef) {
                    continue;
                }
                let t = self.scale(&term, coef);
                acc = self.combine(&[(&acc, Rational::one()), (&t, Rational::one())]);
            }
            if next.is_empty() {
                break;
            }
            level = next;
        }
        Ok(acc)
    }

    /// The polynomial with every coefficient interned.
    fn interned(&mut self, p: &Poly<Coef>) -> Poly {
        Poly {
            terms: p
                .terms
                .iter()
                .map(|(m, c)| (mono_copy(m), self.id(c)))
                .collect(),
        }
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

/// What [`Context::polys_of`] keeps per reachable node.
#[derive(Clone, Copy)]
struct Slot {
    /// Reads of this node's polynomial still to come (one per parent, one per root).
    uses: u32,
    /// Position of the polynomial in [`Memo::polys`], or [`Slot::CONSTANT`].
    poly: u32,
}

impl Slot {
    /// A node without a variable: a constant coefficient, no polynomial.
    const CONSTANT: u32 = u32::MAX;
}

/// The polynomials of the nodes visited so far. A polynomial is moved to the parent
/// that reads it last, so its storage is reused and its pending products grow in place.
struct Memo {
    slots: IdMap<Slot>,
    polys: Vec<Poly<Coef>>,
    /// Positions in `polys` free for reuse.
    free: Vec<u32>,
}

impl Memo {
    fn has_poly(&self, id: Id) -> bool {
        self.slots.get(id).is_some_and(|s| s.poly != Slot::CONSTANT)
    }

    /// The polynomial of `id` for one of its readers: a copy, or the polynomial itself
    /// for the last reader. `None` for a constant.
    fn read(&mut self, id: Id) -> Option<Poly<Coef>> {
        let slot = self.slots.get_mut(id)?;
        if slot.poly == Slot::CONSTANT {
            return None;
        }
        let at = slot.poly;
        slot.uses = slot.uses.saturating_sub(1);
        if slot.uses > 0 {
            return Some(self.polys[at as usize].clone());
        }
        slot.poly = Slot::CONSTANT;
        self.free.push(at);
        Some(std::mem::take(&mut self.polys[at as usize]))
    }

    fn get(&self, id: Id) -> Option<&Poly<Coef>> {
        match self.slots.get(id) {
            Some(s) if s.poly != Slot::CONSTANT => Some(&self.polys[s.poly as usize]),
            _ => None,
        }
    }

    fn store(&mut self, id: Id, p: Poly<Coef>) {
        let at = match self.free.pop() {
            Some(at) => {
                self.polys[at as usize] = p;
                at
            }
            None => {
                self.polys.push(p);
                self.polys.len() as u32 - 1
            }
        };
        if let Some(slot) = self.slots.get_mut(id) {
            slot.poly = at;
        }
    }
}

/// Marked node ids, taken highest first: a node's children have smaller ids, so every
/// parent is taken before its children. Bit `w` of `summary[w / 64]` is set exactly when
/// `words[w]` is non-zero, so a sparse set in a large arena is scanned quickly.
struct Marks<'a> {
    words: &'a mut [u64],
    summary: Vec<u64>,
    /// No word of `summary` above this one has a bit set.
    top: usize,
}

impl<'a> Marks<'a> {
    fn new(words: &'a mut [u64]) -> Self {
        let summary = vec![0; words.len().div_ceil(64).max(1)];
        let top = summary.len() - 1;
        Marks {
            words,
            summary,
            top,
        }
    }

    /// Mark `i`; false when it was marked already.
    fn mark(&mut self, i: usize) -> bool {
        let (w, b) = (i / 64, i % 64);
        if self.words[w] >> b & 1 == 1 {
            return false;
        }
        self.words[w] |= 1 << b;
        self.summary[w / 64] |= 1 << (w % 64);
        true
    }

    /// Unmark and return the highest marked id.
    fn pop_max(&mut self) -> Option<usize> {
        loop {
            let s = self.summary[self.top];
            if s == 0 {
                if self.top == 0 {
                    return None;
                }
                self.top -= 1;
                continue;
            }
            let w = self.top * 64 + (63 - s.leading_zeros() as usize);
            let word = self.words[w];
            let b = 63 - word.leading_zeros() as usize;
            self.words[w] = word & !(1 << b);
            if self.words[w] == 0 {
                self.summary[self.top] &= !(1 << (w % 64));
            }
            return Some(w * 64 + b);
        }
    }
}

impl Context {
    /// Every node reachable from `roots`, children before parents (ascending id), each
    /// with a [`Slot`] counting its readers: its parents, and one per root occurrence.
    /// One sweep down from the highest root instead of a search, a sort and a count.
    /// With `stop_at_dropped`, the arguments of a `nonlinear_only(..)` call are not
    /// visited (a truncated series drops the call whole, kinks inside it included).
    fn reach(&self, roots: &[Id], stop_at_dropped: bool) -> (Vec<Id>, IdMap<Slot>) {
        self.with_scratch_bits(|words| {
            let mut marks = Marks::new(words);
            let mut slots: IdMap<Slot> = self.id_map(64);
            let read = |marks: &mut Marks<'_>, slots: &mut IdMap<Slot>, c: Id| {
                if marks.mark(c.index()) {
                    let slot = Slot {
                        uses: 1,
                        poly: Slot::CONSTANT,
                    };
                    slots.insert(c, slot);
                } else if let Some(s) = slots.get_mut(c) {
                    s.uses += 1;
                }
            };
            for &r in roots {
                read(&mut marks, &mut slots, self.valid(r));
            }
            let mut order = Vec::new();
            while let Some(i) = marks.pop_max() {
                let id = Id(i as u32);
                order.push(id);
                if stop_at_dropped
                    && let Node::Call(f, _) = &self.nodes[i].node
                    && self.series_kind(*f) == crate::func::Series::Drop
                {
                    continue;
                }
                for c in self.nodes[i].node.children() {
                    read(&mut marks, &mut slots, c);
                }
            }
            order.reverse();
            (order, slots)
        })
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
        // Only nodes that mention a variable get a polynomial (possibly zero after
        // truncation); a node without one is a constant coefficient.
        let (order, slots) = self.reach(exprs, limits.truncated());
        let mut memo = Memo {
            slots,
            polys: Vec::with_capacity(order.len()),
            free: Vec::new(),
        };
        let mut alg = PolyAlgebra { ctx: self, limits };
        for &id in &order {
            let node = &alg.ctx.nodes[id.index()].node;
            let p = match node {
                Node::Num(_) => continue,
                Node::Sym(_) => match var_index.get(&id) {
                    Some(&v) => alg.var(v),
                    None => continue,
                },
                // `nonlinear_only(..)` is dropped from truncated equations whether or
                // not it mentions a variable (a constant inside it is not linear
                // either: the user asked for it to be left out).
                Node::Call(f, _)
                    if alg.limits.truncated()
                        && alg.ctx.series_kind(*f) == crate::func::Series::Drop =>
                {
                    Poly::default()
                }
                _ if !node.children().any(|c| memo.has_poly(c)) => continue,
                Node::Add { constant, terms } => {
                    let mut groups = Groups::default();
                    if !constant.is_zero() {
                        groups.push(Mono::new(), Coef::Id(alg.ctx.one()), constant.clone());
                    }
                    for (t, k) in terms.iter() {
                        match memo.read(*t) {
                            Some(pt) => {
                                for (m, c) in pt.terms {
                                    groups.push(m, c, k.clone());
                                }
                            }
                            // A term is never a number, so its constant polynomial is itself.
                            None => groups.push(Mono::new(), Coef::Id(*t), k.clone()),
                        }
                    }
                    alg.finish(groups)
                }
                Node::Mul { coeff, factors } => {
                    let (coeff, factors) = (coeff.clone(), factors.clone());
                    alg.product_poly(&coeff, &factors, &mut memo, vars)?
                }
                Node::Call(f, args) => {
                    let (f, args) = (*f, args.clone());
                    let polys: Vec<Poly<Coef>> = args
                        .iter()
                        .map(|a| memo.read(*a).unwrap_or_else(|| alg.constant(*a)))
                        .collect();
                    alg.call(f, &args, polys, id)
                        .map_err(|err| with_symbol(err, alg.ctx, id, vars))?
                }
            };
            memo.store(id, p);
        }
        let out = exprs
            .iter()
            .map(|e| match memo.get(*e) {
                Some(p) => {
                    let p = p.clone();
                    alg.interned(&p)
                }
                None => {
                    let c = alg.constant(*e);
                    alg.interned(&c)
                }
            })
            .collect();
        self.release(memo.slots);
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
        memo: &mut Memo,
        vars: &[Id],
    ) -> Result<Poly<Coef>> {
        let mut acc: Option<Poly<Coef>> = None;
        // Constant factors (and the coefficient) multiply every coefficient.
        let mut consts: SmallVec<[(Id, i64); 4]> = SmallVec::new();
        if !coeff.is_one() {
            consts.push((self.ctx.num(coeff.clone()), 1));
        }
        for &(b, e) in factors {
            let Some(pb) = memo.read(b) else {
                consts.push((b, i64::from(e)));
                continue;
            };
            let pe = if e == 1 {
                pb
            } else if e > 0 {
                self.pow(&pb, e as u32)
            } else {
                let inv = self
                    .inverse(&pb, b)
                    .map_err(|err| with_symbol(err, self.ctx, b, vars))?;
                self.pow(&inv, e.unsigned_abs())
            };
            acc = Some(match acc {
                None => pe,
                Some(a) => self.mul(&a, &pe),
            });
        }
        let Some(acc) = acc else {
            return Ok(Poly::default());
        };
        if consts.is_empty() {
            return Ok(acc);
        }
        let mut out = Poly::default();
        let mut items = consts.clone();
        for (m, c) in acc.terms {
            items.truncate(consts.len());
            items.push((self.id(&c), 1));
            let v = self.ctx.power_product(&items)?;
            if !self.ctx.is_zero(v) {
                out.terms.push((m, Coef::Id(v)));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `mul_coef` and `neg_coef` build exactly the nodes that `Context::mul` and
    /// `Context::linear_combination(0, [(v, -1)])` build, along random chains of
    /// factors (plain bases, numbers, square roots, products small and large, sums,
    /// repeats), so products left uninterned intern to the eager result.
    #[test]
    fn lazy_products_intern_to_the_eager_ones() {
        let mut cx = Context::new();
        let syms: Vec<Id> = (0..16)
            .map(|i| cx.parameter(&format!("s{i}")).unwrap_or(cx.zero()))
            .collect();
        let mut bases = syms.clone();
        let (s0, s1, s2) = (syms[0], syms[1], syms[2]);
        let extra = [
            cx.sin(s0),
            cx.cos(s1),
            cx.sqrt(s2).unwrap_or(s2),
            cx.int(3),
            cx.rational(-1, 2).unwrap_or(s0),
            cx.add(s0, s1),
            cx.mul(s0, s1),
            cx.scale(s2, &Rational::from_int(2)),
            cx.pow(s1, 2).unwrap_or(s1),
            cx.product(syms.iter().copied().take(14)),
        ];
        bases.extend(extra);
        let neg_sin = cx.neg(extra[0]);
        bases.push(neg_sin);
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = |n: usize| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as usize
        };
        let minus_one = [Rational::from_int(-1)];
        for _ in 0..3000 {
            let mut alg = PolyAlgebra {
                ctx: &mut cx,
                limits: Limits::exact(1),
            };
            let first = bases[next(bases.len())];
            let (mut lazy, mut eager) = (Coef::Id(first), first);
            for _ in 0..24 {
                if next(6) == 0 {
                    lazy = alg.neg_coef(lazy);
                    let e = [(eager, minus_one[0].clone())];
                    eager = alg.ctx.linear_combination(&Rational::zero(), &e);
                } else {
                    let d = bases[next(bases.len())];
                    lazy = alg.mul_coef(lazy, d);
                    eager = alg.ctx.mul(eager, d);
                }
                assert_eq!(alg.id(&lazy), eager, "{}", alg.ctx.to_text(eager));
            }
        }
    }
}
