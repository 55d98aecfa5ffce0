//! Evaluating the model's expressions (Rust expression syntax) into kane-core scalars
//! and vectors. Errors are spanned on the offending token and say what to write.

use kane_core::mechanics::{Axis, Frame, Model, Point, Vector};
use kane_core::{Context, Id, Symbol};
use std::collections::BTreeMap;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, UnOp};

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
    pub cx: Context,
    pub model: Model,
    pub names: BTreeMap<String, (Binding, &'static str)>,
}

fn err<T>(span: impl Spanned, msg: impl Into<String>) -> syn::Result<T> {
    Err(syn::Error::new(span.span(), msg.into()))
}

fn core(span: impl Spanned, e: kane_core::Error) -> syn::Error {
    syn::Error::new(span.span(), e.to_string())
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
        let key = name.to_string();
        if let Some((_, was)) = self.names.get(&key) {
            return err(
                name,
                format!("`{key}` is already declared (as a {was}); choose another name"),
            );
        }
        self.names.insert(key, (b, what));
        Ok(())
    }

    /// The binding of a name.
    pub fn lookup(&self, name: &syn::Ident) -> syn::Result<&Binding> {
        match self.names.get(&name.to_string()) {
            Some((b, _)) => Ok(b),
            None => err(
                name,
                format!(
                    "`{name}` is not declared: declare it in `parameters`, `coordinates` or \
                     `speeds`, or as a `frame`, `point` or `let`"
                ),
            ),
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
        match Self::ident(e).map(|i| (i, self.lookup(i))) {
            Some((_, Ok(Binding::Frame(f)))) => Ok(*f),
            Some((_, Err(e))) => Err(e),
            _ => err(e, "expected the name of a frame"),
        }
    }

    /// A point named by `e`.
    pub fn point(&self, e: &Expr) -> syn::Result<Point> {
        match Self::ident(e).map(|i| (i, self.lookup(i))) {
            Some((_, Ok(Binding::Point(p)))) => Ok(*p),
            Some((_, Err(e))) => Err(e),
            _ => err(e, "expected the name of a point"),
        }
    }

    /// A symbol named by `e`.
    pub fn symbol(&self, e: &Expr) -> syn::Result<Symbol> {
        match Self::ident(e).map(|i| (i, self.lookup(i))) {
            Some((_, Ok(Binding::Symbol(s)))) => Ok(*s),
            Some((_, Err(e))) => Err(e),
            _ => err(e, "expected the name of a coordinate, speed or parameter"),
        }
    }

    /// Evaluate to a scalar; an error if it is a vector.
    pub fn scalar(&mut self, e: &Expr) -> syn::Result<Id> {
        match self.eval(e)? {
            Value::Scalar(s) => Ok(s),
            Value::Vector(_) => err(e, "expected a scalar here, found a vector"),
        }
    }

    /// Evaluate to a vector; an error if it is a scalar (zero is allowed).
    pub fn vector(&mut self, e: &Expr) -> syn::Result<Vector> {
        match self.eval(e)? {
            Value::Vector(v) => Ok(v),
            Value::Scalar(s) if self.cx.is_zero(s) => Ok(Vector::zero()),
            Value::Scalar(_) => err(e, "expected a vector here (e.g. `u1*B.x`), found a scalar"),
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
                let ax = match &f.member {
                    syn::Member::Named(n) => axis(&syn::parse_quote!(#n)),
                    syn::Member::Unnamed(i) => {
                        let lit = syn::LitInt::new(&i.index.to_string(), i.span);
                        axis(&syn::parse_quote!(#lit))
                    }
                }
                .map_err(|_| {
                    syn::Error::new(f.member.span(), "a unit vector is `F.x`, `F.y` or `F.z`")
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
        if let BinOp::BitXor(_) = b.op {
            return err(
                b.op,
                "`^` is not a power here (in Rust it binds looser than `+`): write `pow(x, 2)`",
            );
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

    fn arity(name: &str, at: &syn::Ident, args: &[&Expr], n: usize) -> syn::Result<()> {
        if args.len() == n {
            Ok(())
        } else {
            err(
                at,
                format!("`{name}` takes {n} argument(s), found {}", args.len()),
            )
        }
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
                Self::arity(name, at, args, 1)?;
                let x = self.scalar(args[0])?;
                let cx = &mut self.cx;
                Ok(Value::Scalar(match name {
                    "sin" => cx.sin(x),
                    "cos" => cx.cos(x),
                    "tan" => cx.tan(x),
                    _ => cx.sqrt(x).map_err(|e| core(whole, e))?,
                }))
            }
            "pow" => {
                Self::arity(name, at, args, 2)?;
                let x = self.scalar(args[0])?;
                let n = match args[1] {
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
                        other => return err(other, "the exponent must be an integer literal"),
                    },
                    other => return err(other, "the exponent must be an integer literal"),
                };
                Ok(Value::Scalar(
                    self.cx.pow(x, n).map_err(|e| core(whole, e))?,
                ))
            }
            "dot" | "cross" => {
                Self::arity(name, at, args, 2)?;
                let a = self.vector(args[0])?;
                let b = self.vector(args[1])?;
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
                Self::arity(name, at, args, 1)?;
                let a = self.vector(args[0])?;
                let m = a
                    .magnitude(&mut self.cx, self.model.frames())
                    .map_err(|e| core(whole, e))?;
                Ok(Value::Scalar(m))
            }
            "vel" => {
                Self::arity(name, at, args, 1)?;
                let p = self.point(args[0])?;
                let v = self.model.velocity(&mut self.cx, p).map_err(|e| {
                    syn::Error::new(
                        whole.span(),
                        format!("{e} (declare `ang_vel`, `vel` or `rate` statements before using `vel(..)`)"),
                    )
                })?;
                Ok(Value::Vector(v))
            }
            "ang_vel" => {
                Self::arity(name, at, args, 1)?;
                let f = self.frame(args[0])?;
                let w = self.model.angular_velocity(&mut self.cx, f).map_err(|e| {
                    syn::Error::new(
                        whole.span(),
                        format!("{e} (declare `ang_vel`, `vel` or `rate` statements before using `ang_vel(..)`)"),
                    )
                })?;
                Ok(Value::Vector(w))
            }
            "der" => {
                Self::arity(name, at, args, 1)?;
                let s = self.symbol(args[0])?;
                match self.cx.derivative_symbol(s) {
                    Some(d) => Ok(Value::Scalar(self.cx.sym(d))),
                    None => Ok(Value::Scalar(self.cx.zero())),
                }
            }
            _ => err(
                at,
                format!(
                    "unknown function `{name}`: expected sin, cos, tan, sqrt, pow, dot, cross, \
                     mag, vel, ang_vel or der"
                ),
            ),
        }
    }
}
