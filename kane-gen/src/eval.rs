//! Evaluating the model's expressions (Rust expression syntax) into kane-core scalars
//! and vectors. Errors are spanned on the offending token and say what to write.
//!
//! Evaluation never recurses on the length of a chain of binary operators (a `let`
//! of thousands of terms): the left spine of a chain is walked in a loop. Nesting
//! (parentheses, calls, unary minus) is bounded before parsing (see
//! [`crate::parse::guard`]), so recursion depth is bounded too.

use crate::diag::{Failure, Lowering, close, closest, core, err, hint, text};
use crate::kinds::VectorFn;
use crate::scope::{Binding, Scope, Value, ident};
use kane_core::mechanics::{Axis, Vector};
use kane_core::{Id, Rational};
use quote::ToTokens;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, UnOp};

/// The largest `|n|` of `pow(x, n)`: higher powers are refused (they are never needed
/// in a model and would make exact numbers of millions of digits).
pub const MAX_EXPONENT: i32 = 100;

/// The most significant digits a number literal may have.
pub const MAX_DIGITS: usize = 40;

/// The error for a `pow` exponent that is not an integer literal.
const EXPONENT: &str = "the exponent of `pow` must be an integer literal, e.g. `pow(x, 2)` (a square root is `sqrt(x)`)";

/// The first `^` in an expression, as an error suggesting `pow(base, exponent)`.
/// Iterative: an expression of any length is searched without recursion.
pub fn caret(e: &Expr) -> Option<Failure> {
    /// The operand next to the operator: the rightmost atom of the left side, the
    /// leftmost of the right side (`m*l ^ 2/12` means `pow(l, 2)`).
    fn edge(mut e: &Expr, right: bool) -> &Expr {
        loop {
            match e {
                Expr::Binary(b) => e = if right { &b.right } else { &b.left },
                Expr::Unary(u) if !right => e = &u.expr,
                _ => return e,
            }
        }
    }
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Binary(b) => {
                if let BinOp::BitXor(_) = b.op {
                    let base = text(edge(&b.left, true));
                    let exp = text(edge(&b.right, false));
                    return Some(err(
                        b.op,
                        format!(
                            "`^` is not a power (in Rust it is exclusive or, and binds looser \
                             than `*` and `+`): write `pow({base}, {exp})`"
                        ),
                    ));
                }
                stack.push(&b.right);
                stack.push(&b.left);
            }
            Expr::Unary(u) => stack.push(&u.expr),
            Expr::Paren(p) => stack.push(&p.expr),
            Expr::Group(g) => stack.push(&g.expr),
            Expr::Call(c) => stack.extend(c.args.iter().rev()),
            Expr::MethodCall(m) => {
                stack.extend(m.args.iter().rev());
                stack.push(&m.receiver);
            }
            _ => {}
        }
    }
    None
}

/// The axis named by `x`, `y`, `z` (or `1`, `2`, `3`).
pub fn axis(e: &Expr) -> Lowering<Axis> {
    let name = match e {
        Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
        Expr::Lit(syn::ExprLit {
            lit: Lit::Int(i), ..
        }) => Some(i.base10_digits().to_string()),
        _ => None,
    };
    match name.as_deref() {
        Some("x" | "1") => Ok(Axis::X),
        Some("y" | "2") => Ok(Axis::Y),
        Some("z" | "3") => Ok(Axis::Z),
        _ => Err(err(e, "expected an axis: `x`, `y` or `z`")),
    }
}

/// The arithmetic operators a chain is made of.
fn arithmetic(op: &BinOp) -> bool {
    matches!(
        op,
        BinOp::Add(_) | BinOp::Sub(_) | BinOp::Mul(_) | BinOp::Div(_)
    )
}

impl Scope {
    /// Evaluate to a scalar, `what` (e.g. "the mass") naming it in the error.
    pub fn scalar_as(&mut self, e: &Expr, what: &str) -> Lowering<Id> {
        match self.eval(e)? {
            Value::Scalar(s) => Ok(s),
            Value::Vector(_) => Err(err(
                e,
                format!(
                    "{what} must be a scalar, but `{}` is a vector: take a component, \
                     `dot(v, {n}.x)`, or the magnitude, `mag(v)`",
                    text(e),
                    n = self.newtonian
                ),
            )),
        }
    }

    /// Evaluate to a scalar.
    pub fn scalar(&mut self, e: &Expr) -> Lowering<Id> {
        self.scalar_as(e, "this")
    }

