//! Generalised active forces (eq. (74) of Tu 2020), generalised inertia forces
//! (eq. (80)) and Kane's equations `Fr + Fr* = 0` in first-order form.

use super::kinematics::Kin;
use super::{Derivation, Frame, Point, Vector};
use crate::{Context, Id, Orders, Result, Symbol};
use std::collections::BTreeMap;

/// Kane's equations `Fr + Fr* = 0`, one per independent speed, full nonlinear, and
/// their first-order form `M(q) u' = f(q, u, t)`.
#[derive(Clone, Debug)]
pub struct KaneEquations {
    /// The independent speeds, one equation each.
    pub speeds: Vec<Symbol>,
    /// Generalised active forces `Fr`.
    pub active: Vec<Id>,
    /// Generalised inertia forces `Fr*`.
    pub inertia: Vec<Id>,
    /// `M[r][j]`: the coefficient of `u_j'` in `-(Fr + Fr*)`.
    pub mass: Vec<Vec<Id>>,
    /// `f[r]`: `Fr + Fr*` with the `u'` terms removed, so that `M u' = f`.
    pub forcing: Vec<Id>,
}

impl KaneEquations {
    /// Every expression simplified by `sin^2 + cos^2 = 1` (see
    /// [`Context::simplify_trig_all`]); the values are unchanged.
    pub fn simplify_trig(&mut self, cx: &mut Context) -> Result<()> {
        let n = self.active.len();
        let mut v: Vec<Id> = self.active.clone();
        v.extend(&self.inertia);
        v.extend(self.mass.iter().flatten());
        v.extend(&self.forcing);
        let s = cx.simplify_trig_all(&v)?;
        let (a, rest) = s.split_at(n);
        let (i, rest) = rest.split_at(n);
        let (m, f) = rest.split_at(rest.len() - self.forcing.len());
        self.active = a.to_vec();
        self.inertia = i.to_vec();
        let cols = self.mass.first().map_or(0, Vec::len);
        self.mass = m.chunks(cols.max(1)).map(<[Id]>::to_vec).collect();
        self.forcing = f.to_vec();
        Ok(())
    }
}

/// What is done to velocities, partial velocities and loads before they are
/// combined: a shift of speeds to their operating values, then truncation.
pub(crate) struct Stage<'a> {
    pub(crate) shift: &'a [(Id, Id)],
    pub(crate) orders: Option<&'a Orders>,
}

impl Stage<'_> {
    pub(crate) const IDENTITY: Stage<'static> = Stage {
        shift: &[],
        orders: None,
    };

    pub(crate) fn apply(&self, cx: &mut Context, exprs: &[Id]) -> Result<Vec<Id>> {
        let shifted = if self.shift.is_empty() {
            exprs.to_vec()
        } else {
            cx.subs_all(exprs, self.shift)?
        };
        match self.orders {
            Some(o) => cx.truncate_all(&shifted, o),
            None => Ok(shifted),
        }
    }

    /// `e` with the shift applied (no truncation): masses, for instance.
    fn shifted(&self, cx: &mut Context, e: Id) -> Result<Id> {
        if self.shift.is_empty() {
            return Ok(e);
        }
        cx.subs(e, self.shift)
    }

    /// The same truncation without the shift, for quantities already shifted (the
    /// derivatives of staged velocities).
    fn truncation(&self) -> Stage<'_> {
        Stage {
            shift: &[],
            orders: self.orders,
        }
    }

    pub(crate) fn vector(&self, cx: &mut Context, v: &Vector) -> Result<Vector> {
        if self.shift.is_empty() && self.orders.is_none() {
            return Ok(v.clone());
        }
        v.map(cx, &mut |cx, c| self.apply(cx, c))
    }
}

/// A velocity (or angular velocity) after the stage, with its staged partials.
struct Staged {
    value: Vector,
    partials: Vec<Vector>,
}

