//! Property tests of the symbolic engine on random expression trees.
//!
//! A random tree [`E`] (numbers, the symbols `x, y, z` (coordinates) and `a, b`
//! (parameters), `+ - * /`, unary minus, small integer powers, `sin cos tan sqrt`) is
//! built into a fresh [`Context`] and pushed through the engine's operations. Each
//! property compares the engine with a route that does not share its code:
//!
//! - **values**: the tree is evaluated directly in `f64` by [`walk`], operator by
//!   operator as written, never looking at the canonical form; the engine's result is
//!   evaluated by `Context::eval` (its own tape) on the canonical DAG. Canonicalisation,
//!   expansion, substitution, collection and linear solving must all preserve the value.
//! - **derivatives**: `Context::diff` and `Context::time_derivative` against central
//!   finite differences of the direct `f64` evaluation.
//! - **truncation**: against the numeric limit (the truncation's value and slope at 0
//!   are those of the tree, estimated by finite differences of the direct evaluation,
//!   and its error shrinks like `eps^2` when the small quantity is scaled by `eps`);
//!   against the Taylor coefficients computed by another part of the engine (`diff`
//!   then `subs` at 0); and against itself at another order.
//! - **canonical order**: operands given in another order, the same tree built in a
//!   context that declared its symbols in reverse order after building unrelated junk,
//!   must give the same id (same context) or the same text and LaTeX (other context).
//! - **totality**: every public operation on random input returns `Ok` or `Err`,
//!   never panics; linear solutions satisfy their system.
//! - **exact rationals**: huge powers of rationals round-trip exactly.
//!
//! Numeric comparisons use a relative + absolute tolerance plus a term proportional to
//! the rounding either route can suffer: the largest intermediate magnitude met, and
//! (for the direct route) the measured response to perturbing every intermediate (see
//! [`reference`]). Rounding is not an engine bug; points where a value or that scale is
//! non-finite or beyond [`HUGE`] are skipped.
//!
//! Engine bugs this suite found are pinned at the end of the file as regression tests
//! and properties (all fixed; a stack-overflow regression would abort the binary).
//! Some properties still carry the guards they used while those bugs were open (the
//! analytic-sqrt [`safe_expr`], accepted error kinds); the regression section checks the
//! unguarded behaviour.

use kane_core::{
    Context, Error, Id, Node, Orders, Rational, Role, SUM_SPLICE_LIMIT, Symbol, identifier,
};
use proc_macro2::{Ident, Span, TokenStream};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use proptest::test_runner::TestCaseError;
use quote::quote;
use std::fmt;

// ---------------------------------------------------------------------------------
// Symbols, points and tolerances
// ---------------------------------------------------------------------------------

const NAMES: [&str; 5] = ["x", "y", "z", "a", "b"];
const ROLES: [Role; 5] = [
    Role::Coordinate,
    Role::Coordinate,
    Role::Coordinate,
    Role::Parameter,
    Role::Parameter,
];
const X: usize = 0;
const Y: usize = 1;
const Z: usize = 2;
const A: usize = 3;
const B: usize = 4;

/// Values of the time derivatives `x', y', z', a', b'` (parameters are constant).
const RATES: [f64; 5] = [1.0, 2.0, -1.0, 0.0, 0.0];

/// Values (and intermediates) beyond this are not compared.
const HUGE: f64 = 1e8;

/// Values of `x, y, z, a, b`.
type Point = [f64; 5];

fn config() -> ProptestConfig {
    with_cases(256)
}

/// More cases, for the properties that hunt the (fixed) bugs of the regression section.
fn bug_hunt() -> ProptestConfig {
    with_cases(2048)
}

fn with_cases(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        max_global_rejects: 8192,
        // Never write regression files next to the test: the seed is in the failure.
        failure_persistence: None,
        // A fixed seed keeps CI reproducible; explore other cases with
        // `PROPTEST_RNG_SEED=<u64> cargo test -p kane-core --test props`.
        rng_seed: RngSeed::Fixed(
            std::env::var("PROPTEST_RNG_SEED")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(0x6b61_6e65),
        ),
        ..ProptestConfig::default()
    }
}

/// True for a value worth comparing: finite, and neither it nor an intermediate huge.
fn usable(v: f64, scale: f64) -> bool {
    v.is_finite() && v.abs() <= HUGE && scale <= HUGE
}

/// `a` and `b` agree up to `rel` (relative and absolute) plus the rounding that
/// cancellation of intermediates of size `scale` can cause.
fn close(a: f64, b: f64, scale: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs() + b.abs()) + 1e-11 * scale
}

fn reject(why: &'static str) -> TestCaseError {
    TestCaseError::reject(why)
}

// ---------------------------------------------------------------------------------
// Random expression trees
// ---------------------------------------------------------------------------------

/// An expression tree as written, before any canonicalisation.
#[derive(Clone)]
enum E {
    /// `n / d` with `d > 0`.
    Num(i64, i64),
    /// Index into [`NAMES`].
    Sym(usize),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    Neg(Box<E>),
    Pow(Box<E>, i32),
    Div(Box<E>, Box<E>),
    Sin(Box<E>),
    Cos(Box<E>),
    Tan(Box<E>),
    Sqrt(Box<E>),
}

use E::*;

fn bx(e: E) -> Box<E> {
    Box::new(e)
}

impl E {
    /// Binding strength, for printing with few parentheses.
    fn prec(&self) -> u8 {
        match self {
            Num(n, 1) if *n >= 0 => 5,
            Num(_, 1) => 3,
            Num(..) => 2,
            Sym(_) | Sin(_) | Cos(_) | Tan(_) | Sqrt(_) => 5,
            Pow(..) => 4,
            Neg(_) => 3,
            Mul(..) | Div(..) => 2,
            Add(..) | Sub(..) => 1,
        }
    }

    /// `sqrt(e^2 + 1)`: a square root that is real and analytic everywhere.
    fn safe_sqrt(e: E) -> E {
        Sqrt(bx(Add(bx(Pow(bx(e), 2)), bx(Num(1, 1)))))
    }
}

/// Readable infix, used in failure messages (it is the minimal reproduction).
impl fmt::Display for E {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sub = |f: &mut fmt::Formatter<'_>, e: &E, need: u8| {
            if e.prec() < need {
                write!(f, "({e})")
            } else {
                write!(f, "{e}")
            }
        };
        match self {
            Num(n, 1) => write!(f, "{n}"),
            Num(n, d) => write!(f, "{n}/{d}"),
            Sym(i) => f.write_str(NAMES[*i]),
            Add(l, r) => {
                sub(f, l, 1)?;
                f.write_str(" + ")?;
                sub(f, r, 2)
            }
            Sub(l, r) => {
                sub(f, l, 1)?;
                f.write_str(" - ")?;
                sub(f, r, 2)
            }
            Mul(l, r) => {
                sub(f, l, 2)?;
                f.write_str("*")?;
                sub(f, r, 3)
            }
            Div(l, r) => {
                sub(f, l, 2)?;
                f.write_str("/")?;
                sub(f, r, 3)
            }
            Neg(a) => {
                f.write_str("-")?;
                sub(f, a, 4)
            }
            Pow(a, k) => {
                sub(f, a, 5)?;
                if *k < 0 {
                    write!(f, "^({k})")
                } else {
                    write!(f, "^{k}")
                }
            }
            Sin(a) => write!(f, "sin({a})"),
            Cos(a) => write!(f, "cos({a})"),
            Tan(a) => write!(f, "tan({a})"),
            Sqrt(a) => write!(f, "sqrt({a})"),
        }
    }
}

/// Failure reports show the infix form.
impl fmt::Debug for E {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self}")
    }
}

fn leaf() -> BoxedStrategy<E> {
    prop_oneof![
        1 => (-4i64..=4, 1i64..=3).prop_map(|(n, d)| Num(n, d)),
        2 => (0..NAMES.len()).prop_map(Sym),
    ]
    .boxed()
}

