//! Evaluating the model's expressions (Rust expression syntax) into kane-core scalars
//! and vectors. Errors are spanned on the offending token and say what to write.

use kane_core::mechanics::{Axis, Frame, Model, Point, Vector};
use kane_core::{Context, Id, Symbol};
use proc_macro2::Span;
use quote::ToTokens;
use std::collections::{BTreeMap, BTreeSet};
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, UnOp};

/// The message of an error that only repeats an earlier one: a name whose own
/// declaration failed (and was reported) is used again. Such errors are dropped.
pub const POISONED: &str = "\u{0}kane: use of a name whose declaration failed";

/// A value of an expression.
#[derive(Clone)]
pub enum Value {
    /// A scalar expression.
    Scalar(Id),
    /// A vector.
    Vector(Vector),
}

/// What a name stands for.
#[derive(Clone)]
pub enum Binding {
    /// A frame.
    Frame(Frame),
    /// A point.
    Point(Point),
    /// A symbol (parameter, coordinate, speed, time).
    Symbol(Symbol),
    /// A named intermediate quantity (`let`).
    Value(Value),
}

/// Names in scope, and the context and model they live in.
pub struct Env {
    /// The symbolic context.
    pub cx: Context,
    /// The model being declared.
    pub model: Model,
    /// Every declared name: what it stands for and its kind (`"frame"`, ...).
    pub names: BTreeMap<String, (Binding, &'static str)>,
    /// Where each name was declared.
    pub spans: BTreeMap<String, Span>,
    /// Names whose declaration failed (already reported): their uses are not errors
    /// of their own.
    pub poisoned: BTreeSet<String>,
    /// The Newtonian frame's name, for examples in messages.
    pub newtonian: String,
}

/// The tokens of an expression as text, for messages (`m * g`).
pub fn text(e: &impl ToTokens) -> String {
    e.to_token_stream().to_string()
}

/// The largest edit distance at which a name counts as a typo of `name`: none for
/// one letter (every one-letter name is one edit from every other), 1 up to five
/// letters, 2 beyond.
pub fn close(name: &str) -> usize {
    match name.chars().count() {
        0 | 1 => 0,
        2..=5 => 1,
        _ => 2,
    }
}

/// Edit distance of two short names (for "did you mean").
pub fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = i;
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (prev + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            prev = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// The first `^` in an expression, as an error suggesting `pow(base, exponent)`.
pub fn caret(e: &Expr) -> Option<syn::Error> {
    /// The operand next to the operator: the rightmost atom of the left side, the
    /// leftmost of the right side (`m*l ^ 2/12` means `pow(l, 2)`).
    fn edge(e: &Expr, right: bool) -> &Expr {
        match e {
            Expr::Binary(b) => edge(if right { &b.right } else { &b.left }, right),
            Expr::Unary(u) if !right => edge(&u.expr, right),
            _ => e,
        }
    }
    match e {
        Expr::Binary(b) => {
            if let BinOp::BitXor(_) = b.op {
                let base = text(edge(&b.left, true));
                let exp = text(edge(&b.right, false));
                return Some(syn::Error::new(
                    b.op.span(),
                    format!(
                        "`^` is not a power (in Rust it is exclusive or, and binds looser \
                         than `*` and `+`): write `pow({base}, {exp})`"
                    ),
                ));
            }
            caret(&b.left).or_else(|| caret(&b.right))
        }
        Expr::Unary(u) => caret(&u.expr),
        Expr::Paren(p) => caret(&p.expr),
        Expr::Group(g) => caret(&g.expr),
        Expr::Call(c) => c.args.iter().find_map(caret),
        Expr::MethodCall(m) => caret(&m.receiver).or_else(|| m.args.iter().find_map(caret)),
        _ => None,
    }
}

/// The error for a `pow` exponent that is not an integer literal.
const EXPONENT: &str = "the exponent of `pow` must be an integer literal, e.g. `pow(x, 2)` (a square root is `sqrt(x)`)";

/// An error spanned on all of `tokens` (first to last token).
fn err<T>(tokens: impl ToTokens, msg: impl Into<String>) -> syn::Result<T> {
    Err(syn::Error::new_spanned(tokens, msg.into()))
}

fn core(tokens: impl ToTokens, e: kane_core::Error) -> syn::Error {
    syn::Error::new_spanned(tokens, e.to_string())
}

/// The axis named by `x`, `y`, `z` (or `1`, `2`, `3`).
pub fn axis(e: &Expr) -> syn::Result<Axis> {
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
        _ => err(e, "expected an axis: `x`, `y` or `z`"),
    }
}

impl Env {
    /// Bind a new name; an error if it is taken.
    pub fn bind(&mut self, name: &syn::Ident, b: Binding, what: &'static str) -> syn::Result<()> {
        self.check_free(name)?;
        let key = name.to_string();
        self.spans.insert(key.clone(), name.span());
        self.names.insert(key, (b, what));
        Ok(())
    }