/// Fr and Fr* of a derivation. Velocities and angular velocities come from `full`
/// (constrained, nonlinear); their partials are read off there; then `stage` is
/// applied to them, accelerations are the derivatives (by `acc`) of the staged
/// velocities, staged again, and each equation is staged at the end.
pub(crate) fn generalized_forces(
    cx: &mut Context,
    d: &Derivation<'_>,
    full: &mut Kin<'_>,
    acc: &mut Kin<'_>,
    stage: &Stage<'_>,
    speeds: &[Symbol],
    with_constraint_forces: bool,
) -> Result<(Vec<Id>, Vec<Id>)> {
    let model = d.model;
    let frames = acc.frames;
    let n = speeds.len();
    let mut points: BTreeMap<Point, Staged> = BTreeMap::new();
    let mut rotations: BTreeMap<Frame, Staged> = BTreeMap::new();
    let load_pairs = load_substitutions(cx, d)?;

    let mut active: Vec<Vec<Id>> = vec![Vec::new(); n];
    let mut inertia: Vec<Vec<Id>> = vec![Vec::new(); n];

    let extra: &[(Point, Vector)] = if with_constraint_forces {
        &model.constraint_forces
    } else {
        &[]
    };
    for (p, f) in model.forces.iter().chain(extra) {
        staged_velocity(cx, full, stage, speeds, &mut points, *p)?;
        let f = f.subs(cx, &load_pairs)?;
        let f = stage.vector(cx, &f)?;
        for (r, acc_r) in active.iter_mut().enumerate() {
            acc_r.push(f.dot(cx, frames, &points[p].partials[r])?);
        }
    }
    for (b, t) in &model.torques {
        staged_omega(cx, full, stage, speeds, &mut rotations, *b)?;
        let t = t.subs(cx, &load_pairs)?;
        let t = stage.vector(cx, &t)?;
        for (r, acc_r) in active.iter_mut().enumerate() {
            acc_r.push(t.dot(cx, frames, &rotations[b].partials[r])?);
        }
    }
    for part in &model.particles {
        staged_velocity(cx, full, stage, speeds, &mut points, part.point)?;
        let v = points[&part.point].value.clone();
        let a = acc.dt(cx, &v)?;
        let a = stage.truncation().vector(cx, &a)?;
        let mass = stage.shifted(cx, part.mass)?;
        let m = cx.neg(mass);
        let ma = a.scale(cx, m);
        for (r, acc_r) in inertia.iter_mut().enumerate() {
            acc_r.push(ma.dot(cx, frames, &points[&part.point].partials[r])?);
        }
    }
    for body in &model.bodies {
        staged_velocity(cx, full, stage, speeds, &mut points, body.mass_center)?;
        staged_omega(cx, full, stage, speeds, &mut rotations, body.frame)?;
        let v = points[&body.mass_center].value.clone();
        let a = acc.dt(cx, &v)?;
        let a = stage.truncation().vector(cx, &a)?;
        let mass = stage.shifted(cx, body.mass)?;
        let m = cx.neg(mass);
        let ma = a.scale(cx, m);
        let w = rotations[&body.frame].value.clone();
        let alpha = acc.dt(cx, &w)?;
        let alpha = stage.truncation().vector(cx, &alpha)?;
        // T* = -(I . alpha + w x (I . w))
        let inertia_here = body.inertia.shifted(cx, stage.shift)?;
        let ia = inertia_here.dot(cx, frames, &alpha)?;
        let iw = inertia_here.dot(cx, frames, &w)?;
        let gyro = w.cross(cx, frames, &iw)?;
        let sum = ia.add(cx, &gyro);
        let m1 = cx.int(-1);
        let torque = sum.scale(cx, m1);
        for (r, acc_r) in inertia.iter_mut().enumerate() {
            acc_r.push(ma.dot(cx, frames, &points[&body.mass_center].partials[r])?);
            acc_r.push(torque.dot(cx, frames, &rotations[&body.frame].partials[r])?);
        }
    }
    let fr: Vec<Id> = active.into_iter().map(|t| cx.sum(t)).collect();
    let fs: Vec<Id> = inertia.into_iter().map(|t| cx.sum(t)).collect();
    let fr = finish(cx, stage, &fr)?;
    let fs = finish(cx, stage, &fs)?;
    Ok((fr, fs))
}

