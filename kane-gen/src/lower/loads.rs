//! Loads and masses: `ang_vel(F) =`, `vel(P) =`, `rate(q) =`, `force(P) =`,
//! `torque(F) =`, `body name { .. }` and `particle name { .. }`.

use super::Lowered;
use crate::ast::Target;
use crate::diag::{Diagnostics, Failure, Lowering, core, err, suggest};
use crate::eval::caret;
use crate::kinds::Kind;
use crate::scope::as_expr;
use kane_core::Id;
use kane_core::mechanics::Inertia;
use proc_macro2::Span;
use syn::{Expr, Ident};

impl Lowered {
    /// The error for `f(X) = ...` where `X` is declared, but as the wrong kind.
    fn wrong_target(&self, arg: &Ident, want: Kind, hint: &str) -> Option<Failure> {
        let what = self.scope.kind(&arg.to_string())?;
        if what == want {
            return None;
        }
        Some(err(
            arg,
            format!("`{arg}` is a {what}, not a {want}: {hint}"),
        ))
    }

    pub(super) fn assign(&mut self, target: Target, span: Span, expr: &Expr) -> Lowering<()> {
        let at = |e: kane_core::Error| crate::diag::at(span, e.to_string());
        match target {
            Target::AngVel(f) => {
                if let Some(e) = self.wrong_target(
                    &f,
                    Kind::Frame,
                    &format!("`ang_vel(..)` declares a frame's angular velocity; a point's velocity is `vel({f}) = ...`"),
                ) {
                    return Err(e);
                }
                let frame = self.scope.frame(&as_expr(&f))?;
                let w = self.scope.vector_as(expr, "an angular velocity")?;
                self.scope.model.angular_velocity_is(frame, w).map_err(at)
            }
            Target::Vel(p) => {
                if let Some(e) = self.wrong_target(
                    &p,
                    Kind::Point,
                    &format!("`vel(..)` declares a point's velocity; a frame's angular velocity is `ang_vel({p}) = ...`"),
                ) {
                    return Err(e);
                }
                let point = self.scope.point(&as_expr(&p))?;
                let v = self.scope.vector_as(expr, "a velocity")?;
                self.scope.model.velocity_is(point, v).map_err(at)
            }
            Target::Rate(q) => {
                if let Some(e) = self.wrong_target(
                    &q,
                    Kind::Coordinate,
                    "`rate(q) = ...` gives the rate of a coordinate (declared in `coordinates { .. }`)",
                ) {
                    return Err(e);
                }
                let s = self.scope.symbol(&as_expr(&q))?;
                let r = self.scope.scalar_as(expr, "a rate")?;
                self.scope.model.rate(s, r).map_err(at)
            }
            Target::Force(p) => {
                if let Some(e) = self.wrong_target(
                    &p,
                    Kind::Point,
                    &format!("a force acts at a point, `force(P) = ...`; a couple on a frame is `torque({p}) = ...`"),
                ) {
                    return Err(e);
                }
                let point = self.scope.point(&as_expr(&p))?;
                let f = self.scope.vector_as(expr, "a force")?;
                self.record_load(expr, &f);
                self.scope.model.force(point, f).map_err(at)
            }
            Target::Torque(f) => {
                if let Some(e) = self.wrong_target(
                    &f,
                    Kind::Frame,
                    &format!("a torque acts on a frame (the frame of a body), `torque(A) = ...`; a load at a point is `force({f}) = ...`"),
                ) {
                    return Err(e);
                }
                let frame = self.scope.frame(&as_expr(&f))?;
                let t = self.scope.vector_as(expr, "a torque")?;
                self.record_load(expr, &t);
                self.scope.model.torque(frame, t).map_err(at)
            }
        }
    }

    /// `constraint_force N_L: along l.z at P;`: kane-core places the auxiliary speed
    /// (at the base point of `P`'s two-point theorem when `P` is `on` a frame).
    pub(super) fn constraint_force(
        &mut self,
        name: &Ident,
        along: &Expr,
        at: &Ident,
    ) -> Lowering<()> {
        if let Some(e) = self.wrong_target(
            at,
            Kind::Point,
            "a constraint force acts at a point: `constraint_force N_L: along l.z at P;`",
        ) {
            return Err(e);
        }
        let point = self.scope.point(&as_expr(at))?;
        let dir = self
            .scope
            .vector_as(along, "the direction of a constraint force")?;
        if dir.is_zero()
            || dir
                .parts()
                .all(|(_, c)| c.iter().all(|x| self.scope.cx.is_zero(*x)))
        {
            return Err(err(
                along,
                "the direction of a constraint force is zero: give the direction the force acts \
                 along, e.g. `along l.z`",
            ));
        }
        self.scope.check_free(name)?;
        let cx = &mut self.scope.cx;
        self.scope
            .model
            .constraint_force_along(cx, &name.to_string(), point, dir)
            .map_err(|e| core(name, e))?;
        self.scope
            .bind(name, crate::scope::Binding::Output, Kind::ConstraintForce)
    }

    /// Where a load was written, with its components (an included load at the model's
    /// name: its tokens are another model's).
    fn record_load(&mut self, expr: &Expr, v: &kane_core::mechanics::Vector) {
        let tokens = (self.including == 0).then(|| quote::ToTokens::to_token_stream(expr));
        let ids = v.parts().flat_map(|(_, c)| c).collect();
        self.sites.loads.push((tokens, ids));
    }