    /// An error if the name is taken.
    pub fn check_free(&self, name: &syn::Ident) -> syn::Result<()> {
        let key = name.to_string();
        if let Some((_, was)) = self.names.get(&key) {
            let builtin = match key.as_str() {
                "O" => " (the origin, fixed in the Newtonian frame)",
                k if k == self.newtonian => " (the Newtonian frame)",
                _ => "",
            };
            return err(
                name,
                format!(
                    "`{key}` is already declared as a {was}{builtin}: frames, points, \
                     symbols and `let` quantities share one namespace; choose another name"
                ),
            );
        }
        Ok(())
    }

    /// Mark a name whose declaration failed: its later uses are not reported again.
    /// A name that is bound (e.g. a parameter `m`, when `frame m = ..` failed as a
    /// duplicate) keeps its binding; only its uses as another kind are not reported.
    pub fn poison(&mut self, name: &syn::Ident) {
        self.poisoned.insert(name.to_string());
    }

    /// The kind of a declared name (`"frame"`, `"parameter"`, ...).
    pub fn kind(&self, name: &str) -> Option<&'static str> {
        self.names.get(name).map(|(_, w)| *w)
    }

    /// A declared name close to `name`, for "did you mean".
    fn similar(&self, name: &str, want: Option<&str>) -> Option<&str> {
        let limit = close(name);
        let candidates = self.names.iter().filter(|(_, (b, _))| {
            matches!(
                (want, b),
                (None, _)
                    | (Some("frame"), Binding::Frame(_))
                    | (Some("point"), Binding::Point(_))
                    | (Some("symbol"), Binding::Symbol(_))
            )
        });
        let mut best: Option<(usize, &str)> = None;
        for (n, _) in candidates {
            if n == name {
                continue;
            }
            // One-letter names: only a change of case (`n` for `N`) counts.
            let d = if n.eq_ignore_ascii_case(name) {
                0
            } else {
                distance(name, n)
            };
            if d <= limit && best.is_none_or(|b| (d, n.as_str()) < b) {
                best = Some((d, n.as_str()));
            }
        }
        best.map(|b| b.1)
    }

    /// The binding of a name.
    pub fn lookup(&self, name: &syn::Ident) -> syn::Result<&Binding> {
        let key = name.to_string();
        match self.names.get(&key) {
            Some((b, _)) => Ok(b),
            None if self.poisoned.contains(&key) => err(name, POISONED),
            None => {
                let hint = match self.similar(&key, None) {
                    Some(n) => format!(" (did you mean `{n}`?)"),
                    None => String::new(),
                };
                err(
                    name,
                    format!(
                        "`{key}` is not declared{hint}: declare it in `parameters`, \
                         `coordinates` or `speeds`, or as a `frame`, `point` or `let` \
                         before this statement"
                    ),
                )
            }
        }
    }

    /// The error for a name that is declared, or not, but is not a `want`.
    fn not_a(&self, e: &Expr, want: &str, how: &str) -> syn::Error {
        let Some(i) = Self::ident(e) else {
            return syn::Error::new(e.span(), format!("expected the name of a {want}{how}"));
        };
        let key = i.to_string();
        if self.poisoned.contains(&key) {
            return syn::Error::new(i.span(), POISONED);
        }
        match self.names.get(&key) {
            None => {
                let hint = match self.similar(&key, Some(want)) {
                    Some(n) => format!(" (did you mean `{n}`?)"),
                    None => String::new(),
                };
                syn::Error::new(
                    i.span(),
                    format!("`{key}` is not a declared {want}{hint}{how}"),
                )
            }
            Some((_, was)) => {
                syn::Error::new(i.span(), format!("`{key}` is a {was}, not a {want}{how}"))
            }
        }
    }