/// Random trees of depth at most `depth` (at most `2^depth` leaves). With `raw_sqrt`, square roots
/// take arbitrary arguments (NaN points are skipped); otherwise every square root is
/// [`E::safe_sqrt`], real and analytic everywhere.
fn tree(raw_sqrt: bool, depth: u32) -> BoxedStrategy<E> {
    leaf()
        .prop_recursive(depth, 4 << depth, 1, move |inner| {
            let bin = |f: fn(Box<E>, Box<E>) -> E| {
                (inner.clone(), inner.clone()).prop_map(move |(l, r)| f(bx(l), bx(r)))
            };
            let un = |f: fn(Box<E>) -> E| inner.clone().prop_map(move |a| f(bx(a)));
            let safe = inner.clone().prop_map(E::safe_sqrt);
            let sqrt = if raw_sqrt {
                un(Sqrt).boxed()
            } else {
                safe.clone().boxed()
            };
            prop_oneof![
                3 => bin(Add),
                2 => bin(Sub),
                3 => bin(Mul),
                1 => un(Neg),
                2 => (inner.clone(), -2i32..=3).prop_map(|(a, k)| Pow(bx(a), k)),
                2 => bin(Div),
                1 => un(Sin),
                1 => un(Cos),
                1 => un(Tan),
                1 => safe,
                1 => sqrt,
            ]
        })
        .boxed()
}

/// Trees with arbitrary square roots.
fn expr() -> BoxedStrategy<E> {
    tree(true, 5)
}

/// Smaller trees (at most 16 leaves), for operands substituted into other trees.
fn small_expr() -> BoxedStrategy<E> {
    tree(true, 4)
}

/// Trees whose square roots are all analytic (see [`tree`]).
fn safe_expr() -> BoxedStrategy<E> {
    tree(false, 5)
}

/// A point with every coordinate in `±[0.2, 1.4]`.
fn point() -> impl Strategy<Value = Point> {
    let coord = prop_oneof![0.2f64..1.4, -1.4f64..-0.2];
    prop::array::uniform5(coord)
}

/// `e` with `f` applied to each direct child; leaves are unchanged.
fn map_children(e: &E, f: &dyn Fn(&E) -> E) -> E {
    let m = |e: &E| bx(f(e));
    match e {
        Num(..) | Sym(_) => e.clone(),
        Add(l, r) => Add(m(l), m(r)),
        Mul(l, r) => Mul(m(l), m(r)),
        Sub(l, r) => Sub(m(l), m(r)),
        Div(l, r) => Div(m(l), m(r)),
        Neg(a) => Neg(m(a)),
        Pow(a, k) => Pow(m(a), *k),
        Sin(a) => Sin(m(a)),
        Cos(a) => Cos(m(a)),
        Tan(a) => Tan(m(a)),
        Sqrt(a) => Sqrt(m(a)),
    }
}

/// The same tree with the operands of every `+` and `*` swapped.
fn mirror(e: &E) -> E {
    match map_children(e, &mirror) {
        Add(l, r) => Add(r, l),
        Mul(l, r) => Mul(r, l),
        other => other,
    }
}

/// Upper bound on the number of parts (terms and constant) of the expanded `e` raised
/// to a positive (`up`) or negative power: a sum under a negative power stays one
/// factor, `1/(1/s)` is `s` again, and `sqrt(s)^2` is `s`.
fn expanded_terms_signed(e: &E, up: bool) -> f64 {
    let t = expanded_terms_signed;
    match e {
        Num(..) | Sym(_) | Sin(_) | Cos(_) | Tan(_) => 1.0,
        Add(l, r) | Sub(l, r) if up => t(l, true) + t(r, true),
        Add(..) | Sub(..) => 1.0,
        Mul(l, r) => t(l, up) * t(r, up),
        Div(l, r) => t(l, up) * t(r, !up),
        Neg(a) => t(a, up),
        Pow(a, k) => t(a, (*k > 0) == up).powi(k.abs()),
        Sqrt(a) => t(a, up).sqrt(),
    }
}

/// Upper bound on the number of parts of the expanded `e`.
fn expanded_terms(e: &E) -> f64 {
    expanded_terms_signed(e, true)
}

/// Every subtree of `e` (children before parents).
fn subtrees(e: &E) -> Vec<&E> {
    let mut out = Vec::new();
    let mut stack = vec![e];
    while let Some(t) = stack.pop() {
        out.push(t);
        match t {
            Num(..) | Sym(_) => {}
            Add(l, r) | Sub(l, r) | Mul(l, r) | Div(l, r) => {
                stack.push(l);
                stack.push(r);
            }
            Neg(a) | Pow(a, _) | Sin(a) | Cos(a) | Tan(a) | Sqrt(a) => stack.push(a),
        }
    }
    out.reverse();
    out
}

/// The largest expansion `expand` performs anywhere in `e` (arguments and
/// denominators are expanded too): bounds the cost of a random expansion.
fn expansion_work(e: &E) -> f64 {
    subtrees(e)
        .into_iter()
        .map(expanded_terms)
        .fold(0.0, f64::max)
}

/// True when `e` mentions symbol `i`.
fn mentions(e: &E, i: usize) -> bool {
    subtrees(e)
        .into_iter()
        .any(|t| matches!(t, Sym(j) if *j == i))
}

/// True when `e` is, as written, a polynomial in symbol `i`.
fn polynomial_in(e: &E, i: usize) -> bool {
    match e {
        Num(..) | Sym(_) => true,
        Add(l, r) | Sub(l, r) | Mul(l, r) => polynomial_in(l, i) && polynomial_in(r, i),
        Neg(a) => polynomial_in(a, i),
        Pow(a, k) => !mentions(a, i) || (*k >= 0 && polynomial_in(a, i)),
        Div(l, r) => polynomial_in(l, i) && !mentions(r, i),
        Sin(a) | Cos(a) | Tan(a) | Sqrt(a) => !mentions(a, i),
    }
}

// ---------------------------------------------------------------------------------
// The independent route: direct f64 evaluation of the tree
// ---------------------------------------------------------------------------------

/// State of one direct evaluation.
struct Walk {
    /// Largest intermediate magnitude met.
    big: f64,
    /// Relative perturbation applied to every intermediate result (0 for none).
    jitter: f64,
    /// Pseudo-random signs of the perturbations.
    state: u64,
}

impl Walk {
    fn new(jitter: f64) -> Self {
        Walk {
            big: 0.0,
            jitter,
            state: 0x9E37_79B9_7F4A_7C15,
        }
    }

    /// Record an intermediate result, perturbed by `±jitter` (relative).
    fn note(&mut self, v: f64) -> f64 {
        self.state = self
            .state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let sign = if self.state >> 63 == 0 { 1.0 } else { -1.0 };
        let v = v * (1.0 + sign * self.jitter);
        self.big = self.big.max(v.abs());
        v
    }
}

/// The value of `e` at `p`, operator by operator as written.
fn walk(e: &E, p: &Point, w: &mut Walk) -> f64 {
    let v = match e {
        Num(n, d) => *n as f64 / *d as f64,
        Sym(i) => p[*i],
        Add(l, r) => walk(l, p, w) + walk(r, p, w),
        Sub(l, r) => walk(l, p, w) - walk(r, p, w),
        Mul(l, r) => walk(l, p, w) * walk(r, p, w),
        Div(l, r) => walk(l, p, w) / walk(r, p, w),
        Neg(a) => -walk(a, p, w),
        Pow(a, k) => walk(a, p, w).powi(*k),
        Sin(a) => walk(a, p, w).sin(),
        Cos(a) => walk(a, p, w).cos(),
        Tan(a) => walk(a, p, w).tan(),
        Sqrt(a) => walk(a, p, w).sqrt(),
    };
    w.note(v)
}

/// Value of `e` at `p` and the scale of its rounding error, when usable. The scale is
/// the largest intermediate magnitude, raised by the response of the result to a
/// `1e-12` relative perturbation of every intermediate (forward error analysis by
/// experiment): ill-conditioned trees such as `tan(tan(a/y))` near a pole get a
/// correspondingly loose tolerance, or are skipped when the response is huge.
fn reference(e: &E, p: &Point) -> Option<(f64, f64)> {
    let mut plain = Walk::new(0.0);
    let v = walk(e, p, &mut plain);
    let mut jittered = Walk::new(1e-12);
    let vj = walk(e, p, &mut jittered);
    let scale = plain.big + 1e9 * (v - vj).abs();
    usable(v, scale).then_some((v, scale))
}

/// `p` with coordinate `i` replaced.
fn with(p: &Point, i: usize, v: f64) -> Point {
    let mut q = *p;
    q[i] = v;
    q
}

