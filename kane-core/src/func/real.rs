//! The f64 values of the built-in functions that `f64` has no method for. The
//! generated code calls these by path (`::kane::core::func::real::deadzone`), and the
//! engine's tapes evaluate them, so both agree to the bit.

/// `-1`, `0` or `1` by the sign of `x` (NaN for NaN); unlike `f64::signum`, zero at
/// zero.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// `x` limited to `[lo, hi]`; NaN when `lo > hi` or an argument is NaN (never a
/// panic, unlike `f64::clamp`).
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x.is_nan() || lo.is_nan() || hi.is_nan() || lo > hi {
        return f64::NAN;
    }
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// A dead band of half-width `delta >= 0`: zero for `|x| <= delta`, `x - delta`
/// above, `x + delta` below; NaN for a negative width.
pub fn deadzone(x: f64, delta: f64) -> f64 {
    if x.is_nan() || delta.is_nan() || delta < 0.0 {
        return f64::NAN;
    }
    if x > delta {
        x - delta
    } else if x < -delta {
        x + delta
    } else {
        0.0
    }
}

/// `a` where `x < y`, else `b` (NaN when `x` or `y` is NaN).
pub fn select_lt(x: f64, y: f64, a: f64, b: f64) -> f64 {
    if x.is_nan() || y.is_nan() {
        f64::NAN
    } else if x < y {
        a
    } else {
        b
    }
}

/// `a` where `x <= y`, else `b` (NaN when `x` or `y` is NaN).
pub fn select_le(x: f64, y: f64, a: f64, b: f64) -> f64 {
    if x.is_nan() || y.is_nan() {
        f64::NAN
    } else if x <= y {
        a
    } else {
        b
    }
}

/// The smaller of `a` and `b` (NaN if either is NaN).
pub fn min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

/// The larger of `a` and `b` (NaN if either is NaN).
pub fn max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// `x` itself: the value of `nonlinear_only(x)`, a term the nonlinear equations keep
/// and the linear equations drop.
pub fn nonlinear_only(x: f64) -> f64 {
    x
}

/// `sqrt(x^2 + y^2)` without overflow or underflow in the squares: the larger
/// magnitude times `sqrt(1 + r^2)`, `r` the ratio of the smaller to it (within about
/// two ulps; several times faster than the C library's `hypot`, which the generated
/// right-hand sides of contact laws call at every evaluation). Infinities and NaN as
/// `f64::hypot`: infinite if either is infinite, else NaN if either is NaN.
pub fn hypot(x: f64, y: f64) -> f64 {
    let (a, b) = (x.abs(), y.abs());
    let (big, small) = if a >= b { (a, b) } else { (b, a) };
    if big == 0.0 || !big.is_finite() || small.is_nan() {
        return x.hypot(y);
    }
    let r = small / big;
    big * (1.0 + r * r).sqrt()
}
