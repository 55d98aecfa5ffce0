//! Lowering a parsed declaration onto a kane-core [`Model`]: names bound in order,
//! each statement checked, every error spanned on its token. The macro does no
//! mechanics itself; kane-core derives everything.

use crate::ast::{ConstraintDecl, Item, ModelDecl, Named, Target};
use crate::value::{Binding, Env, Value, axis};
use kane_core::mechanics::{Inertia, Model, Vector};
use kane_core::{Context, Orders, Role, Symbol};
use std::collections::BTreeMap;
use syn::spanned::Spanned;
use syn::{Expr, Ident};

/// The forms the generated code may contain.
#[derive(Clone, Copy, Debug)]
pub struct Emit {
    /// `mass_matrix`, `damping_matrix`, `stiffness_matrix` (M q'' + C q' + K q = 0).
    pub second_order: bool,
    /// `state_matrix` and `linear_rhs`.
    pub state_matrix: bool,
    /// `rhs`: the full nonlinear first-order equations.
    pub nonlinear: bool,
}

/// A declaration lowered onto kane-core.
pub struct Lowered {
    /// Context and model.
    pub env: Env,
    /// Doc comments on the model.
    pub docs: Vec<String>,
    /// Visibility.
    pub vis: syn::Visibility,
    /// Name.
    pub name: Ident,
    /// Parameters, in declaration order (not the speed parameter).
    pub params: Vec<(Named, Symbol)>,
    /// The operating-point speed parameter.
    pub speed: Option<(Named, Symbol)>,
    /// Coordinates.
    pub coordinates: Vec<(Named, Symbol)>,
    /// Speeds.
    pub speeds: Vec<(Named, Symbol)>,
    /// What to emit.
    pub emit: Emit,
}

fn err(span: impl Spanned, msg: impl Into<String>) -> syn::Error {
    syn::Error::new(span.span(), msg.into())
}

fn core(span: impl Spanned, e: kane_core::Error) -> syn::Error {
    syn::Error::new(span.span(), e.to_string())
}

/// Collects errors so that one compile reports all of them.
#[derive(Default)]
struct Errors(Option<syn::Error>);

impl Errors {
    fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }
}

