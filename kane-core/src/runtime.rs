//! What generated code calls at run time: input checks, result checks and the solve
//! by the mass matrix, defined once here so the generated functions and the library
//! API report the same typed errors. Allocation-free: fixed-size arrays only.

use crate::{Error, Result};

/// A mass matrix whose reciprocal condition estimate (see [`solve_mass`]) is below
/// this is singular for the nonlinear right-hand side.
pub const RCOND_MIN: f64 = 1e-13;

/// Error unless every entry of the state `x` is finite, naming the first that is not
/// by `names` (one pass with no branch per entry when all are finite).
pub fn check_state(names: &[&str], x: &[f64]) -> Result<()> {
    if x.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Ok(());
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::NotFiniteInput {
            name: names.get(i).copied().unwrap_or("x").to_string(),
            value: x[i],
        }),
        None => Ok(()),
    }
}

/// Error unless every `(name, value)` is finite.
pub fn check_inputs(inputs: &[(&str, f64)]) -> Result<()> {
    // One branch for the common case (the loop below names the first bad one).
    if inputs.iter().fold(true, |ok, p| ok & p.1.is_finite()) {
        return Ok(());
    }
    for &(name, value) in inputs {
        if !value.is_finite() {
            return Err(Error::NotFiniteInput {
                name: name.to_string(),
                value,
            });
        }
    }
    Ok(())
}

/// Error unless every entry of a `rows x cols` matrix, stored column-major as
/// nalgebra stores it, is finite: the error names the entry by its row and column
/// names and gives the inputs.
pub fn check_matrix(
    what: &str,
    entries: &[f64],
    rows: &[&str],
    cols: &[&str],
    inputs: &[(&str, f64)],
) -> Result<()> {
    let n = rows.len().max(1);
    for (k, v) in entries.iter().enumerate() {
        if !v.is_finite() {
            let (i, j) = (k % n, k / n);
            return Err(Error::NotFiniteResult {
                what: format!(
                    "{what}[{i}][{j}] (row `{}`, column `{}`) is {v} at {}",
                    rows.get(i).unwrap_or(&"?"),
                    cols.get(j).unwrap_or(&"?"),
                    inputs_text(inputs)
                ),
            });
        }
    }
    Ok(())
}

fn inputs_text(inputs: &[(&str, f64)]) -> String {
    if inputs.is_empty() {
        return "these parameters".into();
    }
    inputs
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The zero pivots of a diagonal mass matrix, as the singular-system error naming
/// the speeds whose `u'` they multiply (the rank is the number of nonzero pivots).
pub fn check_pivots(pivots: &[f64], accelerations: &[&str]) -> Result<()> {
    if !pivots.contains(&0.0) {
        return Ok(());
    }
    let zero: Vec<String> = pivots
        .iter()
        .zip(accelerations)
        .filter(|(p, _)| **p == 0.0)
        .map(|(_, a)| (*a).to_string())
        .collect();
    Err(Error::SingularSystem {
        rank: pivots.len() - zero.len(),
        unknowns: zero,
    })
}

/// A mass matrix factored for solving: rows and columns equilibrated by powers of
/// two, then LU with partial pivoting, all on the stack.
pub struct Factored<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
    rows: [f64; N],
    cols: [f64; N],
    /// The reciprocal condition estimate: smallest pivot over largest.
    pub rcond: f64,
}

impl<const N: usize> Factored<N> {
    /// Factor a mass matrix given by its columns (`m[j][i]` is row `i` of column `j`,
    /// nalgebra's storage). `None` for a zero row or column or a non-finite entry;
    /// otherwise the factors with their reciprocal condition estimate (which may be
    /// tiny: the caller compares it with its bound).
    pub fn new(m: &[[f64; N]; N]) -> Option<Self> {
        let mut rows = [1.0f64; N];
        for (i, ri) in rows.iter_mut().enumerate() {
            let big = (0..N).fold(0.0f64, |a, j| a.max(m[j][i].abs()));
            if !(big > 0.0 && big.is_finite()) {
                return None;
            }
            *ri = pow2_recip(big);
        }
        let mut cols = [1.0f64; N];
        for (j, cj) in cols.iter_mut().enumerate() {
            let big = (0..N).fold(0.0f64, |a, i| a.max((m[j][i] * rows[i]).abs()));
            if !(big > 0.0 && big.is_finite()) {
                return None;
            }
            *cj = pow2_recip(big);
        }
        let mut lu = [[0.0f64; N]; N];
        for (i, row) in lu.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = rows[i] * m[j][i] * cols[j];
            }
        }
        let mut perm = [0usize; N];
        for (k, p) in perm.iter_mut().enumerate() {
            *p = k;
        }
        let (mut smallest, mut largest) = (f64::INFINITY, 0.0f64);
        for k in 0..N {
            let p = (k..N)
                .max_by(|&x, &y| lu[x][k].abs().total_cmp(&lu[y][k].abs()))
                .unwrap_or(k);
            lu.swap(k, p);
            perm.swap(k, p);
            let pivot = lu[k][k];
            if !pivot.is_finite() {
                return None;
            }
            smallest = smallest.min(pivot.abs());
            largest = largest.max(pivot.abs());
            if pivot == 0.0 {
                continue;
            }
            let pivot_row = lu[k];
            for row in lu.iter_mut().skip(k + 1) {
                let l = row[k] / pivot;
                row[k] = l;
                if l != 0.0 {
                    for (x, p) in row.iter_mut().zip(pivot_row).skip(k + 1) {
                        *x -= l * p;
                    }
                }
            }
        }
        let rcond = if largest > 0.0 {
            smallest / largest
        } else {
            0.0
        };
        Some(Factored {
            lu,
            perm,
            rows,
            cols,
            rcond,
        })
    }

    /// Solve `M x = b` in place (`b` becomes `x`); only for a factor whose `rcond` is
    /// not zero.
    pub fn solve(&self, b: &mut [f64; N]) {
        let mut y = [0.0f64; N];
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = b[self.perm[i]] * self.rows[self.perm[i]];
        }
        for i in 0..N {
            for j in 0..i {
                y[i] -= self.lu[i][j] * y[j];
            }
        }
        for i in (0..N).rev() {
            for j in i + 1..N {
                y[i] -= self.lu[i][j] * y[j];
            }
            y[i] /= self.lu[i][i];
        }
        for (j, bj) in b.iter_mut().enumerate() {
            *bj = y[j] * self.cols[j];
        }
    }
}