    pub(super) fn body(&mut self, name: &Ident, fields: &[(Ident, Expr)]) -> Lowering<()> {
        let f = Fields::new(fields, BODY_FIELDS, name, "body")?;
        let frame = self.scope.frame(f.get("frame")?)?;
        let center = self.scope.point(f.get("center")?)?;
        let mass = self.scope.scalar_as(f.get("mass")?, "the mass")?;
        let ie = f.get("inertia")?;
        let bad = || {
            err(
                ie,
                "the inertia is `principal(F, I1, I2, I3)` or \
                 `inertia(F, Ixx, Iyy, Izz, Ixy, Iyz, Izx)` about the mass centre, in frame F",
            )
        };
        if let Some(e) = caret(ie) {
            return Err(e);
        }
        let Expr::Call(call) = ie else {
            return Err(bad());
        };
        let args: Vec<&Expr> = call.args.iter().collect();
        let fname = match &*call.func {
            Expr::Path(p) => p.path.get_ident().map(Ident::to_string),
            _ => None,
        };
        let moment = "a moment of inertia";
        let inertia = match (fname.as_deref(), &args[..]) {
            (Some("principal"), [fr, a, b, c]) => {
                let fr = self.scope.frame(fr)?;
                let (a, b, c) = (
                    self.scope.scalar_as(a, moment)?,
                    self.scope.scalar_as(b, moment)?,
                    self.scope.scalar_as(c, moment)?,
                );
                Inertia::principal(&self.scope.cx, fr, a, b, c)
            }
            (Some("inertia"), [fr, xx, yy, zz, xy, yz, zx]) => {
                let fr = self.scope.frame(fr)?;
                let mut v: [Id; 6] = [self.scope.cx.zero(); 6];
                for (slot, e) in v.iter_mut().zip([xx, yy, zz, xy, yz, zx]) {
                    *slot = self.scope.scalar_as(e, moment)?;
                }
                let [ixx, iyy, izz, ixy, iyz, izx] = v;
                Inertia {
                    frame: fr,
                    matrix: [[ixx, ixy, izx], [ixy, iyy, iyz], [izx, iyz, izz]],
                }
            }
            _ => return Err(bad()),
        };
        self.scope
            .model
            .body(
                &mut self.scope.cx,
                &name.to_string(),
                frame,
                center,
                mass,
                inertia,
            )
            .map_err(|e| match e {
                kane_core::Error::InertiaNotFixed {
                    frame, body_frame, ..
                } => err(
                    ie,
                    format!(
                        "the inertia is given in `{frame}`, which turns relative to the body's \
                         frame `{body_frame}`, and the dyadic is not symmetric about that turn, \
                         so it would be treated as fixed while it turns: give it in \
                         `{body_frame}` (or a frame fixed in the body), e.g. \
                         `inertia: principal({body_frame}, I1, I2, I3)`"
                    ),
                ),
                e => core(name, e),
            })
    }

    /// `particle name { point: P, mass: m }`.
    pub(super) fn particle(&mut self, name: &Ident, fields: &[(Ident, Expr)]) -> Lowering<()> {
        let f = Fields::new(fields, PARTICLE_FIELDS, name, "particle")?;
        let p = self.scope.point(f.get("point")?)?;
        let m = self.scope.scalar_as(f.get("mass")?, "the mass")?;
        self.scope
            .model
            .particle(&name.to_string(), p, m)
            .map_err(|e| core(name, e))
    }
}

/// The fields of a body, with an example of each.
const BODY_FIELDS: &[(&str, &str)] = &[
    ("frame", "frame: A"),
    ("center", "center: G"),
    ("mass", "mass: m"),
    ("inertia", "inertia: principal(A, I1, I2, I3)"),
];

/// The fields of a particle.
const PARTICLE_FIELDS: &[(&str, &str)] = &[("point", "point: P"), ("mass", "mass: m")];

/// `field: value` pairs with a fixed set of names.
struct Fields<'a> {
    map: Vec<(&'a Ident, &'a Expr)>,
    allowed: &'static [(&'static str, &'static str)],
    owner: &'a Ident,
    kind: &'static str,
}

impl<'a> Fields<'a> {
    fn new(
        fields: &'a [(Ident, Expr)],
        allowed: &'static [(&'static str, &'static str)],
        owner: &'a Ident,
        kind: &'static str,
    ) -> Lowering<Self> {
        let all: Vec<&str> = allowed.iter().map(|a| a.0).collect();
        let mut errors = Diagnostics::default();
        for (k, (name, _)) in fields.iter().enumerate() {
            if !all.iter().any(|a| name == a) {
                errors.push(err(
                    name,
                    format!(
                        "unknown field `{name}`{} of a {kind}: a {kind} has {}",
                        suggest(&name.to_string(), all.iter().copied()),
                        all.iter()
                            .map(|a| format!("`{a}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            } else if fields[..k].iter().any(|(n, _)| n == name) {
                errors.push(err(name, format!("field `{name}` is given twice")));
            }
        }
        if let Some(e) = errors.into_failure() {
            return Err(e);
        }
        Ok(Fields {
            map: fields.iter().map(|(n, e)| (n, e)).collect(),
            allowed,
            owner,
            kind,
        })
    }

    fn get(&self, name: &str) -> Lowering<&'a Expr> {
        if let Some((_, e)) = self.map.iter().find(|(n, _)| *n == name) {
            return Ok(e);
        }
        let example = self
            .allowed
            .iter()
            .find(|a| a.0 == name)
            .map_or(name, |a| a.1);
        let what = match name {
            "inertia" => " (the central inertia, in a frame of the body)",
            "center" => " (the mass centre)",
            _ => "",
        };
        Err(err(
            self.owner,
            format!(
                "{} `{}` has no `{name}`{what}: add `{example}` to its fields",
                self.kind, self.owner
            ),
        ))
    }
}