// ---------------------------------------------------------------------------------
// The engine route
// ---------------------------------------------------------------------------------

/// A context with the five symbols declared.
struct Env {
    cx: Context,
    syms: [Symbol; 5],
}

impl Env {
    fn new() -> Self {
        Self::declared_in(&[X, Y, Z, A, B])
    }

    /// Declare the symbols in the given order.
    fn declared_in(order: &[usize; 5]) -> Self {
        let mut cx = Context::new();
        let mut syms = [None; 5];
        for &i in order {
            syms[i] = Some(cx.symbol(NAMES[i], ROLES[i]).expect("a fresh name"));
        }
        Env {
            cx,
            syms: syms.map(|s| s.expect("every symbol declared")),
        }
    }

    fn id(&self, i: usize) -> Id {
        self.cx.sym(self.syms[i])
    }

    fn build(&mut self, e: &E) -> kane_core::Result<Id> {
        Ok(match e {
            Num(n, d) => self.cx.rational(*n, *d)?,
            Sym(i) => self.id(*i),
            Add(l, r) => {
                let (l, r) = (self.build(l)?, self.build(r)?);
                self.cx.add(l, r)
            }
            Sub(l, r) => {
                let (l, r) = (self.build(l)?, self.build(r)?);
                self.cx.sub(l, r)
            }
            Mul(l, r) => {
                let (l, r) = (self.build(l)?, self.build(r)?);
                self.cx.mul(l, r)
            }
            Div(l, r) => {
                let (l, r) = (self.build(l)?, self.build(r)?);
                self.cx.div(l, r)?
            }
            Neg(a) => {
                let a = self.build(a)?;
                self.cx.neg(a)
            }
            Pow(a, k) => {
                let a = self.build(a)?;
                self.cx.pow(a, *k)?
            }
            Sin(a) => {
                let a = self.build(a)?;
                self.cx.sin(a)
            }
            Cos(a) => {
                let a = self.build(a)?;
                self.cx.cos(a)
            }
            Tan(a) => {
                let a = self.build(a)?;
                self.cx.tan(a)
            }
            Sqrt(a) => {
                let a = self.build(a)?;
                self.cx.sqrt(a)?
            }
        })
    }

    /// The value of a symbol at `p`; derivative symbols `x'` take [`RATES`].
    fn value_of(&self, s: Symbol, p: &Point) -> Option<f64> {
        let index = |s: Symbol| self.syms.iter().position(|t| *t == s);
        match index(s) {
            Some(i) => Some(p[i]),
            None => match self.cx.symbol_info(s).role {
                Role::Derivative { of } => index(of).map(|i| RATES[i]),
                _ => None,
            },
        }
    }

    fn eval(&self, id: Id, p: &Point) -> f64 {
        self.cx
            .eval(id, &|s| self.value_of(s, p))
            .expect("every symbol has a value")
    }

    /// The largest magnitude of any node, sum term or product factor of `id` at `p`.
    fn magnitude(&self, id: Id, p: &Point) -> f64 {
        let nodes = self.cx.topo_order(&[id]);
        let Ok(vals) = self
            .cx
            .compile(&nodes)
            .and_then(|t| t.eval(&|s| self.value_of(s, p)))
        else {
            return f64::INFINITY;
        };
        let at = |c: &Id| nodes.binary_search(c).map_or(f64::NAN, |i| vals[i]);
        let mut big = 0.0f64;
        for (n, v) in nodes.iter().zip(&vals) {
            big = big.max(v.abs());
            match self.cx.node(*n) {
                Node::Add { constant, terms } => {
                    big = big.max(constant.to_f64().abs());
                    for (t, k) in terms.iter() {
                        big = big.max((k.to_f64() * at(t)).abs());
                    }
                }
                Node::Mul { coeff, factors } => {
                    for (b, e) in factors.iter() {
                        big = big.max((coeff.to_f64() * at(b).powi(*e)).abs());
                    }
                }
                _ => {}
            }
        }
        big
    }

    /// Value and largest intermediate of `id` at `p`, when usable.
    fn evaluated(&self, id: Id, p: &Point) -> Option<(f64, f64)> {
        let v = self.eval(id, p);
        let big = self.magnitude(id, p);
        usable(v, big).then_some((v, big))
    }
}

/// Build `e`, rejecting the case on the errors a random tree may legitimately hit.
fn built(env: &mut Env, e: &E) -> Result<Id, TestCaseError> {
    match env.build(e) {
        Ok(id) => Ok(id),
        Err(Error::DivisionByZero { .. } | Error::NegativeSqrt { .. }) => Err(reject(
            "division by zero or square root of a negative number",
        )),
        Err(other) => Err(TestCaseError::fail(format!("building {e} failed: {other}"))),
    }
}

/// Assert that the engine's `id` evaluates at `p` like the tree `want` at `q`.
fn assert_value(
    env: &Env,
    id: Id,
    p: &Point,
    want: &E,
    q: &Point,
    what: &str,
) -> Result<(), TestCaseError> {
    let Some((w, ws)) = reference(want, q) else {
        return Err(reject("reference value not usable"));
    };
    let got = env.eval(id, p);
    let gs = env.magnitude(id, p);
    prop_assume!(gs <= HUGE, "engine intermediates too large");
    prop_assert!(
        got.is_finite() && close(got, w, ws + gs, 1e-9),
        "{what}: tree {want} = {w} at {q:?}, engine {} = {got} at {p:?}",
        env.cx.to_text(id)
    );
    Ok(())
}