/// `(name, value)` pairs, owned, for an error.
fn named(names: &[&str], values: &[f64]) -> Vec<(String, f64)> {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| ((*n).to_string(), *v))
        .collect()
}

/// Factor `m` (by its columns) and solve for every column of `cols` in place, or the
/// error `fail` makes of the reciprocal condition estimate (zero for a zero row or
/// column or a non-finite entry) when it is below [`RCOND_MIN`].
fn factor_and_solve<const N: usize, const K: usize>(
    m: &[[f64; N]; N],
    cols: &mut [[f64; N]; K],
    fail: impl Fn(f64) -> Error,
) -> Result<()> {
    let lu = Factored::new(m).ok_or_else(|| fail(0.0))?;
    if lu.rcond.is_nan() || lu.rcond < RCOND_MIN {
        return Err(fail(lu.rcond));
    }
    for col in cols.iter_mut() {
        lu.solve(col);
    }
    Ok(())
}

/// Solve `M a = f` in place (`f` becomes `a`) for a mass matrix given by its columns
/// (see [`Factored::new`]). A reciprocal condition estimate below [`RCOND_MIN`] (or a
/// zero row or column, or a non-finite entry) is [`Error::SingularMass`], with the
/// state by name.
pub fn solve_mass<const N: usize>(
    m: &[[f64; N]; N],
    f: &mut [f64; N],
    state_names: &[&str],
    state: &[f64],
) -> Result<()> {
    factor_and_solve(m, std::array::from_mut(f), |rcond| Error::SingularMass {
        rcond,
        state: named(state_names, state),
    })
}

/// `M^-1 B` in place for the columns of `B` (`b[j]` is column `j`), with the same
/// factorisation and bound as [`solve_mass`]; `inputs` name the parameters in the
/// error.
pub fn solve_columns<const N: usize, const K: usize>(
    m: &[[f64; N]; N],
    b: &mut [[f64; N]; K],
    inputs: &[(&str, f64)],
) -> Result<()> {
    factor_and_solve(m, b, |rcond| Error::SingularMass {
        rcond,
        state: inputs.iter().map(|(n, v)| ((*n).to_string(), *v)).collect(),
    })
}

/// Solve `A N = b` for the constraint forces in place (`b` is column 0 of `rhs`
/// and becomes `N`), and with the same factors the further columns of `rhs` (the
/// right sides of their derivatives): `A` given by its columns as for
/// [`Factored::new`]. A reciprocal condition estimate below [`RCOND_MIN`] is
/// [`Error::SingularConstraintForces`], with the state by name.
pub fn solve_constraint_forces<const K: usize, const C: usize>(
    a: &[[f64; K]; K],
    rhs: &mut [[f64; K]; C],
    state_names: &[&str],
    state: &[f64],
) -> Result<()> {
    factor_and_solve(a, rhs, |rcond| Error::SingularConstraintForces {
        rcond,
        state: named(state_names, state),
    })
}