/// Truncate (but do not shift again) the assembled sums.
fn finish(cx: &mut Context, stage: &Stage<'_>, e: &[Id]) -> Result<Vec<Id>> {
    match stage.orders {
        Some(o) => cx.truncate_all(e, o),
        None => Ok(e.to_vec()),
    }
}

/// Dependent speeds by their solution and coordinate-rate symbols by the constrained
/// kinematic equations, for loads written in any of them.
fn load_substitutions(cx: &mut Context, d: &Derivation<'_>) -> Result<Vec<(Id, Id)>> {
    let mut pairs = d.dependent_pairs.clone();
    for &(q, r) in &d.constrained_kinematic {
        if let Some(ds) = cx.derivative_symbol(q) {
            pairs.push((cx.sym(ds), r));
        }
    }
    Ok(pairs)
}

fn staged_velocity(
    cx: &mut Context,
    full: &mut Kin<'_>,
    stage: &Stage<'_>,
    speeds: &[Symbol],
    memo: &mut BTreeMap<Point, Staged>,
    p: Point,
) -> Result<()> {
    if memo.contains_key(&p) {
        return Ok(());
    }
    let v = full.velocity(cx, p)?;
    let staged = stage_with_partials(cx, stage, speeds, &v)?;
    memo.insert(p, staged);
    Ok(())
}

fn staged_omega(
    cx: &mut Context,
    full: &mut Kin<'_>,
    stage: &Stage<'_>,
    speeds: &[Symbol],
    memo: &mut BTreeMap<Frame, Staged>,
    f: Frame,
) -> Result<()> {
    if memo.contains_key(&f) {
        return Ok(());
    }
    let w = full.omega(cx, f)?;
    let staged = stage_with_partials(cx, stage, speeds, &w)?;
    memo.insert(f, staged);
    Ok(())
}

fn stage_with_partials(
    cx: &mut Context,
    stage: &Stage<'_>,
    speeds: &[Symbol],
    v: &Vector,
) -> Result<Staged> {
    let (partials, _) = v.partials(cx, speeds)?;
    let value = stage.vector(cx, v)?;
    let partials = partials
        .iter()
        .map(|p| stage.vector(cx, p))
        .collect::<Result<Vec<_>>>()?;
    Ok(Staged { value, partials })
}