/// Tokens for a symbol in generated Rust: `p.<name>`.
fn symbol_tokens(cx: &Context, s: Symbol) -> TokenStream {
    let field = Ident::new(&identifier(cx.name(s)), Span::call_site());
    quote! { p.#field }
}

// ---------------------------------------------------------------------------------
// 1-4: value-preserving operations
// ---------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    /// 1. The canonical form of a tree evaluates like the tree.
    #[test]
    fn canonical_form_preserves_value(e in expr(), p in point()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        assert_value(&env, id, &p, &e, &p, "canonical form")?;
    }

    /// 2. Expansion preserves the value.
    #[test]
    fn expansion_preserves_value(e in expr(), p in point()) {
        prop_assume!(expansion_work(&e) <= 400.0, "expansion too large");
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let ex = match env.cx.expand(id) {
            Ok(ex) => ex,
            // A denominator that expands to zero, e.g. 1/((x+1)^2 - x^2 - 2*x - 1).
            Err(Error::DivisionByZero { .. }) => return Err(reject("denominator expands to 0")),
            Err(other) => return Err(TestCaseError::fail(format!("expand({e}): {other}"))),
        };
        assert_value(&env, ex, &p, &e, &p, "expansion")?;
    }

    /// 3. Substitution `x -> y + 2a` evaluates like the tree at `x = y + 2a`; the
    /// simultaneous swap `x <-> y` like the tree at the swapped point.
    #[test]
    fn substitution_preserves_value(e in expr(), p in point()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let (x, y, a) = (env.id(X), env.id(Y), env.id(A));
        let two_a = env.cx.scale(a, &Rational::from_int(2));
        let to = env.cx.add(y, two_a);
        match env.cx.subs(id, &[(x, to)]) {
            Ok(r) => {
                prop_assert!(!env.cx.depends_on(r, &[env.syms[X]]), "x survived substitution in {}", e);
                let q = with(&p, X, p[Y] + 2.0 * p[A]);
                assert_value(&env, r, &p, &e, &q, "subs x -> y + 2a")?;
            }
            Err(Error::DivisionByZero { .. } | Error::NegativeSqrt { .. }) => {}
            Err(other) => prop_assert!(false, "subs on {}: {}", e, other),
        }
        match env.cx.subs(id, &[(x, y), (y, x)]) {
            Ok(r) => {
                let mut q = p;
                q.swap(X, Y);
                assert_value(&env, r, &p, &e, &q, "subs x <-> y")?;
            }
            Err(other) => prop_assert!(false, "swap on {}: {}", e, other),
        }
    }

    /// 4. `diff` agrees with a central finite difference of the direct evaluation.
    #[test]
    fn derivative_matches_finite_difference(e in expr(), p in point(), i in 0..5usize) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let s = env.syms[i];
        let d = match env.cx.diff(id, s) {
            Ok(d) => d,
            Err(err) => return Err(TestCaseError::fail(format!("d/d{} {e}: {err}", NAMES[i]))),
        };
        if !env.cx.depends_on(id, &[s]) {
            prop_assert!(env.cx.is_zero(d), "derivative of a constant is {}", env.cx.to_text(d));
        }
        let fd = |h: f64| -> Option<f64> {
            let (up, _) = reference(&e, &with(&p, i, p[i] + h))?;
            let (down, _) = reference(&e, &with(&p, i, p[i] - h))?;
            Some((up - down) / (2.0 * h))
        };
        let h = 1e-5 * (1.0 + p[i].abs());
        let (Some(fd1), Some(fd2)) = (fd(h), fd(2.0 * h)) else {
            return Err(reject("not finite near the point"));
        };
        prop_assume!((fd1 - fd2).abs() <= 1e-6 * (1.0 + fd1.abs()), "badly conditioned");
        let Some((dv, _)) = env.evaluated(d, &p) else { return Err(reject("derivative not usable")) };
        prop_assert!(
            (dv - fd1).abs() <= 1e-4 * (1.0 + dv.abs() + fd1.abs()),
            "d/d{} of {} at {:?}: engine {} = {}, finite difference {}",
            NAMES[i], e, p, env.cx.to_text(d), dv, fd1
        );
    }

    /// 4b. The total time derivative (rates given for x and y, the symbol z' for z,
    /// parameters constant) is the directional derivative along [`RATES`].
    #[test]
    fn time_derivative_matches_directional_difference(e in expr(), p in point()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let (sx, sy) = (env.syms[X], env.syms[Y]);
        let one = env.cx.one();
        let two = env.cx.int(2);
        let rates = move |s: Symbol| {
            if s == sx { Some(one) } else if s == sy { Some(two) } else { None }
        };
        let td = env.cx.time_derivative(&[id], &rates);
        let td = match td {
            Ok(v) => v[0],
            Err(err) => return Err(TestCaseError::fail(format!("d/dt {e}: {err}"))),
        };
        let along = |t: f64| -> Option<f64> {
            let mut q = p;
            for (qi, r) in q.iter_mut().zip(RATES) {
                *qi += t * r;
            }
            reference(&e, &q).map(|v| v.0)
        };
        let h = 1e-5;
        let fd = |h: f64| Some((along(h)? - along(-h)?) / (2.0 * h));
        let (Some(fd1), Some(fd2)) = (fd(h), fd(2.0 * h)) else {
            return Err(reject("not finite near the point"));
        };
        prop_assume!((fd1 - fd2).abs() <= 1e-6 * (1.0 + fd1.abs()), "badly conditioned");
        let Some((dv, _)) = env.evaluated(td, &p) else { return Err(reject("derivative not usable")) };
        prop_assert!(
            (dv - fd1).abs() <= 1e-4 * (1.0 + dv.abs() + fd1.abs()),
            "d/dt of {} at {:?}: engine {} = {}, finite difference {}",
            e, p, env.cx.to_text(td), dv, fd1
        );
    }
}

// ---------------------------------------------------------------------------------
// 5: truncation by order
// ---------------------------------------------------------------------------------

/// Truncate, rejecting the case where the function is not analytic at the origin.
fn truncated(env: &mut Env, id: Id, orders: &Orders, e: &E) -> Result<Id, TestCaseError> {
    match env.cx.truncate(id, orders) {
        Ok(t) => Ok(t),
        Err(Error::NotAnalytic { .. } | Error::NegativeSqrt { .. }) => {
            Err(reject("not analytic at 0"))
        }
        // Known mislabel (see `inverse_of_sum_truncated_to_zero_is_not_analytic`): a
        // denominator whose jet truncates to zero reports division by zero.
        Err(Error::DivisionByZero { .. }) => Err(reject("denominator truncates to 0")),
        Err(other) => Err(TestCaseError::fail(format!("truncate {e}: {other}"))),
    }
}

/// Check that the first-order truncation in `x` of the tree `e` (other symbols
/// constant) has an error that shrinks like `eps^2` at `x = eps * x0`.
fn check_second_order_error(env: &mut Env, e: &E, p: &Point) -> Result<(), TestCaseError> {
    let id = built(env, e)?;
    let orders = Orders::new().group("s", 1, &[env.syms[X]]);
    let t = truncated(env, id, &orders, e)?;
    // Structure: a polynomial of degree at most one in x with x-free coefficients.
    let monos = env.cx.coefficients(t, &[env.syms[X]]);
    prop_assert!(
        monos.is_ok(),
        "truncation {} is not polynomial in x",
        env.cx.to_text(t)
    );
    for (m, c) in monos.unwrap_or_default() {
        prop_assert!(m[0] <= 1, "x^{} kept in {}", m[0], env.cx.to_text(t));
        prop_assert!(!env.cx.depends_on(c, &[env.syms[X]]));
    }
    let x0 = p[X];
    let f = |eps: f64| reference(e, &with(p, X, eps * x0));
    let unusable = || reject("not usable near 0");
    let (f0, mut scale) = f(0.0).ok_or_else(unusable)?;
    // Taylor data of f alone (never of the truncation), from central differences at
    // x = ±eps*x0: slope g and curvature d at three scales.
    let mut probe = |eps: f64| -> Option<(f64, f64)> {
        let (up, s1) = f(eps)?;
        let (down, s2) = f(-eps)?;
        scale = scale.max(s1).max(s2);
        let u = eps * x0;
        Some(((up - down) / (2.0 * u), (up - 2.0 * f0 + down) / (u * u)))
    };
    let mut probes = Vec::new();
    for eps in [1e-2, 1e-3, 1e-4] {
        probes.push(probe(eps).ok_or_else(unusable)?);
    }
    let [(g2, d2), (g3, d3), (g4, d4)] = [probes[0], probes[1], probes[2]];
    let (u2, u3, u4) = (1e-2 * x0, 1e-3 * x0, 1e-4 * x0);
    // Rounding in the slope and curvature at the smallest scale.
    let g_noise = 1e-14 * (1.0 + scale) / u4.abs();
    let d_noise = 1e-14 * (1.0 + scale) / (u4 * u4);
    // Conditioning: f looks analytic at these scales. Slope and curvature are nearly
    // equal at all three, and their changes shrink like eps^2 (a kink such as |x| or
    // a nearby pole makes them shrink like eps, or not at all).
    prop_assume!(
        (g2 - g3).abs() <= 1e-2 * (1.0 + g3.abs()),
        "slope varies near 0"
    );
    prop_assume!(
        (g3 - g4).abs() <= 0.05 * (g2 - g3).abs() + g_noise,
        "slope not smooth at 0"
    );
    prop_assume!(
        (d2 - d3).abs() <= 0.2 * d2.abs().max(d3.abs()) + d_noise,
        "curvature varies near 0"
    );
    prop_assume!(
        (d3 - d4).abs() <= 0.05 * (d2 - d3).abs() + d_noise,
        "curvature not smooth at 0"
    );
    // The Taylor remainder f - f(0) - f'(0) u = q2 u^2 + q3 u^3 + q4 u^4 + ...
    let q2 = d3 / 2.0;
    let q3 = (g2 - g3) / (u2 * u2 - u3 * u3);
    let q4 = (d2 - d3) / (2.0 * (u2 * u2 - u3 * u3));
    let noise = 1e-12 * (1.0 + scale);
    let (eps_big, eps_small) = (1e-3, 1e-4);
    for eps in [eps_big, eps_small] {
        // Skip where the terms of the remainder nearly cancel (the error would then
        // not scale like eps^2 even for a correct truncation).
        let u: f64 = eps * x0;
        let terms = [q2 * u * u, q3 * u.powi(3), q4 * u.powi(4)];
        let size: f64 = terms.iter().map(|t| t.abs()).sum();
        let sum: f64 = terms.iter().sum();
        prop_assume!(
            size <= noise || sum.abs() >= 0.5 * size,
            "remainder terms cancel"
        );
    }
    // T(0) = f(0), and T's slope (T is affine in x) is f'(0), Richardson-extrapolated
    // from the two smallest scales.
    let (Some((t0, ts0)), Some((t1, ts1))) = (
        env.evaluated(t, &with(p, X, 0.0)),
        env.evaluated(t, &with(p, X, 1.0)),
    ) else {
        return Err(unusable());
    };
    let slope = (u3 * u3 * g4 - u4 * u4 * g3) / (u3 * u3 - u4 * u4);
    prop_assert!(
        close(t0, f0, scale + ts0, 1e-9),
        "{}: truncation {} at x = 0 is {}, f(0) = {}",
        e,
        env.cx.to_text(t),
        t0,
        f0
    );
    prop_assert!(
        (t1 - t0 - slope).abs()
            <= 1e-6 * (1.0 + slope.abs()) + 10.0 * g_noise + 1e-12 * (ts0 + ts1),
        "{}: truncation {} has slope {} in x, f'(0) = {}",
        e,
        env.cx.to_text(t),
        t1 - t0,
        slope
    );
    // The error at x = eps*x0 shrinks like eps^2: ten times smaller eps, a hundred
    // times smaller error (or both at the rounding level, which includes the
    // difference already allowed at x = 0).
    let err = |eps: f64| -> Option<f64> {
        let q = with(p, X, eps * x0);
        let (fv, _) = reference(e, &q)?;
        let (tv, _) = env.evaluated(t, &q)?;
        Some((fv - tv).abs())
    };
    let (big, small) = (
        err(eps_big).ok_or_else(unusable)?,
        err(eps_small).ok_or_else(unusable)?,
    );
    let noise = noise + 2.0 * (t0 - f0).abs();
    prop_assert!(
        small <= 2.0 * big / 100.0 + noise,
        "truncation {} of {} at {:?}: error {} at eps={}, {} at eps={}",
        env.cx.to_text(t),
        e,
        p,
        big,
        eps_big,
        small,
        eps_small
    );
    Ok(())
}