/// Lower a model declaration.
pub fn lower(decl: ModelDecl) -> syn::Result<Lowered> {
    let mut cx = Context::new();
    let newtonian = decl.items.iter().find_map(|i| match i {
        Item::Newtonian(n) => Some(n.clone()),
        _ => None,
    });
    let n_name = newtonian
        .as_ref()
        .map_or_else(|| "N".to_string(), Ident::to_string);
    let model = Model::new(&mut cx, &n_name);
    let mut env = Env {
        cx,
        model,
        names: BTreeMap::new(),
    };
    let n_ident = newtonian.unwrap_or_else(|| Ident::new("N", decl.name.span()));
    let nf = env.model.newtonian();
    env.bind(&n_ident, Binding::Frame(nf), "frame")?;
    let o = env.model.origin();
    env.bind(
        &Ident::new("O", decl.name.span()),
        Binding::Point(o),
        "point",
    )?;

    let mut out = Lowered {
        env,
        docs: decl.docs,
        vis: decl.vis,
        name: decl.name,
        params: Vec::new(),
        speed: None,
        coordinates: Vec::new(),
        speeds: Vec::new(),
        emit: Emit {
            second_order: true,
            state_matrix: true,
            nonlinear: true,
        },
    };
    let mut errors = Errors::default();
    let mut independent: Option<(Vec<Ident>, proc_macro2::Span)> = None;
    for item in decl.items {
        if let Err(e) = out.item(item, &mut independent) {
            errors.push(e);
        }
    }
    if let Some((ind, span)) = independent {
        if let Err(e) = out.set_independent(&ind, span) {
            errors.push(e);
        }
    } else if errors.0.is_none() && out.env.model.speeds().is_empty() {
        errors.push(err(
            &out.name,
            "the model declares no speeds: add `speeds { ... }`",
        ));
    }
    match errors.0 {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

impl Lowered {
    fn symbols(
        &mut self,
        list: &[Named],
        role: Role,
        what: &'static str,
    ) -> syn::Result<Vec<Symbol>> {
        let mut out = Vec::with_capacity(list.len());
        for n in list {
            let name = n.name.to_string();
            let s = match role {
                Role::Coordinate => self.env.model.coordinate(&mut self.env.cx, &name),
                Role::Speed => self.env.model.speed(&mut self.env.cx, &name),
                _ => self.env.cx.symbol(&name, role),
            }
            .map_err(|e| core(&n.name, e))?;
            self.env.bind(&n.name, Binding::Symbol(s), what)?;
            out.push(s);
        }
        Ok(out)
    }

    fn item(
        &mut self,
        item: Item,
        independent: &mut Option<(Vec<Ident>, proc_macro2::Span)>,
    ) -> syn::Result<()> {
        match item {
            Item::Parameters(list) => {
                let syms = self.symbols(&list, Role::Parameter, "parameter")?;
                self.params.extend(list.into_iter().zip(syms));
            }
            Item::Speed(named) => {
                if self.speed.is_some() {
                    return Err(err(
                        &named.name,
                        "only one `speed` parameter may be declared",
                    ));
                }
                let s = self.symbols(
                    std::slice::from_ref(&named),
                    Role::Parameter,
                    "speed parameter",
                )?;
                self.speed = Some((named, s[0]));
            }
            Item::Time(t) => {
                let s = self
                    .env
                    .model
                    .time(&mut self.env.cx)
                    .map_err(|e| core(&t, e))?;
                if t != "t" {
                    return Err(err(&t, "the time symbol must be called `t`"));
                }
                self.env.bind(&t, Binding::Symbol(s), "time")?;
            }
            Item::Newtonian(_) => {}
            Item::Coordinates(list) => {
                let syms = self.symbols(&list, Role::Coordinate, "coordinate")?;
                self.coordinates.extend(list.into_iter().zip(syms));
            }
            Item::Speeds(list) => {
                let syms = self.symbols(&list, Role::Speed, "speed")?;
                self.speeds.extend(list.into_iter().zip(syms));
            }
            Item::Frame { name, expr } => self.frame(&name, &expr)?,
            Item::Point { name, on, expr } => self.point(&name, on.as_ref(), &expr)?,
            Item::Let { name, expr } => {
                let v = self.env.eval(&expr)?;
                self.env.bind(&name, Binding::Value(v), "named quantity")?;
            }
            Item::Assign { target, span, expr } => self.assign(target, span, &expr)?,
            Item::Body { name, fields, span } => self.body(&name, &fields, span)?,
            Item::Particle { name, fields, span } => {
                let f = Fields::new(&fields, &["point", "mass"], span)?;
                let p = self.env.point(f.get("point")?)?;
                let m = self.env.scalar(f.get("mass")?)?;
                self.env
                    .model
                    .particle(&name.to_string(), p, m)
                    .map_err(|e| core(&name, e))?;
            }
            Item::Constraint(c) => self.constraint(c)?,
            Item::Independent(list) => {
                if independent.is_some() {
                    return Err(err(
                        list.first().map_or(self.name.span(), Ident::span),
                        "`independent` is declared twice",
                    ));
                }
                let span = list.first().map_or(self.name.span(), Ident::span);
                *independent = Some((list, span));
            }
            Item::Small(groups) => {
                let mut orders = Orders::new();
                for g in groups {
                    let mut syms = Vec::with_capacity(g.symbols.len());
                    for s in &g.symbols {
                        let e: Expr = syn::parse_quote!(#s);
                        syms.push(self.env.symbol(&e)?);
                    }
                    if g.order == 0 {
                        return Err(syn::Error::new(
                            g.order_span,
                            "a small group's order must be at least 1",
                        ));
                    }
                    orders = orders.group(&g.name.to_string(), g.order, &syms);
                }
                self.env.model.small(orders);
            }
            Item::Operating(list) => {
                for (name, value) in list {
                    let e: Expr = syn::parse_quote!(#name);
                    let s = self.env.symbol(&e)?;
                    let v = self.env.scalar(&value)?;
                    self.env
                        .model
                        .operating_value(&self.env.cx, s, v)
                        .map_err(|e| core(&name, e))?;
                }
            }
            Item::Emit(list) => {
                let mut emit = Emit {
                    second_order: false,
                    state_matrix: false,
                    nonlinear: false,
                };
                for f in list {
                    match f.to_string().as_str() {
                        "second_order" => emit.second_order = true,
                        "state_matrix" => emit.state_matrix = true,
                        "nonlinear" => emit.nonlinear = true,
                        other => {
                            return Err(err(
                                &f,
                                format!(
                                    "unknown form `{other}`: expected `second_order`, \
                                     `state_matrix` or `nonlinear`"
                                ),
                            ));
                        }
                    }
                }
                self.emit = emit;
            }
        }
        Ok(())
    }

    fn frame(&mut self, name: &Ident, expr: &Expr) -> syn::Result<()> {
        let Expr::MethodCall(m) = expr else {
            return Err(err(
                expr,
                "a frame is a simple rotation of another: `Parent.rotate(z, angle)` or \
                 `Parent.rotate_cs(z, cosine, sine)`",
            ));
        };
        let parent = self.env.frame(&m.receiver)?;
        let args: Vec<&Expr> = m.args.iter().collect();
        let f = match (m.method.to_string().as_str(), &args[..]) {
            ("rotate", [ax, angle]) => {
                let ax = axis(ax)?;
                let angle = self.env.scalar(angle)?;
                self.env
                    .model
                    .rotate(&mut self.env.cx, &name.to_string(), parent, ax, angle)
            }
            ("rotate_cs", [ax, c, s]) => {
                let ax = axis(ax)?;
                let c = self.env.scalar(c)?;
                let s = self.env.scalar(s)?;
                self.env
                    .model
                    .rotate_cs(&mut self.env.cx, &name.to_string(), parent, ax, c, s)
            }
            _ => {
                return Err(err(
                    &m.method,
                    "expected `rotate(axis, angle)` or `rotate_cs(axis, cosine, sine)`",
                ));
            }
        }
        .map_err(|e| core(name, e))?;
        self.env.bind(name, Binding::Frame(f), "frame")
    }

    /// `Base + vector` (or `Base - vector`, or `Base`): the base point and the vector.
    fn position(&mut self, expr: &Expr) -> syn::Result<(kane_core::mechanics::Point, Vector)> {
        match expr {
            Expr::Paren(p) => self.position(&p.expr),
            Expr::Binary(b) if matches!(b.op, syn::BinOp::Add(_) | syn::BinOp::Sub(_)) => {
                let (p, v) = self.position(&b.left)?;
                let w = self.env.vector(&b.right)?;
                let cx = &mut self.env.cx;
                let v = match b.op {
                    syn::BinOp::Add(_) => v.add(cx, &w),
                    _ => v.sub(cx, &w),
                };
                Ok((p, v))
            }
            _ => match self.env.point(expr) {
                Ok(p) => Ok((p, Vector::zero())),
                Err(_) => Err(err(
                    expr,
                    "a point is written `Base + vector`, starting from a declared point \
                     (the origin is `O`)",
                )),
            },
        }
    }

    fn point(&mut self, name: &Ident, on: Option<&Ident>, expr: &Expr) -> syn::Result<()> {
        let (base, r) = self.position(expr)?;
        let n = name.to_string();
        let p = match on {
            Some(f) => {
                let fe: Expr = syn::parse_quote!(#f);
                let frame = self.env.frame(&fe)?;
                self.env.model.point_on_frame(&n, frame, base, r)
            }
            None => self.env.model.point(&n, base, r),
        }
        .map_err(|e| core(name, e))?;
        self.env.bind(name, Binding::Point(p), "point")
    }

    fn assign(&mut self, target: Target, span: proc_macro2::Span, expr: &Expr) -> syn::Result<()> {
        let at = |e: kane_core::Error| syn::Error::new(span, e.to_string());
        match target {
            Target::AngVel(f) => {
                let fe: Expr = syn::parse_quote!(#f);
                let frame = self.env.frame(&fe)?;
                let w = self.env.vector(expr)?;
                self.env.model.angular_velocity_is(frame, w).map_err(at)
            }
            Target::Vel(p) => {
                let pe: Expr = syn::parse_quote!(#p);
                let point = self.env.point(&pe)?;
                let v = self.env.vector(expr)?;
                self.env.model.velocity_is(point, v).map_err(at)
            }
            Target::Rate(q) => {
                let qe: Expr = syn::parse_quote!(#q);
                let s = self.env.symbol(&qe)?;
                let r = self.env.scalar(expr)?;
                self.env.model.rate(s, r).map_err(at)
            }
            Target::Force(p) => {
                let pe: Expr = syn::parse_quote!(#p);
                let point = self.env.point(&pe)?;
                let f = self.env.vector(expr)?;
                self.env.model.force(point, f).map_err(at)
            }
            Target::Torque(f) => {
                let fe: Expr = syn::parse_quote!(#f);
                let frame = self.env.frame(&fe)?;
                let t = self.env.vector(expr)?;
                self.env.model.torque(frame, t).map_err(at)
            }
        }
    }

    fn body(
        &mut self,
        name: &Ident,
        fields: &[(Ident, Expr)],
        span: proc_macro2::Span,
    ) -> syn::Result<()> {
        let f = Fields::new(fields, &["frame", "center", "mass", "inertia"], span)?;
        let frame = self.env.frame(f.get("frame")?)?;
        let center = self.env.point(f.get("center")?)?;
        let mass = self.env.scalar(f.get("mass")?)?;
        let ie = f.get("inertia")?;
        let bad = || {
            err(
                ie,
                "the inertia is `principal(F, I1, I2, I3)` or \
                 `inertia(F, Ixx, Iyy, Izz, Ixy, Iyz, Izx)` about the mass centre, in frame F",
            )
        };
        let Expr::Call(call) = ie else {
            return Err(bad());
        };
        let args: Vec<&Expr> = call.args.iter().collect();
        let fname = match &*call.func {
            Expr::Path(p) => p.path.get_ident().map(Ident::to_string),
            _ => None,
        };
        let inertia = match (fname.as_deref(), &args[..]) {
            (Some("principal"), [fr, a, b, c]) => {
                let fr = self.env.frame(fr)?;
                let (a, b, c) = (
                    self.env.scalar(a)?,
                    self.env.scalar(b)?,
                    self.env.scalar(c)?,
                );
                Inertia::principal(&self.env.cx, fr, a, b, c)
            }
            (Some("inertia"), [fr, xx, yy, zz, xy, yz, zx]) => {
                let fr = self.env.frame(fr)?;
                let mut v = Vec::new();
                for e in [xx, yy, zz, xy, yz, zx] {
                    v.push(self.env.scalar(e)?);
                }
                Inertia {
                    frame: fr,
                    matrix: [[v[0], v[3], v[5]], [v[3], v[1], v[4]], [v[5], v[4], v[2]]],
                }
            }
            _ => return Err(bad()),
        };
        self.env
            .model
            .body(&name.to_string(), frame, center, mass, inertia)
            .map_err(|e| core(name, e))
    }

    fn constraint(&mut self, c: ConstraintDecl) -> syn::Result<()> {
        let l = self.env.eval(&c.lhs)?;
        let r = self.env.eval(&c.rhs)?;
        let (Value::Scalar(l), Value::Scalar(r)) = (l, r) else {
            return Err(err(
                &c.lhs,
                "a constraint equates scalars: dot a vector with a unit vector, e.g. \
                 `dot(vel(P), l.z) == 0`",
            ));
        };
        let g = self.env.cx.sub(l, r);
        let m = &mut self.env.model;
        let res = if c.holonomic {
            m.configuration_constraint(&c.label, g)
        } else {
            m.velocity_constraint(&c.label, g)
        };
        res.map_err(|e| syn::Error::new(c.label_span, e.to_string()))
    }

    fn set_independent(&mut self, ind: &[Ident], span: proc_macro2::Span) -> syn::Result<()> {
        let mut syms = Vec::new();
        for i in ind {
            let e: Expr = syn::parse_quote!(#i);
            let s = self.env.symbol(&e)?;
            if !self.env.model.speeds().contains(&s) {
                return Err(err(i, format!("`{i}` is not a speed")));
            }
            syms.push(s);
        }
        let dependent: Vec<Symbol> = self
            .env
            .model
            .speeds()
            .iter()
            .copied()
            .filter(|s| !syms.contains(s))
            .collect();
        self.env
            .model
            .dependent(&self.env.cx, &dependent)
            .map_err(|e| syn::Error::new(span, e.to_string()))
    }
}

/// `field: value` pairs with a fixed set of names.
struct Fields<'a> {
    map: Vec<(&'a Ident, &'a Expr)>,
    span: proc_macro2::Span,
}

impl<'a> Fields<'a> {
    fn new(
        fields: &'a [(Ident, Expr)],
        allowed: &[&str],
        span: proc_macro2::Span,
    ) -> syn::Result<Self> {
        for (name, _) in fields {
            if !allowed.iter().any(|a| name == a) {
                return Err(err(
                    name,
                    format!("unknown field `{name}`: expected {}", allowed.join(", ")),
                ));
            }
        }
        Ok(Fields {
            map: fields.iter().map(|(n, e)| (n, e)).collect(),
            span,
        })
    }

    fn get(&self, name: &str) -> syn::Result<&'a Expr> {
        self.map
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, e)| *e)
            .ok_or_else(|| syn::Error::new(self.span, format!("missing field `{name}: ...`")))
    }
}