    fn ident(e: &Expr) -> Option<&syn::Ident> {
        match e {
            Expr::Path(p) if p.qself.is_none() => p.path.get_ident(),
            _ => None,
        }
    }

    /// A frame named by `e`.
    pub fn frame(&self, e: &Expr) -> syn::Result<Frame> {
        let how = format!(
            ": the Newtonian frame is `{}`; declare others with `frame F = Parent.rotate(z, angle);` \
             before they are used",
            self.newtonian
        );
        match Self::ident(e).map(|i| self.names.get(&i.to_string())) {
            Some(Some((Binding::Frame(f), _))) => Ok(*f),
            _ => Err(self.not_a(e, "frame", &how)),
        }
    }

    /// A point named by `e`.
    pub fn point(&self, e: &Expr) -> syn::Result<Point> {
        match Self::ident(e).map(|i| self.names.get(&i.to_string())) {
            Some(Some((Binding::Point(p), _))) => Ok(*p),
            _ => Err(self.not_a(
                e,
                "point",
                ": the origin is `O`; declare others with `point P = O + ...;` before \
                 they are used",
            )),
        }
    }

    /// A symbol named by `e`.
    pub fn symbol(&self, e: &Expr) -> syn::Result<Symbol> {
        match Self::ident(e).map(|i| self.names.get(&i.to_string())) {
            Some(Some((Binding::Symbol(s), _))) => Ok(*s),
            _ => Err(self.not_a(
                e,
                "symbol",
                ": expected a name from `parameters`, `coordinates` or `speeds`",
            )),
        }
    }

    /// Evaluate to a scalar; an error if it is a vector.
    pub fn scalar(&mut self, e: &Expr) -> syn::Result<Id> {
        self.scalar_as(e, "this")
    }

    /// Evaluate to a scalar, `what` (e.g. "the mass") naming it in the error.
    pub fn scalar_as(&mut self, e: &Expr, what: &str) -> syn::Result<Id> {
        match self.eval(e)? {
            Value::Scalar(s) => Ok(s),
            Value::Vector(_) => err(
                e,
                format!(
                    "{what} must be a scalar, but `{}` is a vector: take a component, \
                     `dot(v, {n}.x)`, or the magnitude, `mag(v)`",
                    text(e),
                    n = self.newtonian
                ),
            ),
        }
    }

    /// Evaluate to a vector; an error if it is a scalar (zero is allowed).
    pub fn vector(&mut self, e: &Expr) -> syn::Result<Vector> {
        self.vector_as(e, "this")
    }

