//! State matrices of linear(ised) equations of motion.

use nalgebra::linalg::LU;
use nalgebra::{DMatrix, Dyn};

use super::check;
use super::error::{AnalysisError, Result};

/// A mass matrix counts as singular when the smallest LU pivot of its equilibrated
/// form is below this many times `n * f64::EPSILON`.
const PIVOT_FACTOR: f64 = 16.0;

/// A mass matrix ready to solve with: `R M C = L U` with diagonal `R`, `C` of powers of
/// two that make every row and then every column of `R M C` have largest entry in
/// `[0.5, 2]` (so that the singularity test does not depend on the units of the
/// coordinates: `diag(1e-8, 1e8)` is regular).
struct Mass {
    rows: Vec<f64>,
    cols: Vec<f64>,
    lu: LU<f64, Dyn, Dyn>,
}

impl Mass {
    fn new(m: &DMatrix<f64>) -> Result<Mass> {
        let n = check::square(m, "mass matrix M")?;
        check::finite(m, "mass matrix M")?;
        let singular = AnalysisError::SingularMassMatrix {
            size: n,
            pivot_ratio: 0.0,
        };
        let rows: Vec<f64> = (0..n)
            .map(|i| m.row(i).iter().fold(0.0_f64, |x, y| x.max(y.abs())))
            .map(|big| (big > 0.0).then(|| 1.0 / check::pow2_near(big)))
            .collect::<Option<_>>()
            .ok_or(singular.clone())?;
        let mut e = DMatrix::from_fn(n, n, |i, j| m[(i, j)] * rows[i]);
        let cols: Vec<f64> = (0..n)
            .map(|j| e.column(j).iter().fold(0.0_f64, |x, y| x.max(y.abs())))
            .map(|big| (big > 0.0).then(|| 1.0 / check::pow2_near(big)))
            .collect::<Option<_>>()
            .ok_or(singular)?;
        for (j, c) in cols.iter().enumerate() {
            e.column_mut(j).scale_mut(*c);
        }
        let scale = check::max_abs(&e);
        let lu = e.lu();
        let min_pivot = (0..n)
            .map(|i| lu.lu_internal()[(i, i)].abs())
            .fold(f64::INFINITY, f64::min);
        let pivot_ratio = min_pivot / scale;
        if pivot_ratio.is_nan() || pivot_ratio <= PIVOT_FACTOR * n as f64 * f64::EPSILON {
            return Err(AnalysisError::SingularMassMatrix {
                size: n,
                pivot_ratio,
            });
        }
        Ok(Mass { rows, cols, lu })
    }

    /// `M^-1 B = C (R M C)^-1 R B`, with overflow reported.
    fn solve(&self, mut b: DMatrix<f64>, what: &str) -> Result<DMatrix<f64>> {
        let n = self.rows.len();
        for (i, r) in self.rows.iter().enumerate() {
            b.row_mut(i).scale_mut(*r);
        }
        let mut x = self.lu.solve(&b).ok_or(AnalysisError::SingularMassMatrix {
            size: n,
            pivot_ratio: 0.0,
        })?;
        for (i, c) in self.cols.iter().enumerate() {
            x.row_mut(i).scale_mut(*c);
        }
        check::finite(&x, what)?;
        Ok(x)
    }
}

/// The `2n x 2n` state matrix
///
/// ```text
/// A = [    0         I    ]
///     [ -M^-1 K   -M^-1 C ]
/// ```
///
/// of `M q'' + C q' + K q = 0` (all `n x n`), for the state `x = (q, q')`.
///
/// `M` is equilibrated (rows, then columns, scaled by powers of two to largest entry
/// about 1, so that the units of the coordinates do not matter), factored by LU with
/// partial pivoting, and rejected as [`AnalysisError::SingularMassMatrix`] when the
/// smallest pivot is below `16 n ε` times the largest entry (a relative test, not a
/// test for an exact zero).
///
/// ```
/// use kane_core::analysis::{DMatrix, state_matrix_second_order};
/// let m = DMatrix::from_row_slice(1, 1, &[2.0]);
/// let c = DMatrix::from_row_slice(1, 1, &[0.4]);
/// let k = DMatrix::from_row_slice(1, 1, &[8.0]);
/// let a = state_matrix_second_order(&m, &c, &k).unwrap();
/// assert_eq!(a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.2]));
/// ```
pub fn state_matrix_second_order(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let n = check::square(m, "mass matrix M")?;
    let identity = DMatrix::identity(n, n);
    state_matrix_kinematic(&identity, m, c, k)
}

/// The `2n x 2n` state matrix
///
/// ```text
/// A = [    0         T    ]
///     [ -M^-1 K   -M^-1 C ]
/// ```
///
/// of the kinematic and dynamic equations `q' = T u`, `M u' + C u + K q = 0`, for the
/// state `x = (q, u)`: the form Kane's method gives when the generalised speeds `u` are
/// not the coordinate rates. `T` must be square `n x n` (as many speeds as coordinates;
/// with nonholonomic constraints, eliminate the dependent speeds first so that `u` holds
/// the independent ones and `q` the coordinates they drive). `M` as in
/// [`state_matrix_second_order`].
pub fn state_matrix_kinematic(
    t: &DMatrix<f64>,
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let n = check::square(m, "mass matrix M")?;
    check::shape(c, n, n, "damping matrix C")?;
    check::shape(k, n, n, "stiffness matrix K")?;
    check::shape(t, n, n, "kinematic matrix T")?;
    check::finite(c, "damping matrix C")?;
    check::finite(k, "stiffness matrix K")?;
    check::finite(t, "kinematic matrix T")?;
    let mut rhs = DMatrix::zeros(n, 2 * n);
    rhs.view_mut((0, 0), (n, n)).copy_from(k);
    rhs.view_mut((0, n), (n, n)).copy_from(c);
    let x = Mass::new(m)?.solve(rhs, "state matrix (overflow in M^-1 [K C])")?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).copy_from(t);
    a.view_mut((n, 0), (n, 2 * n)).copy_from(&(-x));
    Ok(a)
}

/// The `n x n` state matrix `M^-1 A` of the first-order system `M x' = A x`
/// (`M` as in [`state_matrix_second_order`]).
pub fn state_matrix_first_order(m: &DMatrix<f64>, a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = check::square(m, "mass matrix M")?;
    check::shape(a, n, n, "system matrix A")?;
    check::finite(a, "system matrix A")?;
    Mass::new(m)?.solve(a.clone(), "state matrix (overflow in M^-1 A)")
}
