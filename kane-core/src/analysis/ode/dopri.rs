//! The Dormand–Prince 5(4) pair (Dormand and Prince 1980, in the FSAL form of
//! Hairer, Nørsett and Wanner, *Solving ODEs I*, section II.5) and its continuous
//! extension of order 4 (Hairer's `CONTD5`), on nalgebra vectors of any dimension: on
//! fixed-size vectors (`SVector`) a step and its dense output allocate nothing.

use nalgebra::{DefaultAllocator, Dim, OVector, allocator::Allocator};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: fifth-order weights minus the embedded fourth-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The solution over one accepted step, as a polynomial of degree 4 in
/// `theta = (t - t0) / h` (Hairer's continuous extension, error `O(h^5)`), valid from
/// [`Dense::t0`] to [`Dense::t1`] (the step's end, or an event inside it).
#[derive(Clone, Debug)]
pub struct Dense<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    t0: f64,
    t1: f64,
    h: f64,
    r: [OVector<f64, D>; 5],
}

impl<D: Dim> Dense<D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The start of the step.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// The end of the part of the step this output covers.
    pub fn t1(&self) -> f64 {
        self.t1
    }

    /// The same polynomial, covering only up to `t1` (an event inside the step).
    pub(crate) fn cut(&self, t1: f64) -> Dense<D> {
        Dense { t1, ..self.clone() }
    }

    /// Component `i` of the solution at `t` (as [`Dense::at`], without forming the
    /// whole state).
    ///
    /// # Panics
    /// When `i` is not a component of the state.
    pub fn component(&self, t: f64, i: usize) -> f64 {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let [r0, r1, r2, r3, r4] = &self.r;
        (((r4[i] * th1 + r3[i]) * th + r2[i]) * th1 + r1[i]) * th + r0[i]
    }

    /// The solution at `t` (extrapolated if `t` is outside the step).
    pub fn at(&self, t: f64) -> OVector<f64, D> {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let [r0, r1, r2, r3, r4] = &self.r;
        let mut acc = r4 * th1;
        acc += r3;
        acc *= th;
        acc += r2;
        acc *= th1;
        acc += r1;
        acc *= th;
        acc += r0;
        acc
    }
}

/// Stage values of one attempted step.
pub(crate) struct Attempt<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// The fifth-order solution at `t + h`.
    pub y: OVector<f64, D>,
    /// `f(t + h, y)` (the first stage of the next step).
    pub f: OVector<f64, D>,
    /// The error estimate (fifth minus fourth order), times `h`.
    pub err: OVector<f64, D>,
    k: [OVector<f64, D>; 7],
}

/// `y + h * sum(c_i k_i)` without temporaries beyond the result.
fn combine<D: Dim>(
    y: &OVector<f64, D>,
    h: f64,
    terms: &[(f64, &OVector<f64, D>)],
) -> OVector<f64, D>
where
    DefaultAllocator: Allocator<D>,
{
    let mut out = y.clone();
    for (c, k) in terms {
        out.axpy(h * c, k, 1.0);
    }
    out
}

/// One Dormand–Prince step from `(t, y)` with `k1 = f(t, y)`; `Err` carries the
/// stage's time and error when the right-hand side fails.
pub(crate) fn step<D: Dim, E>(
    f: &mut impl FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, E>,
    t: f64,
    y: &OVector<f64, D>,
    k1: &OVector<f64, D>,
    h: f64,
) -> Result<Attempt<D>, (f64, E)>
where
    DefaultAllocator: Allocator<D>,
{
    let mut ev = |tt: f64, yy: &OVector<f64, D>| f(tt, yy).map_err(|e| (tt, e));
    let k2 = ev(t + C2 * h, &combine(y, h, &[(A21, k1)]))?;
    let k3 = ev(t + C3 * h, &combine(y, h, &[(A31, k1), (A32, &k2)]))?;
    let k4 = ev(
        t + C4 * h,
        &combine(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    )?;
    let k5 = ev(
        t + C5 * h,
        &combine(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    )?;
    let k6 = ev(
        t + h,
        &combine(
            y,
            h,
            &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ),
    )?;
    let y5 = combine(
        y,
        h,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = ev(t + h, &y5)?;
    let mut err = k1 * (h * E1);
    for (c, k) in [(E3, &k3), (E4, &k4), (E5, &k5), (E6, &k6), (E7, &k7)] {
        err.axpy(h * c, k, 1.0);
    }
    Ok(Attempt {
        y: y5,
        f: k7.clone(),
        err,
        k: [k1.clone(), k2, k3, k4, k5, k6, k7],
    })
}

impl<D: Dim> Attempt<D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The dense output of this step, accepted from `(t, y)`.
    pub(crate) fn dense(&self, t: f64, y: &OVector<f64, D>, h: f64) -> Dense<D> {
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let ydiff = &self.y - y;
        let bspl = k1 * h - &ydiff;
        let r4 = &ydiff - k7 * h - &bspl;
        let mut r5 = k1 * (h * D1);
        for (c, k) in [(D3, k3), (D4, k4), (D5, k5), (D6, k6), (D7, k7)] {
            r5.axpy(h * c, k, 1.0);
        }
        Dense {
            t0: t,
            t1: t + h,
            h,
            r: [y.clone(), ydiff, bspl, r4, r5],
        }
    }
}
