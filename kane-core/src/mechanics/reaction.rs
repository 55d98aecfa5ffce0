//! Constraint forces brought into evidence (Kane's method for non-contributing
//! forces): a force of unknown magnitude along a direction at a point, an auxiliary
//! speed that lets the body the point belongs to move along that direction, and the
//! auxiliary equations as the linear system `A(q) N = b(q, u, u', t)` for the
//! unknown magnitudes.

use super::model::PointVelocity;
use super::{Derivation, Model, Point, Vector};
use crate::{Context, Error, Id, Result, Role, Symbol};

/// The auxiliary equations of a model's constraint forces, solved for nothing yet:
/// `A N = b`, one row per constraint force, with `A` in the coordinates and `b` in
/// the coordinates, the independent speeds, their rates `u'` and the time.
#[derive(Clone, Debug)]
pub struct ConstraintForceSystem {
    /// The unknown magnitudes, in declaration order.
    pub unknowns: Vec<Symbol>,
    /// `A`: row `k` is the auxiliary equation of the `k`-th constraint force.
    pub coefficients: Vec<Vec<Id>>,
    /// `b`.
    pub rest: Vec<Id>,
}

impl Model {
    /// A constraint force of unknown magnitude `name` along `direction` at `point`:
    /// an auxiliary speed (named `name` with `_aux` appended) is added where the
    /// velocity of `point` is built, so that the body `point` is a material point of
    /// moves along `direction` (for a point declared `on` a frame, at the base point of
    /// its two-point theorem; otherwise at the point itself), and the force
    /// `name * direction` at `point` enters only that auxiliary equation (and those
    /// of the other constraint forces whose motion moves `point`). The magnitude is a
    /// symbol of role [`Role::Parameter`] that no derivation ever sees; solve for it
    /// with [`Derivation::constraint_force_system`].
    pub fn constraint_force_along(
        &mut self,
        cx: &mut Context,
        name: &str,
        point: Point,
        direction: Vector,
    ) -> Result<Symbol> {
        self.check_point(point)?;
        let aux_name = format!("{name}_aux");
        if cx.lookup(name).is_ok() || cx.lookup(&aux_name).is_ok() {
            return Err(Error::DuplicateName { name: name.into() });
        }
        let data = &self.points[point.0 as usize];
        let base = match (&data.velocity, &data.position) {
            (PointVelocity::OnFrame { .. }, Some((parent, _))) => *parent,
            _ => point,
        };
        self.auxiliary_speed(cx, &aux_name, base, direction.clone())?;
        let n = cx.symbol(name, Role::Parameter)?;
        let magnitude = cx.sym(n);
        let force = direction.scale(cx, magnitude);
        self.constraint_force(point, force)?;
        self.reactions.push(n);
        Ok(n)
    }

    /// The magnitudes declared with [`Model::constraint_force_along`], in order.
    pub fn constraint_force_unknowns(&self) -> &[Symbol] {
        &self.reactions
    }
}

impl Derivation<'_> {
    /// The auxiliary equations of the constraint forces declared with
    /// [`Model::constraint_force_along`], split as `A N = b` in their magnitudes.
    /// [`Error::NoConstraintForces`] when none is declared.
    pub fn constraint_force_system(&self, cx: &mut Context) -> Result<ConstraintForceSystem> {
        let unknowns = self.model.reactions.clone();
        if unknowns.is_empty() {
            return Err(Error::NoConstraintForces);
        }
        let equations = self.auxiliary_equations(cx)?;
        if equations.len() != unknowns.len() {
            return Err(Error::ShapeMismatch {
                expected: format!("{} auxiliary speeds", unknowns.len()),
                found: format!(
                    "{} (auxiliary speeds declared directly have no magnitude to solve for)",
                    equations.len()
                ),
            });
        }
        let mut coefficients = Vec::with_capacity(equations.len());
        let mut rest = Vec::with_capacity(equations.len());
        for &e in &equations {
            let (coeffs, r) = cx.linear_coefficients(e, &unknowns)?;
            coefficients.push(coeffs);
            rest.push(cx.neg(r));
        }
        Ok(ConstraintForceSystem {
            unknowns,
            coefficients,
            rest,
        })
    }
}