/// Truncations at orders 1 and 2 in `x` agree: one succeeds when the other does, and
/// the order-2 result truncated again to order 1 evaluates like the order-1 result.
fn check_orders_agree(env: &mut Env, e: &E, p: &Point) -> Result<(), TestCaseError> {
    let id = built(env, e)?;
    let sx = env.syms[X];
    let first = env.cx.truncate(id, &Orders::new().group("s", 1, &[sx]));
    let second = env.cx.truncate(id, &Orders::new().group("s", 2, &[sx]));
    let (t1, t2) = match (first, second) {
        (Ok(t1), Ok(t2)) => (t1, t2),
        (Err(_), Err(_)) => return Err(reject("not analytic")),
        (one, two) => {
            let show = |r: kane_core::Result<Id>| r.map(|t| env.cx.to_text(t));
            let (one, two) = (show(one), show(two));
            return Err(TestCaseError::fail(format!(
                "{e}: order 1 gives {one:?}, order 2 gives {two:?}"
            )));
        }
    };
    let again = env.cx.truncate(t2, &Orders::new().group("s", 1, &[sx]));
    let again =
        again.map_err(|err| TestCaseError::fail(format!("re-truncating a polynomial: {err}")))?;
    let (Some((v1, s1)), Some((v2, s2))) = (env.evaluated(t1, p), env.evaluated(again, p)) else {
        return Err(reject("not usable"));
    };
    prop_assert!(
        close(v1, v2, s1 + s2, 1e-9),
        "{}: order 1 gives {} = {}, order 2 then 1 gives {} = {}",
        e,
        env.cx.to_text(t1),
        v1,
        env.cx.to_text(again),
        v2
    );
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// 5a. First order in x (other symbols constant): the error is O(eps^2).
    #[test]
    fn truncation_error_is_second_order(e in expr(), p in point()) {
        let mut env = Env::new();
        check_second_order_error(&mut env, &e, &p)?;
    }

    /// 5c. Orders 1 and 2 agree (trees with analytic square roots only: see
    /// `sqrt_of_square_truncation_is_not_analytic`).
    #[test]
    fn truncation_orders_agree(e in safe_expr(), p in point()) {
        let mut env = Env::new();
        check_orders_agree(&mut env, &e, &p)?;
    }

    /// 5b. Two groups, x (order 1) and a (order 1): the result is
    /// `f + f_x x + f_a a + f_xa x a` at `x = a = 0`, with the Taylor coefficients
    /// computed by `diff` and `subs` instead of the jet algebra.
    #[test]
    fn two_group_truncation_matches_taylor(e in expr(), p in point()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let (sx, sa) = (env.syms[X], env.syms[A]);
        let orders = Orders::new().group("s", 1, &[sx]).group("p", 1, &[sa]);
        let t = truncated(&mut env, id, &orders, &e)?;
        let monos = env.cx.coefficients(t, &[sx, sa]);
        prop_assert!(monos.is_ok(), "truncation {} is not polynomial", env.cx.to_text(t));
        for (m, _) in monos.unwrap_or_default() {
            prop_assert!(m[0] <= 1 && m[1] <= 1, "x^{}*a^{} kept in {}", m[0], m[1], env.cx.to_text(t));
        }
        let fx = env.cx.diff(id, sx).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let fa = env.cx.diff(id, sa).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let fxa = env.cx.diff(fx, sa).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let zero = env.cx.zero();
        let at0 = [(env.id(X), zero), (env.id(A), zero)];
        let Ok(parts) = env.cx.subs_all(&[id, fx, fa, fxa], &at0) else {
            return Err(reject("a Taylor coefficient divides by zero at 0"));
        };
        let mut taylor = 0.0;
        let mut scale = 0.0f64;
        for (&c, monomial) in parts.iter().zip([1.0, p[X], p[A], p[X] * p[A]]) {
            let Some((v, s)) = env.evaluated(c, &p) else { return Err(reject("coefficient not usable")) };
            taylor += v * monomial;
            scale = scale.max(s);
        }
        let Some((tv, ts)) = env.evaluated(t, &p) else { return Err(reject("truncation not usable")) };
        prop_assert!(
            close(tv, taylor, scale + ts, 1e-9),
            "{}: truncation {} = {} at {:?}, Taylor polynomial {}",
            e, env.cx.to_text(t), tv, p, taylor
        );
    }
}

// ---------------------------------------------------------------------------------
// 6: canonical order does not depend on build order or context history
// ---------------------------------------------------------------------------------

fn list_and_permutation() -> impl Strategy<Value = (Vec<E>, Vec<usize>)> {
    vec(expr(), 1..7).prop_flat_map(|v| {
        let n = v.len();
        (Just(v), Just((0..n).collect::<Vec<_>>()).prop_shuffle())
    })
}

proptest! {
    #![proptest_config(config())]

    /// 6a. Sums and products of a list are the same id in any order; a tree with the
    /// operands of every `+` and `*` swapped is the same id.
    #[test]
    fn operand_order_gives_same_id((items, perm) in list_and_permutation()) {
        let mut env = Env::new();
        let mut ids = Vec::new();
        for e in &items {
            if let Ok(id) = env.build(e) {
                let m = env.build(&mirror(e));
                prop_assert_eq!(m, Ok(id), "mirror of {} differs", e);
                ids.push(id);
            }
        }
        let reversed: Vec<Id> = ids.iter().rev().copied().collect();
        let shuffled: Vec<Id> = perm.iter().filter(|&&i| i < ids.len()).map(|&i| ids[i]).collect();
        let sum = env.cx.sum(ids.clone());
        prop_assert_eq!(env.cx.sum(reversed.clone()), sum);
        prop_assert_eq!(env.cx.sum(shuffled.clone()), sum);
        let product = env.cx.product(ids.clone());
        prop_assert_eq!(env.cx.product(reversed), product);
        prop_assert_eq!(env.cx.product(shuffled), product);
    }

    /// 6b. The same tree built in a fresh context and (mirrored) in one that declared
    /// the symbols in reverse order and built unrelated expressions first prints the
    /// same text and LaTeX; so do its derivative and its expansion.
    #[test]
    fn text_does_not_depend_on_context_history(e in expr(), junk in vec(expr(), 0..4)) {
        let mut first = Env::new();
        let mut second = Env::declared_in(&[B, A, Z, Y, X]);
        for j in &junk {
            if let Ok(id) = second.build(j) {
                let _ = second.cx.diff(id, second.syms[Z]);
                let two = second.cx.int(2);
                let _ = second.cx.pow(id, 2).map(|sq| second.cx.add(sq, two));
            }
        }
        let one = first.build(&e);
        let other = second.build(&mirror(&e));
        prop_assert_eq!(one.is_ok(), other.is_ok(), "{} builds in one context only", e);
        let (Ok(i1), Ok(i2)) = (one, other) else { return Err(reject("does not build")) };
        prop_assert_eq!(first.cx.to_text(i1), second.cx.to_text(i2));
        prop_assert_eq!(first.cx.to_latex(i1), second.cx.to_latex(i2));
        let d1 = first.cx.diff(i1, first.syms[X]);
        let d2 = second.cx.diff(i2, second.syms[X]);
        if let (Ok(d1), Ok(d2)) = (d1, d2) {
            prop_assert_eq!(first.cx.to_text(d1), second.cx.to_text(d2), "d/dx {}", e);
        }
        if expansion_work(&e) <= 400.0
            && let (Ok(x1), Ok(x2)) = (first.cx.expand(i1), second.cx.expand(i2))
        {
            prop_assert_eq!(first.cx.to_text(x1), second.cx.to_text(x2), "expand {}", e);
        }
    }
}

