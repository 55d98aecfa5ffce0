//! Forms of the linear equations: the state coordinates, integrated constraint
//! relations (eq. (88) to (89) of Tu 2020) and the dependent coordinates they
//! eliminate (eq. (90)), the first-order form, the second-order form
//! `M q'' + C q' + K q = 0`, and the state matrix.

use super::Linear;
use crate::{Context, Error, Id, Result, Symbol};

/// Linear equations reduced to a state: `q_s' = T u + R q_s`,
/// `M u' + C u + K q_s = 0`.
#[derive(Clone, Debug)]
pub struct LinearForms {
    /// The independent speeds.
    pub speeds: Vec<Symbol>,
    /// The coordinates in the state, in declaration order.
    pub coordinates: Vec<Symbol>,
    /// Coordinates eliminated by integrating their linearised rate relation:
    /// `q = expr` in the state coordinates (e.g. roll `phi = lambda*y/a`).
    pub integrated: Vec<(Symbol, Id)>,
    /// Small coordinates that do not enter the equations (cyclic), left out.
    pub ignorable: Vec<Symbol>,
    /// `M`: speeds x speeds.
    pub mass: Vec<Vec<Id>>,
    /// `C`: speeds x speeds.
    pub damping: Vec<Vec<Id>>,
    /// `K`: speeds x state coordinates.
    pub stiffness: Vec<Vec<Id>>,
    /// `T`: state coordinates x speeds.
    pub rates_speeds: Vec<Vec<Id>>,
    /// `R`: state coordinates x state coordinates (nonzero only for nonholonomic
    /// coordinates whose rate involves other coordinates).
    pub rates_coordinates: Vec<Vec<Id>>,
    /// The second-order form, when every speed is (to first order) a multiple of one
    /// coordinate's rate and no other coordinate remains in the state.
    pub second_order: Option<SecondOrder>,
}

/// `M q'' + C q' + K q = 0`.
#[derive(Clone, Debug)]
pub struct SecondOrder {
    /// One coordinate per independent speed, in speed order.
    pub coordinates: Vec<Symbol>,
    /// Mass matrix.
    pub mass: Vec<Vec<Id>>,
    /// Damping (and gyroscopic) matrix.
    pub damping: Vec<Vec<Id>>,
    /// Stiffness matrix.
    pub stiffness: Vec<Vec<Id>>,
}

/// The linearised rate of one coordinate split as `T u + R q + rest`.
struct RateRow {
    speeds: Vec<Id>,
    coords: Vec<Id>,
    rest: Id,
}