/// `2^-e` for the power of two `2^e` nearest above `x > 0` (`x` itself when it is
/// one), read off the bits of a normal `x` (no logarithm: the equilibration of a
/// small mass matrix costs a few nanoseconds per row).
fn pow2_recip(x: f64) -> f64 {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    if biased == 0 || biased == 0x7ff {
        // Subnormal (a non-finite `x` is refused by the callers before).
        return (-x.log2().ceil()).exp2();
    }
    let e = biased - 1023 + i64::from(bits & ((1u64 << 52) - 1) != 0);
    let r = 1023 - e;
    if (1..0x7ff).contains(&r) {
        f64::from_bits((r as u64) << 52)
    } else {
        (-(e as f64)).exp2()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow2_recip_scales_into_half_to_one() {
        let mut x = 1.0e-300_f64;
        while x < 1.0e300 {
            for y in [x, x * 1.0000001, x * 1.5, x * 1.9999999] {
                let p = pow2_recip(y);
                assert_eq!(
                    p.to_bits() & ((1u64 << 52) - 1),
                    0,
                    "a power of two for {y}"
                );
                let s = p * y;
                assert!(s > 0.5 && s <= 1.0, "{y}: {s}");
            }
            x *= 2.0;
        }
        assert_eq!(pow2_recip(1.0), 1.0);
        assert_eq!(pow2_recip(4.0), 0.25);
        assert_eq!(pow2_recip(5.0), 0.125);
        let sub = f64::MIN_POSITIVE / 8.0;
        assert!(pow2_recip(sub) * sub > 0.5);
    }

    #[test]
    fn solves_and_refuses_singular_mass_matrices() {
        // M = [[4, 1], [2, 3]] (columns [4, 2], [1, 3]); M a = [6, 8] has a = [1, 2].
        let m = [[4.0, 2.0], [1.0, 3.0]];
        let mut f = [6.0, 8.0];
        solve_mass(&m, &mut f, &["q", "u"], &[0.1, 0.2]).unwrap();
        assert!(
            (f[0] - 1.0).abs() < 1e-14 && (f[1] - 2.0).abs() < 1e-14,
            "{f:?}"
        );
        // Badly scaled but regular: diag(1e-8, 1e8).
        let m = [[1e-8, 0.0], [0.0, 1e8]];
        let mut f = [1e-8, 1e8];
        solve_mass(&m, &mut f, &[], &[]).unwrap();
        assert!((f[0] - 1.0).abs() < 1e-14 && (f[1] - 1.0).abs() < 1e-14);
        // Singular: proportional columns.
        let m = [[1.0, 2.0], [2.0, 4.0]];
        let mut f = [1.0, 1.0];
        match solve_mass(&m, &mut f, &["q"], &[0.5]) {
            Err(Error::SingularMass { state, .. }) => assert_eq!(state, [("q".into(), 0.5)]),
            other => panic!("{other:?}"),
        }
        let m = [[f64::NAN, 0.0], [0.0, 1.0]];
        assert!(solve_mass(&m, &mut [1.0, 1.0], &[], &[]).is_err());
        // Several right-hand sides: M^-1 [e1 e2] is the inverse.
        let m = [[4.0, 2.0], [1.0, 3.0]];
        let mut b = [[1.0, 0.0], [0.0, 1.0]];
        solve_columns(&m, &mut b, &[]).unwrap();
        // inv([[4, 1], [2, 3]]) = [[0.3, -0.1], [-0.2, 0.4]], by columns.
        let want = [[0.3, -0.2], [-0.1, 0.4]];
        for (c, w) in b.iter().zip(want) {
            for (x, y) in c.iter().zip(w) {
                assert!((x - y).abs() < 1e-15, "{b:?}");
            }
        }
        // A random 4x4 against its product.
        let m = [
            [2.0, 0.3, -1.0, 0.5],
            [0.1, 3.0, 0.2, -0.4],
            [0.7, -0.2, 1.5, 0.3],
            [0.0, 0.9, -0.3, 2.2],
        ];
        let x = [0.5, -1.25, 2.0, 0.75];
        let mut f = [0.0; 4];
        for (i, fi) in f.iter_mut().enumerate() {
            *fi = (0..4).map(|j| m[j][i] * x[j]).sum();
        }
        solve_mass(&m, &mut f, &[], &[]).unwrap();
        for (a, b) in f.iter().zip(x) {
            assert!((a - b).abs() < 1e-13, "{f:?}");
        }
    }

    #[test]
    fn checks_name_what_is_not_finite() {
        assert!(check_inputs(&[("a", 1.0), ("b", 2.0)]).is_ok());
        match check_inputs(&[("a", 1.0), ("m", f64::NAN)]) {
            Err(Error::NotFiniteInput { name, .. }) => assert_eq!(name, "m"),
            other => panic!("{other:?}"),
        }
        // Column-major 2x2: entry (1, 0) is the second element.
        let e = check_matrix(
            "A",
            &[1.0, f64::INFINITY, 0.0, 1.0],
            &["y", "u"],
            &["y", "u"],
            &[("speed", 0.0)],
        )
        .expect_err("an infinity");
        assert!(
            e.to_string().contains("A[1][0] (row `u`, column `y`)"),
            "{e}"
        );
        assert!(e.to_string().contains("speed = 0"), "{e}");
        match check_pivots(&[2.0, 0.0], &["u3'", "u5'"]) {
            Err(Error::SingularSystem { unknowns, rank }) => {
                assert_eq!((unknowns, rank), (vec!["u5'".to_string()], 1));
            }
            other => panic!("{other:?}"),
        }
    }
}