    /// Evaluate to a vector (zero is allowed), `what` (e.g. "a force") naming it in
    /// the error.
    pub fn vector_as(&mut self, e: &Expr, what: &str) -> syn::Result<Vector> {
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
                err(
                    e,
                    format!(
                        "{what} must be a vector, but `{}` is a scalar: multiply it by a unit \
                         vector, e.g. `{t} * {n}.y`",
                        text(e),
                        n = self.newtonian
                    ),
                )
            }
        }
    }

    /// Evaluate an expression.
    pub fn eval(&mut self, e: &Expr) -> syn::Result<Value> {
        match e {
            Expr::Paren(p) => self.eval(&p.expr),
            Expr::Group(g) => self.eval(&g.expr),
            Expr::Lit(l) => self.literal(&l.lit).map(Value::Scalar),
            Expr::Path(_) => {
                let Some(i) = Self::ident(e) else {
                    return err(e, "expected a name");
                };
                match self.lookup(i)?.clone() {
                    Binding::Symbol(s) => Ok(Value::Scalar(self.cx.sym(s))),
                    Binding::Value(v) => Ok(v),
                    Binding::Frame(_) => err(
                        e,
                        format!(
                            "`{i}` is a frame: use one of its unit vectors, `{i}.x`, `{i}.y` or `{i}.z`"
                        ),
                    ),
                    Binding::Point(_) => err(
                        e,
                        format!(
                            "`{i}` is a point: use `vel({i})`, or a position `{i} + ...` in a `point` statement"
                        ),
                    ),
                }
            }
            Expr::Field(f) => {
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
                    syn::Error::new(
                        f.member.span(),
                        format!(
                            "`{fname}.{}` is not a unit vector: write `{fname}.x`, `{fname}.y` \
                             or `{fname}.z`",
                            text(&f.member)
                        ),
                    )
                })?;
                Ok(Value::Vector(self.model.frames().unit(&self.cx, frame, ax)))
            }
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => {
                    let m1 = self.cx.int(-1);
                    let v = self.eval(&u.expr)?;
                    Ok(self.scale(v, m1))
                }
                _ => err(u, "only unary minus is allowed"),
            },
            Expr::Binary(b) => self.binary(b),
            Expr::Call(c) => {
                let Some(f) = Self::ident(&c.func) else {
                    return err(&c.func, "expected a function name");
                };
                let args: Vec<&Expr> = c.args.iter().collect();
                self.call(&f.to_string(), f, &args, e)
            }
            Expr::MethodCall(m) => {
                let mut args: Vec<&Expr> = vec![&m.receiver];
                args.extend(m.args.iter());
                let name = match m.method.to_string().as_str() {
                    "powi" => "pow".to_string(),
                    other => other.to_string(),
                };
                self.call(&name, &m.method, &args, e)
            }
            _ => err(
                e,
                "unsupported expression: use numbers, names, `+ - * /`, unit vectors `F.x`, and \
                 sin, cos, tan, sqrt, pow, dot, cross, mag, vel, ang_vel, der",
            ),
        }
    }

    fn literal(&mut self, l: &Lit) -> syn::Result<Id> {
        let text = match l {
            Lit::Int(i) => i.base10_digits().to_string(),
            Lit::Float(f) => f.base10_digits().to_string(),
            _ => return err(l, "expected a number"),
        };
        if text.contains(['e', 'E']) {
            return err(l, "write the number without an exponent (e.g. `38492.4`)");
        }
        self.cx.parse(&text).map_err(|e| core(l, e))
    }

    fn scale(&mut self, v: Value, k: Id) -> Value {
        match v {
            Value::Scalar(s) => Value::Scalar(self.cx.mul(k, s)),
            Value::Vector(v) => Value::Vector(v.scale(&mut self.cx, k)),
        }
    }

    fn binary(&mut self, b: &syn::ExprBinary) -> syn::Result<Value> {
        if let BinOp::BitXor(_) = b.op
            && let Some(e) = caret(&Expr::Binary(b.clone()))
        {
            return Err(e);
        }
        let l = self.eval(&b.left)?;
        let r = self.eval(&b.right)?;
        let cx = &mut self.cx;
        match (b.op, l, r) {
            (BinOp::Add(_), Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(cx.add(x, y))),
            (BinOp::Sub(_), Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(cx.sub(x, y))),
            (BinOp::Add(_), Value::Vector(x), Value::Vector(y)) => Ok(Value::Vector(x.add(cx, &y))),
            (BinOp::Sub(_), Value::Vector(x), Value::Vector(y)) => Ok(Value::Vector(x.sub(cx, &y))),
            (BinOp::Add(_) | BinOp::Sub(_), _, _) => err(b, "cannot add a scalar and a vector"),
            (BinOp::Mul(_), Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(cx.mul(x, y))),
            (BinOp::Mul(_), Value::Scalar(x), Value::Vector(v))
            | (BinOp::Mul(_), Value::Vector(v), Value::Scalar(x)) => {
                Ok(Value::Vector(v.scale(cx, x)))
            }
            (BinOp::Mul(_), Value::Vector(_), Value::Vector(_)) => err(
                b.op,
                "cannot multiply two vectors: write `dot(a, b)` or `cross(a, b)`",
            ),
            (BinOp::Div(_), x, Value::Scalar(y)) => {
                let inv = cx.recip(y).map_err(|e| core(&b.right, e))?;
                Ok(self.scale(x, inv))
            }
            (BinOp::Div(_), _, Value::Vector(_)) => err(&b.right, "cannot divide by a vector"),
            _ => err(b.op, "unsupported operator: use `+`, `-`, `*` or `/`"),
        }
    }

    /// The arguments of a call, exactly `N` of them.
    fn args<'e, const N: usize>(
        name: &str,
        at: &syn::Ident,
        args: &[&'e Expr],
    ) -> syn::Result<[&'e Expr; N]> {
        <[&Expr; N]>::try_from(args).or_else(|_| {
            err(
                at,
                format!(
                    "`{name}` takes {N} argument{}, found {}",
                    if N == 1 { "" } else { "s" },
                    args.len()
                ),
            )
        })
    }

    fn call(
        &mut self,
        name: &str,
        at: &syn::Ident,
        args: &[&Expr],
        whole: &Expr,
    ) -> syn::Result<Value> {
        match name {
            "sin" | "cos" | "tan" | "sqrt" => {
                let [x] = Self::args(name, at, args)?;
                let x = self.scalar(x)?;
                let cx = &mut self.cx;
                Ok(Value::Scalar(match name {
                    "sin" => cx.sin(x),
                    "cos" => cx.cos(x),
                    "tan" => cx.tan(x),
                    _ => cx.sqrt(x).map_err(|e| core(whole, e))?,
                }))
            }
            "pow" => {
                let [x, n] = Self::args(name, at, args)?;
                let x = self.scalar(x)?;
                let n = match n {
                    Expr::Lit(syn::ExprLit {
                        lit: Lit::Int(i), ..
                    }) => i.base10_parse::<i32>()?,
                    Expr::Unary(syn::ExprUnary {
                        op: UnOp::Neg(_),
                        expr,
                        ..
                    }) => match &**expr {
                        Expr::Lit(syn::ExprLit {
                            lit: Lit::Int(i), ..
                        }) => -i.base10_parse::<i32>()?,
                        other => {
                            return err(other, EXPONENT);
                        }
                    },
                    other => {
                        return err(other, EXPONENT);
                    }
                };
                Ok(Value::Scalar(
                    self.cx.pow(x, n).map_err(|e| core(whole, e))?,
                ))
            }
            "dot" | "cross" => {
                let [a, b] = Self::args(name, at, args)?;
                let a = self.vector(a)?;
                let b = self.vector(b)?;
                let frames = self.model.frames();
                if name == "dot" {
                    Ok(Value::Scalar(
                        a.dot(&mut self.cx, frames, &b)
                            .map_err(|e| core(whole, e))?,
                    ))
                } else {
                    Ok(Value::Vector(
                        a.cross(&mut self.cx, frames, &b)
                            .map_err(|e| core(whole, e))?,
                    ))
                }
            }
            "mag" => {
                let [a] = Self::args(name, at, args)?;
                let a = self.vector(a)?;
                let m = a
                    .magnitude(&mut self.cx, self.model.frames())
                    .map_err(|e| core(whole, e))?;
                Ok(Value::Scalar(m))
            }
            "vel" => {
                let [p] = Self::args(name, at, args)?;
                let p = self.point(p)?;
                let v = self.model.velocity(&mut self.cx, p).map_err(|e| {
                    syn::Error::new(
                        whole.span(),
                        format!("{e} (declare `ang_vel`, `vel` or `rate` statements before using `vel(..)`)"),
                    )
                })?;
                Ok(Value::Vector(v))
            }
            "ang_vel" => {
                let [f] = Self::args(name, at, args)?;
                let f = self.frame(f)?;
                let w = self.model.angular_velocity(&mut self.cx, f).map_err(|e| {
                    syn::Error::new(
                        whole.span(),
                        format!("{e} (declare `ang_vel`, `vel` or `rate` statements before using `ang_vel(..)`)"),
                    )
                })?;
                Ok(Value::Vector(w))
            }
            "der" => {
                let [s] = Self::args(name, at, args)?;
                let s = self.symbol(s)?;
                match self.cx.derivative_symbol(s) {
                    Some(d) => Ok(Value::Scalar(self.cx.sym(d))),
                    None => Ok(Value::Scalar(self.cx.zero())),
                }
            }
            _ => {
                let known = [
                    "sin", "cos", "tan", "sqrt", "pow", "dot", "cross", "mag", "vel", "ang_vel",
                    "der",
                ];
                let hint = known
                    .iter()
                    .map(|k| (distance(name, k), *k))
                    .filter(|&(d, _)| d <= close(name).max(1))
                    .min()
                    .map_or_else(String::new, |(_, k)| format!(" (did you mean `{k}`?)"));
                err(
                    at,
                    format!(
                        "unknown function `{name}`{hint}: expected sin, cos, tan, sqrt, pow, \
                         dot, cross, mag, vel, ang_vel or der"
                    ),
                )
            }
        }
    }
}