impl Linear {
    /// Reduce to a state: find for each speed the coordinate whose rate it is, keep
    /// the coordinates the equations involve, integrate the rate relations of the
    /// others where they are integrable (no coordinate terms, only rates of state
    /// coordinates) and eliminate them, and form the second-order equations when
    /// possible.
    pub fn forms(&self, cx: &mut Context) -> Result<LinearForms> {
        let q = &self.coordinates;
        let n = self.speeds.len();
        let mut rows: Vec<RateRow> = Vec::with_capacity(q.len());
        for &c in q {
            let rate = self
                .kinematic
                .iter()
                .find(|(s, _)| *s == c)
                .map(|p| p.1)
                .ok_or_else(|| Error::Internal {
                    what: format!("no kinematic equation for {}", cx.name(c)),
                })?;
            let mut vars = self.speeds.clone();
            vars.extend_from_slice(q);
            let (coeffs, rest) = cx.linear_coefficients(rate, &vars)?;
            rows.push(RateRow {
                speeds: coeffs[..n].to_vec(),
                coords: coeffs[n..].to_vec(),
                rest,
            });
        }
        // The coordinate whose rate each speed is: q' = c u_j.
        let mut primary: Vec<Option<(usize, Id)>> = vec![None; n];
        for (k, row) in rows.iter().enumerate() {
            if !cx.is_zero(row.rest) || row.coords.iter().any(|&x| !cx.is_zero(x)) {
                continue;
            }
            let nz: Vec<usize> = (0..n).filter(|&j| !cx.is_zero(row.speeds[j])).collect();
            if let [j] = nz[..]
                && primary[j].is_none()
            {
                primary[j] = Some((k, row.speeds[j]));
            }
        }
        let is_primary = |k: usize| primary.iter().any(|p| p.is_some_and(|(i, _)| i == k));
        let mut stiffness = self.stiffness.clone();
        let mut integrated: Vec<(Symbol, Id)> = Vec::new();
        let mut eliminated = vec![false; q.len()];
        loop {
            let state = state_set(cx, &stiffness, &rows, &eliminated);
            let mut changed = false;
            for k in 0..q.len() {
                if !state[k] || is_primary(k) || eliminated[k] {
                    continue;
                }
                let row = &rows[k];
                if !cx.is_zero(row.rest) || row.coords.iter().any(|&x| !cx.is_zero(x)) {
                    continue;
                }
                let mut parts: Vec<(usize, Id)> = Vec::new();
                let mut integrable = true;
                for (&t, prim) in row.speeds.iter().zip(&primary) {
                    if cx.is_zero(t) {
                        continue;
                    }
                    match *prim {
                        Some((p, c)) => parts.push((p, cx.div(t, c)?)),
                        None => {
                            integrable = false;
                            break;
                        }
                    }
                }
                if !integrable {
                    continue;
                }
                // q_k = sum f * q_p: move K's column k onto the primaries.
                for rowk in stiffness.iter_mut() {
                    let col = rowk[k];
                    if cx.is_zero(col) {
                        continue;
                    }
                    for &(p, f) in &parts {
                        let t = cx.mul(col, f);
                        rowk[p] = cx.add(rowk[p], t);
                    }
                    rowk[k] = cx.zero();
                }
                let terms: Vec<Id> = parts
                    .iter()
                    .map(|&(p, f)| {
                        let x = cx.sym(q[p]);
                        cx.mul(f, x)
                    })
                    .collect();
                let rel = cx.sum(terms);
                integrated.push((q[k], rel));
                eliminated[k] = true;
                changed = true;
            }
            if !changed {
                break;
            }
        }
        let state = state_set(cx, &stiffness, &rows, &eliminated);
        let idx: Vec<usize> = (0..q.len()).filter(|&k| state[k]).collect();
        let coordinates: Vec<Symbol> = idx.iter().map(|&k| q[k]).collect();
        let ignorable: Vec<Symbol> = (0..q.len())
            .filter(|&k| !state[k] && !eliminated[k])
            .map(|k| q[k])
            .collect();
        for &k in &idx {
            if !cx.is_zero(rows[k].rest) {
                return Err(Error::NotEquilibrium {
                    equation: format!("{}'", cx.name(q[k])),
                    residual: cx.to_text_short(rows[k].rest),
                });
            }
        }
        let k_red: Vec<Vec<Id>> = stiffness
            .iter()
            .map(|r| idx.iter().map(|&k| r[k]).collect())
            .collect();
        let t_red: Vec<Vec<Id>> = idx.iter().map(|&k| rows[k].speeds.clone()).collect();
        let r_red: Vec<Vec<Id>> = idx
            .iter()
            .map(|&k| idx.iter().map(|&j| rows[k].coords[j]).collect())
            .collect();
        let second_order = second_order(cx, self, &primary, &idx, &stiffness, q)?;
        Ok(LinearForms {
            speeds: self.speeds.clone(),
            coordinates,
            integrated,
            ignorable,
            mass: self.mass.clone(),
            damping: self.damping.clone(),
            stiffness: k_red,
            rates_speeds: t_red,
            rates_coordinates: r_red,
            second_order,
        })
    }
}

/// Coordinates the reduced equations involve: nonzero stiffness columns, closed under
/// the coordinate terms of their rates.
fn state_set(cx: &Context, k: &[Vec<Id>], rows: &[RateRow], eliminated: &[bool]) -> Vec<bool> {
    let m = rows.len();
    let mut in_state: Vec<bool> = (0..m)
        .map(|c| !eliminated[c] && k.iter().any(|r| !cx.is_zero(r[c])))
        .collect();
    loop {
        let mut changed = false;
        for c in 0..m {
            if !in_state[c] {
                continue;
            }
            for j in 0..m {
                if !in_state[j] && !eliminated[j] && !cx.is_zero(rows[c].coords[j]) {
                    in_state[j] = true;
                    changed = true;
                }
            }
        }
        if !changed {
            return in_state;
        }
    }
}

fn second_order(
    cx: &mut Context,
    lin: &Linear,
    primary: &[Option<(usize, Id)>],
    state: &[usize],
    stiffness: &[Vec<Id>],
    q: &[Symbol],
) -> Result<Option<SecondOrder>> {
    let Some(prim): Option<Vec<(usize, Id)>> = primary.iter().copied().collect() else {
        return Ok(None);
    };
    if state.iter().any(|k| !prim.iter().any(|(p, _)| p == k)) {
        return Ok(None);
    }
    // u_j = q_p' / c_j: columns of M and C divided by c_j.
    let scale = |cx: &mut Context, m: &[Vec<Id>]| -> Result<Vec<Vec<Id>>> {
        m.iter()
            .map(|row| {
                row.iter()
                    .zip(&prim)
                    .map(|(&x, &(_, c))| cx.div(x, c))
                    .collect::<Result<Vec<_>>>()
            })
            .collect()
    };
    let mass = scale(cx, &lin.mass)?;
    let damping = scale(cx, &lin.damping)?;
    let stiff: Vec<Vec<Id>> = stiffness
        .iter()
        .map(|row| prim.iter().map(|&(p, _)| row[p]).collect())
        .collect();
    Ok(Some(SecondOrder {
        coordinates: prim.iter().map(|&(p, _)| q[p]).collect(),
        mass,
        damping,
        stiffness: stiff,
    }))
}
