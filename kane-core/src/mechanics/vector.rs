//! Vectors with measure numbers in any frames: `v = sum over frames F of c_F . f`.

use super::{Frame, Frames};
use crate::{Context, Id, Result, Symbol};
use std::collections::BTreeMap;

/// An operation on the three measure numbers of one part of a vector.
pub type ComponentMap<'a> = dyn FnMut(&mut Context, &[Id]) -> Result<Vec<Id>> + 'a;

/// A vector as components in one or more frames, kept per frame until expressed.
/// Frames with all-zero components are not stored; the zero vector stores none.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Vector {
    parts: BTreeMap<Frame, [Id; 3]>,
}

impl Vector {
    /// The zero vector.
    pub fn zero() -> Self {
        Vector::default()
    }

    /// `c[0] f1 + c[1] f2 + c[2] f3`.
    pub fn new(frame: Frame, c: [Id; 3]) -> Self {
        let mut v = Vector::default();
        v.parts.insert(frame, c);
        v
    }

    /// The frames this vector has components in, in handle order.
    pub fn frames(&self) -> impl Iterator<Item = Frame> + '_ {
        self.parts.keys().copied()
    }

    /// The stored parts: each frame with its measure numbers, in frame order.
    pub fn parts(&self) -> impl Iterator<Item = (Frame, [Id; 3])> + '_ {
        self.parts.iter().map(|(f, c)| (*f, *c))
    }

    /// Apply `op` to the measure numbers of every part (all three at once, so one
    /// memo can serve them), e.g. truncation or expansion.
    pub fn map(&self, cx: &mut Context, op: &mut ComponentMap<'_>) -> Result<Vector> {
        let mut out = Vector::zero();
        for (&f, c) in &self.parts {
            let n = op(cx, c)?;
            if n.len() != 3 {
                return Err(crate::Error::Internal {
                    what: "vector map returned a wrong number of components".into(),
                });
            }
            out.insert(cx, f, [n[0], n[1], n[2]]);
        }
        Ok(out)
    }

    /// True when no components are stored (the zero vector in canonical form).
    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }

    fn insert(&mut self, cx: &mut Context, f: Frame, c: [Id; 3]) {
        let entry = self.parts.entry(f).or_insert([cx.zero(); 3]);
        for i in 0..3 {
            entry[i] = cx.add(entry[i], c[i]);
        }
        if entry.iter().all(|&e| cx.is_zero(e)) {
            self.parts.remove(&f);
        }
    }

    /// `self + other`.
    pub fn add(&self, cx: &mut Context, other: &Vector) -> Vector {
        let mut out = self.clone();
        for (&f, &c) in &other.parts {
            out.insert(cx, f, c);
        }
        out
    }

    /// `self - other`.
    pub fn sub(&self, cx: &mut Context, other: &Vector) -> Vector {
        let m1 = cx.int(-1);
        let neg = other.scale(cx, m1);
        self.add(cx, &neg)
    }

    /// `k * self` for a scalar expression `k`.
    pub fn scale(&self, cx: &mut Context, k: Id) -> Vector {
        let mut out = Vector::zero();
        for (&f, c) in &self.parts {
            let c = c.map(|x| cx.mul(k, x));
            out.insert(cx, f, c);
        }
        out
    }

    /// The measure numbers in `frame`.
    pub fn express_in(&self, cx: &mut Context, frames: &Frames, frame: Frame) -> Result<[Id; 3]> {
        frames.check(frame)?;
        let mut acc = [cx.zero(); 3];
        for (&f, &c) in &self.parts {
            let t = frames.transform(cx, c, f, frame)?;
            for i in 0..3 {
                acc[i] = cx.add(acc[i], t[i]);
            }
        }
        Ok(acc)
    }

    /// The same vector with all its components in `frame`.
    pub fn in_frame(&self, cx: &mut Context, frames: &Frames, frame: Frame) -> Result<Vector> {
        let c = self.express_in(cx, frames, frame)?;
        let mut v = Vector::zero();
        v.insert(cx, frame, c);
        Ok(v)
    }

    /// A frame to work in: the first frame of `self`, else of `other`, else Newtonian.
    fn work_frame(&self, other: &Vector, frames: &Frames) -> Frame {
        self.frames()
            .next()
            .or_else(|| other.frames().next())
            .unwrap_or(frames.newtonian())
    }

    /// Scalar product.
    pub fn dot(&self, cx: &mut Context, frames: &Frames, other: &Vector) -> Result<Id> {
        let f = self.work_frame(other, frames);
        let a = self.express_in(cx, frames, f)?;
        let b = other.express_in(cx, frames, f)?;
        let parts: Vec<Id> = (0..3).map(|i| cx.mul(a[i], b[i])).collect();
        Ok(cx.sum(parts))
    }

    /// Vector product, with components in the first frame of `self`.
    pub fn cross(&self, cx: &mut Context, frames: &Frames, other: &Vector) -> Result<Vector> {
        let f = self.work_frame(other, frames);
        let a = self.express_in(cx, frames, f)?;
        let b = other.express_in(cx, frames, f)?;
        let comp = |cx: &mut Context, i: usize, j: usize| {
            let p = cx.mul(a[i], b[j]);
            let q = cx.mul(a[j], b[i]);
            cx.sub(p, q)
        };
        let c = [comp(cx, 1, 2), comp(cx, 2, 0), comp(cx, 0, 1)];
        let mut v = Vector::zero();
        v.insert(cx, f, c);
        Ok(v)
    }

    /// Partial vectors with respect to generalised speeds: for a vector affine in the
    /// speeds, `v = sum_r partial[r] * u_r + remainder` (Kane's partial velocities and
    /// partial angular velocities, eqs. (31) and (35) of the paper). An error names a
    /// term that is not linear in the speeds.
    pub fn partials(&self, cx: &mut Context, speeds: &[Symbol]) -> Result<(Vec<Vector>, Vector)> {
        let mut partials = vec![Vector::zero(); speeds.len()];
        let mut rest = Vector::zero();
        for (&f, c) in &self.parts {
            let mut pc = vec![[cx.zero(); 3]; speeds.len()];
            let mut rc = [cx.zero(); 3];
            for (i, &ci) in c.iter().enumerate() {
                let (coeffs, r) = cx.linear_coefficients(ci, speeds)?;
                for (k, co) in coeffs.into_iter().enumerate() {
                    pc[k][i] = co;
                }
                rc[i] = r;
            }
            for (k, comps) in pc.into_iter().enumerate() {
                partials[k].insert(cx, f, comps);
            }
            rest.insert(cx, f, rc);
        }
        Ok((partials, rest))
    }

    /// Substitute in every measure number (e.g. dependent speeds by their solution).
    pub fn subs(&self, cx: &mut Context, pairs: &[(Id, Id)]) -> Result<Vector> {
        let mut out = Vector::zero();
        for (&f, c) in &self.parts {
            let n = cx.subs_all(c, pairs)?;
            out.insert(cx, f, [n[0], n[1], n[2]]);
        }
        Ok(out)
    }

    /// Magnitude `sqrt(v . v)`.
    pub fn magnitude(&self, cx: &mut Context, frames: &Frames) -> Result<Id> {
        let d = self.dot(cx, frames, self)?;
        cx.sqrt(d)
    }

    /// Time derivative in `frame`: for each part in frame `F`, the derivative of its
    /// measure numbers plus `w_F/frame x part` (the transport theorem).
    pub fn dt(
        &self,
        cx: &mut Context,
        frames: &Frames,
        frame: Frame,
        rates: &dyn Fn(Symbol) -> Option<Id>,
    ) -> Result<Vector> {
        frames.check(frame)?;
        let mut out = Vector::zero();
        for (&f, &c) in &self.parts {
            let d = cx.time_derivative(&c, rates)?;
            out.insert(cx, f, [d[0], d[1], d[2]]);
            let w = frames.angular_velocity(cx, f, frame, rates)?;
            if !w.is_zero() {
                let part = Vector::new(f, c);
                let t = w.cross(cx, frames, &part)?;
                out = out.add(cx, &t);
            }
        }
        Ok(out)
    }
}