impl Derivation<'_> {
    /// Velocity of `p` in the Newtonian frame with the dependent speeds eliminated.
    pub fn velocity(&self, cx: &mut Context, p: Point) -> crate::Result<Vector> {
        let rates = |s: Symbol| self.rate_of(s);
        Kin::new(self.model, &rates, &self.dependent_pairs, true).velocity(cx, p)
    }

    /// Angular velocity of `f` in the Newtonian frame with the dependent speeds
    /// eliminated.
    pub fn angular_velocity(&self, cx: &mut Context, f: Frame) -> crate::Result<Vector> {
        let rates = |s: Symbol| self.rate_of(s);
        Kin::new(self.model, &rates, &self.dependent_pairs, true).omega(cx, f)
    }

    /// Acceleration of `p` in the Newtonian frame (the time derivative of the
    /// constrained velocity, in the `u'` of the independent speeds).
    pub fn acceleration(&self, cx: &mut Context, p: Point) -> crate::Result<Vector> {
        let rates = |s: Symbol| self.rate_of(s);
        let mut kin = Kin::new(self.model, &rates, &self.dependent_pairs, true);
        let v = kin.velocity(cx, p)?;
        kin.dt(cx, &v)
    }

    /// Angular acceleration of `f` in the Newtonian frame.
    pub fn angular_acceleration(&self, cx: &mut Context, f: Frame) -> crate::Result<Vector> {
        let rates = |s: Symbol| self.rate_of(s);
        let mut kin = Kin::new(self.model, &rates, &self.dependent_pairs, true);
        let w = kin.omega(cx, f)?;
        kin.dt(cx, &w)
    }

    /// Partial velocities of `p` with respect to the independent speeds, and the
    /// remainder (eqs. (35)-(38) of Tu 2020).
    pub fn partial_velocities(
        &self,
        cx: &mut Context,
        p: Point,
    ) -> crate::Result<(Vec<Vector>, Vector)> {
        let v = self.velocity(cx, p)?;
        v.partials(cx, &self.independent)
    }

    /// Partial angular velocities of `f` with respect to the independent speeds, and
    /// the remainder (eqs. (31)-(34)).
    pub fn partial_angular_velocities(
        &self,
        cx: &mut Context,
        f: Frame,
    ) -> crate::Result<(Vec<Vector>, Vector)> {
        let w = self.angular_velocity(cx, f)?;
        w.partials(cx, &self.independent)
    }

    /// Kane's equations, full nonlinear: `Fr + Fr* = 0` for each independent speed,
    /// and the first-order form `M u' = f`.
    pub fn equations(&self, cx: &mut Context) -> Result<KaneEquations> {
        let rates = |s: Symbol| self.rate_of(s);
        let mut full = Kin::new(self.model, &rates, &self.dependent_pairs, true);
        let mut acc = Kin::new(self.model, &rates, &self.dependent_pairs, true);
        let (active, inertia) = generalized_forces(
            cx,
            self,
            &mut full,
            &mut acc,
            &Stage::IDENTITY,
            &self.independent,
            false,
        )?;
        let (mass, forcing) = self.first_order(cx, &active, &inertia)?;
        Ok(KaneEquations {
            speeds: self.independent.clone(),
            active,
            inertia,
            mass,
            forcing,
        })
    }

    /// Kane's equations of the auxiliary speeds (see [`Model::auxiliary_speed`]),
    /// full nonlinear, with the auxiliary speeds and their rates set to zero: one
    /// expression `Fr + Fr* = 0` per auxiliary speed, affine in the constraint forces'
    /// unknowns, to be solved for them (e.g. with [`Context::solve_affine`]).
    ///
    /// [`Model::auxiliary_speed`]: crate::mechanics::Model::auxiliary_speed
    pub fn auxiliary_equations(&self, cx: &mut Context) -> Result<Vec<Id>> {
        let aux: Vec<Symbol> = self.model.auxiliary.iter().map(|a| a.0).collect();
        let rates = |s: Symbol| self.rate_of(s);
        let mut full = Kin::new(self.model, &rates, &self.dependent_pairs, true);
        full.with_auxiliary = true;
        let mut acc = Kin::new(self.model, &rates, &self.dependent_pairs, true);
        acc.with_auxiliary = true;
        let (active, inertia) =
            generalized_forces(cx, self, &mut full, &mut acc, &Stage::IDENTITY, &aux, true)?;
        let mut zero = Vec::new();
        for &w in &aux {
            let z = cx.zero();
            zero.push((cx.sym(w), z));
            if let Some(d) = cx.derivative_symbol(w) {
                zero.push((cx.sym(d), z));
            }
        }
        let sums: Vec<Id> = active
            .iter()
            .zip(&inertia)
            .map(|(&a, &i)| cx.add(a, i))
            .collect();
        cx.subs_all(&sums, &zero)
    }

    /// Split `Fr + Fr* = 0` into `M u' = f`.
    pub(crate) fn first_order(
        &self,
        cx: &mut Context,
        active: &[Id],
        inertia: &[Id],
    ) -> Result<(Vec<Vec<Id>>, Vec<Id>)> {
        let accels = self.speed_derivatives(cx)?;
        let mut mass = Vec::with_capacity(active.len());
        let mut forcing = Vec::with_capacity(active.len());
        for (&fr, &fs) in active.iter().zip(inertia) {
            let (coeffs, rest) = cx.linear_coefficients(fs, &accels)?;
            mass.push(coeffs.into_iter().map(|c| cx.neg(c)).collect());
            forcing.push(cx.add(fr, rest));
        }
        Ok((mass, forcing))
    }

    /// The derivative symbols `u'` of the independent speeds, in their order.
    pub fn speed_derivatives(&self, cx: &mut Context) -> Result<Vec<Symbol>> {
        self.independent
            .iter()
            .map(|&u| {
                cx.derivative_symbol(u)
                    .ok_or_else(|| crate::Error::Internal {
                        what: "speed without a derivative symbol".into(),
                    })
            })
            .collect()
    }
}