    /// Evaluate to a vector (zero is allowed), `what` (e.g. "a force") naming it in
    /// the error.
    pub fn vector_as(&mut self, e: &Expr, what: &str) -> Lowering<Vector> {
        match self.eval(e)? {
            Value::Vector(v) => Ok(v),
            Value::Scalar(s) if self.cx.is_zero(s) => Ok(Vector::zero()),
            Value::Scalar(_) => {
                let t = text(e);
                let t = if matches!(e, Expr::Binary(_)) {
                    format!("({t})")
                } else {
                    t
                };
                Err(err(
                    e,
                    format!(
                        "{what} must be a vector, but `{}` is a scalar: multiply it by a unit \
                         vector, e.g. `{t} * {n}.y`",
                        text(e),
                        n = self.newtonian
                    ),
                ))
            }
        }
    }

    /// Evaluate to a vector.
    pub fn vector(&mut self, e: &Expr) -> Lowering<Vector> {
        self.vector_as(e, "this")
    }

    /// Evaluate an expression.
    pub fn eval(&mut self, e: &Expr) -> Lowering<Value> {
        match e {
            Expr::Paren(p) => self.eval(&p.expr),
            Expr::Group(g) => self.eval(&g.expr),
            Expr::Lit(l) => self.literal(&l.lit).map(Value::Scalar),
            Expr::Path(_) => self.name(e),
            Expr::Field(f) => match &*f.base {
                Expr::Call(c) => self.component(c, f),
                _ => self.unit_vector(f),
            },
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => {
                    let v = self.eval(&u.expr)?;
                    let m1 = self.cx.int(-1);
                    Ok(self.scale(v, m1))
                }
                _ => Err(err(u, "only unary minus is allowed")),
            },
            Expr::Binary(_) => self.chain(e),
            Expr::Call(c) => {
                let Some(f) = ident(&c.func) else {
                    return Err(err(&c.func, "expected a function name"));
                };
                let args: Vec<&Expr> = c.args.iter().collect();
                self.call(&f.to_string(), f, &args, e)
            }
            Expr::MethodCall(m) => {
                let (name, args) = crate::scope::method_call(m);
                self.call(&name, &m.method, &args, e)
            }
            _ => Err(err(
                e,
                "unsupported expression: use numbers, names, `+ - * /`, unit vectors `F.x`, \
                 and functions such as sin, sqrt, pow, dot, cross, mag, vel, ang_vel, der, pos",
            )),
        }
    }

    /// A name: a symbol, a `let`, or an error for a frame or point used as a value.
    fn name(&mut self, e: &Expr) -> Lowering<Value> {
        let Some(i) = ident(e) else {
            return Err(err(e, "expected a name"));
        };
        match self.lookup(i)?.clone() {
            Binding::Symbol(s) => Ok(Value::Scalar(self.cx.sym(s))),
            Binding::Value(v) => Ok(v),
            Binding::Frame(_) => Err(err(
                e,
                format!(
                    "`{i}` is a frame: use one of its unit vectors, `{i}.x`, `{i}.y` or `{i}.z`"
                ),
            )),
            Binding::Output => Err(err(
                e,
                format!(
                    "`{i}` is a constraint force: an output of the model (the generated \
                     `constraint_forces` gives it), not a value for expressions"
                ),
            )),
            Binding::Point(_) => Err(err(
                e,
                format!(
                    "`{i}` is a point: use `vel({i})`, its position `pos({i})`, a relative \
                     position `{i} - Q`, or a position `{i} + ...` in a `point` statement"
                ),
            )),
        }
    }

    /// The number of components of an `extern fn` that returns a tuple (0 for any
    /// other name).
    fn components(&self, name: &str) -> usize {
        (0..)
            .take_while(|k| self.cx.function(&format!("{name}.{k}")).is_some())
            .count()
    }

    /// `law(..).k`: component `k` of an `extern fn` that returns a tuple.
    fn component(&mut self, c: &syn::ExprCall, f: &syn::ExprField) -> Lowering<Value> {
        let Some(name) = ident(&c.func) else {
            return Err(err(&c.func, "expected a function name"));
        };
        let n = self.components(&name.to_string());
        if n == 0 {
            return Err(err(
                f,
                format!(
                    "`{name}(..)` is one value: `.{}` takes a component of an `extern fn` that \
                     returns a tuple",
                    text(&f.member)
                ),
            ));
        }
        let k = match &f.member {
            syn::Member::Unnamed(i) if (i.index as usize) < n => i.index as usize,
            _ => {
                return Err(err(
                    &f.member,
                    format!(
                        "`{name}` returns {n} values: take one of `.0` to `.{}`",
                        n - 1
                    ),
                ));
            }
        };
        let args: Vec<&Expr> = c.args.iter().collect();
        let whole = Expr::Field(f.clone());
        self.call(&format!("{name}.{k}"), name, &args, &whole)
    }

    /// `F.x`: a unit vector of a frame.
    fn unit_vector(&mut self, f: &syn::ExprField) -> Lowering<Value> {
        let frame = self.frame(&f.base)?;
        let fname = text(&f.base);
        let ax = match &f.member {
            syn::Member::Named(n) => axis(&syn::parse_quote!(#n)),
            syn::Member::Unnamed(i) => {
                let lit = syn::LitInt::new(&i.index.to_string(), i.span);
                axis(&syn::parse_quote!(#lit))
            }
        }
        .map_err(|_| {
            err(
                &f.member,
                format!(
                    "`{fname}.{}` is not a unit vector: write `{fname}.x`, `{fname}.y` or \
                     `{fname}.z`",
                    text(&f.member)
                ),
            )
        })?;
        Ok(Value::Vector(self.model.frames().unit(&self.cx, frame, ax)))
    }

    /// A number literal, exact: digits (at most [`MAX_DIGITS`] significant ones) with
    /// an optional fraction, no exponent.
    fn literal(&mut self, l: &Lit) -> Lowering<Id> {
        let digits = match l {
            Lit::Int(i) => i.base10_digits().to_string(),
            Lit::Float(f) => f.base10_digits().to_string(),
            _ => return Err(err(l, "expected a number")),
        };
        if digits.contains(['e', 'E']) {
            return Err(err(
                l,
                "write the number without an exponent (e.g. `38492.4`)",
            ));
        }
        let significant = digits
            .trim_start_matches(['0', '.'])
            .chars()
            .filter(char::is_ascii_digit)
            .count();
        if significant > MAX_DIGITS {
            return Err(err(
                l,
                format!(
                    "a number of {significant} digits: numbers have at most {MAX_DIGITS} \
                     significant digits (an f64 keeps 17)"
                ),
            ));
        }
        match Rational::from_decimal(&digits) {
            Some(r) => Ok(self.cx.num(r)),
            None => Err(err(
                l,
                "expected a decimal number such as `2`, `0.5` or `38492.4`",
            )),
        }
    }

    fn scale(&mut self, v: Value, k: Id) -> Value {
        match v {
            Value::Scalar(s) => Value::Scalar(self.cx.mul(k, s)),
            Value::Vector(v) => Value::Vector(v.scale(&mut self.cx, k)),
        }
    }

    /// A chain of arithmetic operators, walked along its left spine in a loop.
    fn chain(&mut self, e: &Expr) -> Lowering<Value> {
        if let Some(f) = caret(e) {
            return Err(f);
        }
        let mut spine: Vec<&syn::ExprBinary> = Vec::new();
        let mut cur = e;
        while let Expr::Binary(b) = cur {
            if !arithmetic(&b.op) {
                return Err(err(b.op, "unsupported operator: use `+`, `-`, `*` or `/`"));
            }
            spine.push(b);
            cur = &b.left;
        }
        // Innermost first; a chain that starts with `P - Q` starts with a vector.
        spine.reverse();
        let mut rest = spine.as_slice();
        let mut acc = match spine.first() {
            Some(b) => match self.point_difference(b)? {
                Some(v) => {
                    rest = &spine[1..];
                    Value::Vector(v)
                }
                None => self.eval(cur)?,
            },
            None => self.eval(cur)?,
        };
        for b in rest {
            let r = self.eval(&b.right)?;
            acc = self.binary(b, acc, r)?;
        }
        Ok(acc)
    }

    /// `P - Q` of two points: the position of `P` from `Q`.
    fn point_difference(&mut self, b: &syn::ExprBinary) -> Lowering<Option<Vector>> {
        let (BinOp::Sub(_), Some(l), Some(r)) = (&b.op, ident(&b.left), ident(&b.right)) else {
            return Ok(None);
        };
        let (Some((Binding::Point(p), _)), Some((Binding::Point(q), _))) = (
            self.names.get(&l.to_string()),
            self.names.get(&r.to_string()),
        ) else {
            return Ok(None);
        };
        let (p, q) = (*p, *q);
        let at = |e: kane_core::Error| err(b, e.to_string());
        let rp = self.model.position(&mut self.cx, p).map_err(at)?;
        let rq = self.model.position(&mut self.cx, q).map_err(at)?;
        Ok(Some(rp.sub(&mut self.cx, &rq)))
    }

    fn binary(&mut self, b: &syn::ExprBinary, l: Value, r: Value) -> Lowering<Value> {
        let cx = &mut self.cx;
        match (b.op, l, r) {
            (BinOp::Add(_), Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(cx.add(x, y))),
            (BinOp::Sub(_), Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(cx.sub(x, y))),
            (BinOp::Add(_), Value::Vector(x), Value::Vector(y)) => Ok(Value::Vector(x.add(cx, &y))),
            (BinOp::Sub(_), Value::Vector(x), Value::Vector(y)) => Ok(Value::Vector(x.sub(cx, &y))),
            (BinOp::Add(_) | BinOp::Sub(_), _, _) => {
                Err(err(b, "cannot add a scalar and a vector"))
            }
            (BinOp::Mul(_), Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(cx.mul(x, y))),
            (BinOp::Mul(_), Value::Scalar(x), Value::Vector(v))
            | (BinOp::Mul(_), Value::Vector(v), Value::Scalar(x)) => {
                Ok(Value::Vector(v.scale(cx, x)))
            }
            (BinOp::Mul(_), Value::Vector(_), Value::Vector(_)) => Err(err(
                b.op,
                "cannot multiply two vectors: write `dot(a, b)` or `cross(a, b)`",
            )),
            (BinOp::Div(_), x, Value::Scalar(y)) => {
                let inv = cx.recip(y).map_err(|e| core(&b.right, e))?;
                Ok(self.scale(x, inv))
            }
            (BinOp::Div(_), _, Value::Vector(_)) => Err(err(&b.right, "cannot divide by a vector")),
            _ => Err(err(b.op, "unsupported operator: use `+`, `-`, `*` or `/`")),
        }
    }

    /// The arguments of a call, exactly `n` of them.
    fn arity(name: &str, at: &syn::Ident, args: &[&Expr], n: usize) -> Lowering<()> {
        if args.len() == n {
            return Ok(());
        }
        Err(err(
            at,
            format!(
                "`{name}` takes {n} argument{}, found {}",
                if n == 1 { "" } else { "s" },
                args.len()
            ),
        ))
    }

    fn call(
        &mut self,
        name: &str,
        at: &syn::Ident,
        args: &[&Expr],
        whole: &Expr,
    ) -> Lowering<Value> {
        if let Some((n, f)) = VectorFn::of(name) {
            Self::arity(name, at, args, n)?;
            return self.vector_fn(f, args, whole);
        }
        if let Some(f) = self.cx.function(name) {
            Self::arity(name, at, args, self.cx.function_arity(f))?;
            let mut xs = Vec::with_capacity(args.len());
            for a in args {
                xs.push(self.scalar(a)?);
            }
            return self
                .cx
                .call(f, &xs)
                .map(Value::Scalar)
                .map_err(|e| core(whole, e));
        }
        let n = self.components(name);
        if n > 0 {
            return Err(err(
                whole,
                format!(
                    "`{name}` returns {n} values: take one, `{name}(..).0` to `{name}(..).{}`",
                    n - 1
                ),
            ));
        }
        let mut known: Vec<String> = VectorFn::ALL.iter().map(|f| f.0.to_string()).collect();
        known.extend(
            self.cx
                .functions()
                .into_iter()
                .map(|f| f.0)
                .filter(|n| !n.starts_with("select_")),
        );
        let found = closest(name, known.iter().map(String::as_str), close(name).max(1));
        Err(err(
            at,
            format!(
                "unknown function `{name}`{}: expected one of {}, or a function of \
                 your own declared before its use with `extern fn {name}(x) = \
                 path::to::{name};`",
                hint(found),
                known.join(", ")
            ),
        ))
    }

    fn vector_fn(&mut self, f: VectorFn, args: &[&Expr], whole: &Expr) -> Lowering<Value> {
        let frames_err = |e: kane_core::Error| core(whole, e);
        match f {
            VectorFn::Dot | VectorFn::Cross => {
                let a = self.vector(args[0])?;
                let b = self.vector(args[1])?;
                let frames = self.model.frames();
                Ok(if f == VectorFn::Dot {
                    Value::Scalar(a.dot(&mut self.cx, frames, &b).map_err(frames_err)?)
                } else {
                    Value::Vector(a.cross(&mut self.cx, frames, &b).map_err(frames_err)?)
                })
            }
            VectorFn::Mag => {
                let a = self.vector(args[0])?;
                let m = a
                    .magnitude(&mut self.cx, self.model.frames())
                    .map_err(frames_err)?;
                Ok(Value::Scalar(m))
            }
            VectorFn::Vel => {
                let p = self.point(args[0])?;
                let v = self.model.velocity(&mut self.cx, p).map_err(|e| {
                    err(
                        whole,
                        format!(
                            "{e} (declare `ang_vel`, `vel` or `rate` statements before using `vel(..)`)"
                        ),
                    )
                })?;
                Ok(Value::Vector(v))
            }
            VectorFn::AngVel => {
                let fr = self.frame(args[0])?;
                let w = self.model.angular_velocity(&mut self.cx, fr).map_err(|e| {
                    err(
                        whole,
                        format!(
                            "{e} (declare `ang_vel`, `vel` or `rate` statements before using `ang_vel(..)`)"
                        ),
                    )
                })?;
                Ok(Value::Vector(w))
            }
            VectorFn::Der => {
                let s = self.symbol(args[0])?;
                Ok(Value::Scalar(match self.cx.derivative_symbol(s) {
                    Some(d) => self.cx.sym(d),
                    None => self.cx.zero(),
                }))
            }
            VectorFn::Pos => {
                let p = self.point(args[0])?;
                let r = self.model.position(&mut self.cx, p).map_err(|e| {
                    err(
                        whole,
                        format!("{e}: `pos(..)` needs a point given by its position from `O`"),
                    )
                })?;
                Ok(Value::Vector(r))
            }
            VectorFn::Pow => {
                let x = self.scalar(args[0])?;
                let n = exponent(args[1])?;
                Ok(Value::Scalar(
                    self.cx.pow(x, n).map_err(|e| core(whole, e))?,
                ))
            }
            VectorFn::Select => self.select(args, whole),
        }
    }

    /// `select(x < y, a, b)`: `a` where the comparison holds, else `b`.
    fn select(&mut self, args: &[&Expr], whole: &Expr) -> Lowering<Value> {
        let cmp = match args[0] {
            Expr::Binary(b) => match b.op {
                BinOp::Lt(_) => Some((b, "<")),
                BinOp::Le(_) => Some((b, "<=")),
                BinOp::Gt(_) => Some((b, ">")),
                BinOp::Ge(_) => Some((b, ">=")),
                _ => None,
            },
            _ => None,
        };
        let Some((b, op)) = cmp else {
            return Err(err(
                args[0],
                "the first argument of `select` is a comparison: `select(x < y, a, b)` (or \
                 `<=`, `>`, `>=`)",
            ));
        };
        let x = self.scalar(&b.left)?;
        let y = self.scalar(&b.right)?;
        let a = self.scalar(args[1])?;
        let c = self.scalar(args[2])?;
        self.cx
            .select(x, op, y, a, c)
            .map(Value::Scalar)
            .map_err(|e| core(whole, e))
    }
}

/// The exponent of `pow`: an integer literal (optionally negated) of at most
/// [`MAX_EXPONENT`] in size.
fn exponent(e: &Expr) -> Lowering<i32> {
    let (lit, negative) = match e {
        Expr::Lit(syn::ExprLit {
            lit: Lit::Int(i), ..
        }) => (i, false),
        Expr::Unary(syn::ExprUnary {
            op: UnOp::Neg(_),
            expr,
            ..
        }) => match &**expr {
            Expr::Lit(syn::ExprLit {
                lit: Lit::Int(i), ..
            }) => (i, true),
            other => return Err(err(other, EXPONENT)),
        },
        other => return Err(err(other, EXPONENT)),
    };
    let too_big = || {
        err(
            lit,
            format!(
                "the exponent of `pow` is at most {MAX_EXPONENT} in size: write the power \
                 another way (a model never needs more)"
            ),
        )
    };
    let n: i32 = lit.base10_parse().map_err(|_| too_big())?;
    if n > MAX_EXPONENT {
        return Err(too_big());
    }
    Ok(if negative { -n } else { n })
}

/// The span of the whole of `tokens`, for messages about an expression.
pub fn whole_span(tokens: &impl ToTokens) -> proc_macro2::Span {
    tokens.span()
}