/// `-x - x^2 - ... - x^33`: a sum longer than `SUM_SPLICE_LIMIT` with a leading minus.
fn long_negative_sum(cx: &mut Context, x: Id) -> Id {
    let terms: Vec<Id> = (1..=SUM_SPLICE_LIMIT as i32 + 1)
        .map(|k| {
            let p = cx.pow(x, k).expect("power of a symbol");
            cx.neg(p)
        })
        .collect();
    cx.sum(terms)
}

/// Regression: `sin(s)` for such a sum used to recurse until the stack overflowed
/// (`neg(s)` was the unspliced `-1 * s`, whose negation is `s` again), aborting the
/// process. Same for `cos` and `tan`, and for `expand` producing such an argument.
#[test]
fn trig_of_long_sum_with_leading_minus() {
    let mut cx = Context::new();
    let x = cx.parameter("x").expect("fresh name");
    let s = long_negative_sum(&mut cx, x);
    let sin = cx.sin(s);
    let cos = cx.cos(s);
    let tan = cx.tan(s);
    let minus_s = cx.neg(s);
    assert_eq!(cx.sin(minus_s), cx.neg(sin));
    assert_eq!(cx.cos(minus_s), cos);
    assert_eq!(cx.tan(minus_s), cx.neg(tan));
}

proptest! {
    #![proptest_config(config())]

    /// 6c. sin, cos and tan of random expansions (of cubes, which are often longer than
    /// [`SUM_SPLICE_LIMIT`] terms) and of their negations obey the odd/even symmetry.
    #[test]
    fn trig_of_expansions_does_not_overflow(e in expr().prop_map(|e| Pow(bx(e), 3))) {
        prop_assume!(expansion_work(&e) <= 400.0, "expansion too large");
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let Ok(ex) = env.cx.expand(id) else { return Err(reject("expand failed")) };
        let minus = env.cx.neg(ex);
        let (s, c, t) = (env.cx.sin(ex), env.cx.cos(ex), env.cx.tan(ex));
        let (ms, mc, mt) = (env.cx.sin(minus), env.cx.cos(minus), env.cx.tan(minus));
        prop_assert_eq!(ms, env.cx.neg(s));
        prop_assert_eq!(mc, c);
        prop_assert_eq!(mt, env.cx.neg(t));
    }
}

// ---------------------------------------------------------------------------------
// 7: totality (no panics) and the value of every polynomial view
// ---------------------------------------------------------------------------------

/// Run every operation on `id`; each may fail but must not panic.
fn exercise_everything(env: &mut Env, e: &E, id: Id, other: Id, pick: usize) {
    let [sx, sy, sz, sa, sb] = env.syms;
    let cx = &mut env.cx;
    let _ = (cx.to_text(id), cx.to_text_short(id), cx.to_latex(id));
    let _ = cx.to_text_linear(&[(id, other), (other, id)], id);
    let _ = cx.to_latex_linear(&[(id, other)], other);
    if expansion_work(e) <= 400.0 {
        let _ = cx.expand(id);
    }
    let derivs: Vec<Id> = [sx, sy, sz, sa, sb]
        .iter()
        .filter_map(|&s| cx.diff(id, s).ok())
        .collect();
    let _ = cx.time_derivative(&[id, other], &|_| None);
    let (x, y) = (cx.sym(sx), cx.sym(sy));
    let _ = cx.subs(id, &[(x, other)]);
    let nodes = cx.topo_order(&[id]);
    let target = nodes[pick % nodes.len()];
    let _ = cx.subs(id, &[(target, other), (y, x)]);
    for orders in [
        Orders::new().group("s", 1, &[sx]),
        Orders::new().group("s", 0, &[sx, sy]),
        Orders::new().group("s", 2, &[sx, sy]).group("p", 1, &[sa]),
        Orders::new()
            .group("s", 1, &[sx, sy, sz])
            .group("p", 1, &[sa, sb]),
    ] {
        let _ = cx.truncate(id, &orders);
    }
    let bad = [
        Orders::new().group("empty", 1, &[]),
        Orders::new().group("s", 1, &[sx]).group("t", 1, &[sx]),
    ];
    for orders in bad {
        assert!(matches!(
            cx.truncate(id, &orders),
            Err(Error::BadTruncation { .. })
        ));
    }
    assert!(matches!(
        Orders::new().group_named(cx, "s", 1, &["x", "nope"]),
        Err(Error::UnknownSymbol { .. })
    ));
    let _ = cx.coefficients(id, &[sx]);
    let _ = cx.coefficients(id, &[sx, sa, sy]);
    let _ = cx.coefficient(id, sx, 1);
    let _ = cx.collect(id, &[sx, sy]);
    let _ = cx.linear_coefficients(id, &[sx, sy]);
    let _ = cx.solve_affine(&[id, other], &[sx, sy]);
    let mut outputs = vec![id, other];
    outputs.extend(derivs);
    let code = cx.to_rust(&outputs, &|s| symbol_tokens(cx, s));
    if let Ok(code) = code {
        assert_eq!(code.outputs.len(), outputs.len());
        for out in &code.outputs {
            assert!(!out.is_empty());
        }
    }
    let unbound = cx.eval(id, &|_| None);
    if cx.free_symbols(&[id]).is_empty() {
        assert!(unbound.is_ok());
    } else {
        assert!(matches!(unbound, Err(Error::UnboundSymbol { .. })));
    }
}

/// Exponents beyond `i32` are errors, or (in `product`, which cannot fail) an
/// unflattened product of the right value; never panics.
#[test]
fn exponent_overflow_is_an_error_not_a_panic() {
    let mut env = Env::new();
    let (x, sx) = (env.id(X), env.syms[X]);
    let big = env.cx.pow(x, 1 << 16).expect("fits in i32");
    assert!(matches!(
        env.cx.pow(big, 1 << 16),
        Err(Error::ExponentOverflow { .. })
    ));
    let min = env.cx.pow(x, i32::MIN).expect("fits in i32");
    assert!(matches!(
        env.cx.recip(min),
        Err(Error::ExponentOverflow { .. })
    ));
    let half = env.cx.pow(x, 1 << 30).expect("fits in i32");
    let product = env.cx.product([half, half, x]);
    let p = [1.0, 0.5, 0.5, 0.5, 0.5];
    assert_eq!(env.eval(product, &p), 1.0);
    let other = env.id(Y);
    exercise_everything(&mut env, &Mul(bx(Sym(X)), bx(Sym(Y))), product, other, 3);
    let _ = env.cx.diff(product, sx);
}

/// Solve `A X = B` for a random square `A`; when solved, check `A X = B` at `p`.
fn check_solve(
    env: &mut Env,
    n: usize,
    entries: &[E],
    rhs: &[E],
    p: &Point,
) -> Result<(), TestCaseError> {
    let mut build = |e: &E| env.build(e).unwrap_or(env.cx.one());
    let a: Vec<Vec<Id>> = (0..n)
        .map(|i| (0..n).map(|j| build(&entries[i * n + j])).collect())
        .collect();
    let b: Vec<Vec<Id>> = (0..n)
        .map(|i| vec![build(&rhs[i]), build(&rhs[n + i])])
        .collect();
    // A row that is twice another makes the system singular.
    let mut dependent = a.clone();
    dependent[n - 1] = a[0]
        .iter()
        .map(|&v| env.cx.scale(v, &Rational::from_int(2)))
        .collect();
    let singular = env.cx.solve_linear(&dependent, &b, None);
    prop_assert!(
        matches!(singular, Err(Error::SingularSystem { .. })),
        "dependent rows were not reported singular: {:?}",
        singular.map(|_| ())
    );
    let short = env.cx.solve_linear(&a[1..], &b, None);
    prop_assert!(
        matches!(short, Err(Error::ShapeMismatch { .. })),
        "a non-square system was accepted"
    );
    let Ok(x) = env.cx.solve_linear(&a, &b, None) else {
        return Ok(());
    };
    let val = |env: &Env, id: Id| env.evaluated(id, p).map(|v| v.0);
    for col in 0..2 {
        for i in 0..n {
            let mut residual = -val(env, b[i][col]).ok_or_else(|| reject("rhs not usable"))?;
            let mut size = residual.abs();
            for j in 0..n {
                let aij = val(env, a[i][j]).ok_or_else(|| reject("entry not usable"))?;
                let xj = val(env, x[j][col]).ok_or_else(|| reject("solution not usable"))?;
                prop_assume!(xj.abs() < 1e6, "nearly singular at this point");
                residual += aij * xj;
                size += (aij * xj).abs();
            }
            prop_assert!(
                residual.abs() <= 1e-7 * (1.0 + size),
                "row {} residual {}",
                i,
                residual
            );
        }
    }
    Ok(())
}

fn square_system() -> impl Strategy<Value = (usize, Vec<E>, Vec<E>)> {
    (2usize..=3).prop_flat_map(|n| (Just(n), vec(expr(), n * n), vec(expr(), 2 * n)))
}

proptest! {
    #![proptest_config(config())]

    /// 7a. Every operation on random trees returns Ok or Err, never panics.
    #[test]
    fn every_operation_is_total(e in expr(), o in small_expr(), pick in any::<usize>()) {
        let mut env = Env::new();
        let Ok(id) = env.build(&e) else { return Ok(()) };
        let other = env.build(&o).unwrap_or(env.cx.zero());
        exercise_everything(&mut env, &e, id, other, pick);
    }

    /// 7b. Linear solving of random 2x2 and 3x3 systems never panics, reports
    /// dependent rows as singular, and its solutions satisfy the system.
    #[test]
    fn linear_solve_is_total_and_correct((n, entries, rhs) in square_system(), p in point()) {
        let mut env = Env::new();
        check_solve(&mut env, n, &entries, &rhs, &p)?;
    }

    /// 7c. Coefficients, collection and linear coefficients reassemble to the same
    /// value; trees polynomial in x as written always have coefficients in x.
    #[test]
    fn polynomial_views_preserve_value(e in expr(), p in point()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let [sx, sy, ..] = env.syms;
        let Some((want, ws)) = env.evaluated(id, &p) else { return Err(reject("not usable")) };
        let coefficients = env.cx.coefficients(id, &[sx]);
        if polynomial_in(&e, X) {
            prop_assert!(coefficients.is_ok(), "{} is polynomial in x: {:?}", e, coefficients);
        }
        if let Ok(monos) = coefficients {
            let mut total = 0.0;
            let mut scale = ws;
            for (m, c) in monos {
                prop_assert!(!env.cx.depends_on(c, &[sx]), "coefficient {} has x", env.cx.to_text(c));
                let Some((v, s)) = env.evaluated(c, &p) else { return Err(reject("coefficient not usable")) };
                total += v * p[X].powi(m[0] as i32);
                scale = scale.max(s * p[X].abs().powi(m[0] as i32));
            }
            prop_assert!(close(total, want, scale, 1e-9), "coefficients of {}: {} vs {}", e, total, want);
        }
        match env.cx.collect(id, &[sx, sy]) {
            Ok(c) => assert_value(&env, c, &p, &e, &p, "collect in x, y")?,
            // Known mislabel (see `coefficients_of_sqrt_report_not_polynomial`):
            // sqrt(y - 1) in y reports the square root of -1.
            Err(Error::NotPolynomial { .. } | Error::NegativeSqrt { .. }) => {}
            Err(other) => prop_assert!(false, "collect {}: {}", e, other),
        }
        match env.cx.linear_coefficients(id, &[sx, sy]) {
            Ok((coeffs, rest)) => {
                let mut total = 0.0;
                let mut scale = ws;
                for (&c, v) in coeffs.iter().chain([&rest]).zip([p[X], p[Y], 1.0]) {
                    prop_assert!(!env.cx.depends_on(c, &[sx, sy]));
                    let Some((cv, s)) = env.evaluated(c, &p) else { return Err(reject("not usable")) };
                    total += cv * v;
                    scale = scale.max(s);
                }
                prop_assert!(close(total, want, scale, 1e-9), "linear parts of {}: {} vs {}", e, total, want);
            }
            Err(Error::NotLinear { .. } | Error::NegativeSqrt { .. }) => {}
            Err(other) => prop_assert!(false, "linear_coefficients {}: {}", e, other),
        }
    }
}

// ---------------------------------------------------------------------------------
// 8: exact rational arithmetic
// ---------------------------------------------------------------------------------

/// `r^k` by `k` plain multiplications (not the engine's square-and-multiply).
fn repeated_product(r: &Rational, k: u32) -> Rational {
    (0..k).fold(Rational::one(), |acc, _| acc.mul(r))
}

#[test]
fn huge_rational_powers_round_trip_exactly() {
    let mut cx = Context::new();
    let r = cx.rational(7, 3).expect("nonzero denominator");
    let up = cx.pow(r, 60).expect("power of a nonzero number");
    let down = cx.pow(r, -60).expect("power of a nonzero number");
    assert_eq!(cx.mul(up, down), cx.one());
    let seven_thirds = Rational::new(7, 3).expect("nonzero denominator");
    assert_eq!(cx.as_number(up), Some(&repeated_product(&seven_thirds, 60)));
    assert_eq!(
        cx.as_number(up).map(|v| v.numer().to_string()),
        Some("508021860739623365322188197652216501772434524836001".to_string())
    );
    let v = cx.as_number(up).map(Rational::to_f64).unwrap_or(f64::NAN);
    assert!((v / (7.0f64 / 3.0).powi(60) - 1.0).abs() < 1e-12);
    // The same through a symbol: (7/3 x)^60 * (7/3 x)^-60 = 1.
    let x = cx.parameter("x").expect("fresh name");
    let rx = cx.mul(r, x);
    let up = cx.pow(rx, 60).expect("nonzero base");
    let down = cx.pow(rx, -60).expect("nonzero base");
    assert_eq!(cx.product([up, down]), cx.one());
}

proptest! {
    #![proptest_config(config())]

    /// 8. Powers of random rationals are exact: `r^k r^-k = 1`, `r^k r^m = r^(k+m)`,
    /// and `r^k` equals `k` plain multiplications.
    #[test]
    fn rational_powers_are_exact(n in -40i64..=40, d in 1i64..=40, k in 0i32..=150, m in -150i32..=150) {
        prop_assume!(n != 0);
        let mut cx = Context::new();
        let r = cx.rational(n, d).expect("nonzero denominator");
        let rk = cx.pow(r, k).expect("nonzero base");
        let rmk = cx.pow(r, -k).expect("nonzero base");
        prop_assert_eq!(cx.mul(rk, rmk), cx.one());
        let rm = cx.pow(r, m).expect("nonzero base");
        let sum = cx.pow(r, k + m).expect("nonzero base");
        prop_assert_eq!(cx.mul(rk, rm), sum);
        let exact = Rational::new(n, d).expect("nonzero denominator");
        prop_assert_eq!(cx.as_number(rk), Some(&repeated_product(&exact, k as u32)));
        let x = cx.parameter("x").expect("fresh name");
        let rx = cx.mul(r, x);
        let up = cx.pow(rx, k).expect("nonzero base");
        let down = cx.pow(rx, -k).expect("nonzero base");
        prop_assert_eq!(cx.mul(up, down), cx.one());
    }
}

// ---------------------------------------------------------------------------------
// Regressions: bugs found by this suite (fixed)
// ---------------------------------------------------------------------------------

/// `sqrt(x^2)` is `|x|`, of first order and not analytic at 0. With `x` of order 2 the
/// engine says so (NotAnalytic); with `x` of order 1 the argument's jet truncates to
/// zero first and the engine silently returns 0, off by `|x|`, a first-order term.
#[test]
fn sqrt_of_square_truncation_is_not_analytic() {
    let mut cx = Context::new();
    let x = cx.symbol("x", Role::Coordinate).expect("fresh name");
    let xi = cx.sym(x);
    let x2 = cx.pow(xi, 2).expect("power of a symbol");
    let s = cx.sqrt(x2).expect("sqrt of a symbol power");
    let second = cx.truncate(s, &Orders::new().group("s", 2, &[x]));
    assert!(matches!(second, Err(Error::NotAnalytic { .. })));
    let first = cx.truncate(s, &Orders::new().group("s", 1, &[x]));
    assert!(
        matches!(first, Err(Error::NotAnalytic { .. })),
        "got {:?}",
        first.map(|t| cx.to_text(t))
    );
}

/// `1 / (x^2 + x^3)` with `x` of order 1: the denominator's jet truncates to zero and
/// the engine reports `DivisionByZero { expr: "0" }` ("identically zero", which the
/// denominator is not); with `x` of order 2 it reports NotAnalytic.
#[test]
fn inverse_of_sum_truncated_to_zero_is_not_analytic() {
    let mut cx = Context::new();
    let x = cx.symbol("x", Role::Coordinate).expect("fresh name");
    let xi = cx.sym(x);
    let x2 = cx.pow(xi, 2).expect("power of a symbol");
    let x3 = cx.pow(xi, 3).expect("power of a symbol");
    let d = cx.add(x2, x3);
    let f = cx.recip(d).expect("nonzero denominator");
    let second = cx.truncate(f, &Orders::new().group("s", 2, &[x]));
    assert!(matches!(second, Err(Error::NotAnalytic { .. })));
    let first = cx.truncate(f, &Orders::new().group("s", 1, &[x]));
    assert!(
        matches!(first, Err(Error::NotAnalytic { .. })),
        "got {first:?}"
    );
}

/// Trees, and trees with `x` only through `x^2` (arguments whose first-order jet
/// vanishes), with arbitrary square roots.
fn kinky_expr() -> BoxedStrategy<E> {
    prop_oneof![expr(), expr().prop_map(|e| square_x(&e))].boxed()
}

/// `e` with every `x` replaced by `x^2`.
fn square_x(e: &E) -> E {
    match e {
        Sym(X) => Pow(bx(Sym(X)), 2),
        _ => map_children(e, &square_x),
    }
}

proptest! {
    #![proptest_config(bug_hunt())]

    /// When the first-order truncation in x succeeds, its error is o(eps) at
    /// `x = eps * x0` (a kink such as `|x| = sqrt(x^2)` would make it O(eps)). Tiny
    /// scales keep nearby poles out of the way; no conditioning on the tree, so that
    /// non-analytic trees are not skipped. Regression: `sqrt(x^2)` was once truncated to 0.
    #[test]
    fn first_order_truncation_is_accurate_with_any_sqrt(e in kinky_expr(), p in point()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let orders = Orders::new().group("s", 1, &[env.syms[X]]);
        let t = truncated(&mut env, id, &orders, &e)?;
        let err = |eps: f64| -> Option<(f64, f64)> {
            let q = with(&p, X, eps * p[X]);
            let (fv, fs) = reference(&e, &q)?;
            let (tv, ts) = env.evaluated(t, &q)?;
            Some(((fv - tv).abs(), fs.max(ts)))
        };
        let (Some((e0, s0)), Some((e5, s5)), Some((e6, s6)), Some((e7, s7))) =
            (err(0.0), err(1e-5), err(1e-6), err(1e-7))
        else {
            return Err(reject("not usable near 0"));
        };
        let noise = 1e-13 * (1.0 + s0.max(s5).max(s6).max(s7)) + 2.0 * e0;
        // o(eps) must show between some pair of scales: near a pole (tan close to pi/2)
        // the quadratic regime only starts at smaller eps, while a kink like |x| stays
        // O(eps) at every scale.
        prop_assert!(
            e6 <= 0.05 * e5 + noise || e7 <= 0.05 * e6 + noise,
            "truncation {} of {} at {:?}: error {} at eps=1e-5, {} at 1e-6, {} at 1e-7 (not o(eps))",
            env.cx.to_text(t), e, p, e5, e6, e7
        );
    }

    /// Truncation at orders 1 and 2 in x has the same outcome kind: both succeed, or both
    /// fail for the same reason (whether an expansion exists depends on the expansion
    /// point, not on the order). Regression: `1/(x^2 + x^3)` once gave DivisionByZero at
    /// order 1 and NotAnalytic at order 2.
    #[test]
    fn truncation_error_kind_does_not_depend_on_order(e in kinky_expr()) {
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let sx = env.syms[X];
        let first = env.cx.truncate(id, &Orders::new().group("s", 1, &[sx]));
        let second = env.cx.truncate(id, &Orders::new().group("s", 2, &[sx]));
        match (first, second) {
            (Ok(_), Ok(_)) => {}
            (Err(e1), Err(e2)) => prop_assert_eq!(
                std::mem::discriminant(&e1),
                std::mem::discriminant(&e2),
                "{}: order 1 says {}, order 2 says {}", e, e1, e2
            ),
            (a, b) => prop_assert!(
                false,
                "{}: order 1 gives {:?}, order 2 gives {:?}",
                e, a.map(|t| env.cx.to_text(t)), b.map(|t| env.cx.to_text(t))
            ),
        }
    }

    /// Expanding an expansion changes nothing. Regression: `expand` once left
    /// `sqrt(s) * sqrt(s)` with another factor: the product is `s * other` with the
    /// sum `s` left unexpanded (see `expansion_of_sqrt_product_is_flat`).
    #[test]
    fn expansion_is_idempotent(e in expr()) {
        prop_assume!(expansion_work(&e) <= 400.0, "expansion too large");
        let mut env = Env::new();
        let id = built(&mut env, &e)?;
        let Ok(ex) = env.cx.expand(id) else { return Err(reject("expand failed")) };
        let again = env.cx.expand(ex).map_err(|err| TestCaseError::fail(err.to_string()))?;
        prop_assert!(
            again == ex,
            "expand of {} is {}, expanding again gives {}",
            e, env.cx.to_text(ex), env.cx.to_text(again)
        );
    }
}

/// `sqrt(y - 1)` is not a polynomial in `y`, but coefficient extraction first takes
/// the square root of the constant part `-1` and reports `NegativeSqrt { expr: "-1" }`
/// (the expression is real for `y > 1`). Same for `collect`, `linear_coefficients`.
#[test]
fn coefficients_of_sqrt_report_not_polynomial() {
    let mut env = Env::new();
    let e = Sqrt(bx(Sub(bx(Sym(Y)), bx(Num(1, 1)))));
    let id = env.build(&e).expect("builds");
    let sy = env.syms[Y];
    let got = env.cx.coefficients(id, &[sy]);
    assert!(
        matches!(got, Err(Error::NotPolynomial { .. })),
        "got {got:?}"
    );
    let got = env.cx.linear_coefficients(id, &[sy]);
    assert!(matches!(got, Err(Error::NotLinear { .. })), "got {got:?}");
}

/// `expand((x + z*sqrt(y + 1))^2)` should be `x^2 + 2*sqrt(1 + y)*x*z + z^2 + y*z^2`;
/// the engine leaves `(1 + y)*z^2`, and a second `expand` changes the result.
#[test]
fn expansion_of_sqrt_product_is_flat() {
    let mut env = Env::new();
    let e = Pow(
        bx(Add(
            bx(Sym(X)),
            bx(Mul(
                bx(Sym(Z)),
                bx(Sqrt(bx(Add(bx(Sym(Y)), bx(Num(1, 1)))))),
            )),
        )),
        2,
    );
    let id = env.build(&e).expect("builds");
    let once = env.cx.expand(id).expect("expands");
    let twice = env.cx.expand(once).expect("expands");
    assert_eq!(env.cx.to_text(once), env.cx.to_text(twice));
}
