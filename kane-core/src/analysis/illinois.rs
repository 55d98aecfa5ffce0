//! The Illinois variant of regula falsi: a bracketed zero of a scalar function
//! whose evaluations may be expensive or may fail (an event function on the dense
//! output of a step; `dp/ds` along a branch of periodic orbits, each evaluation an
//! orbit).

/// The zero of `f` between `a` and `b`, where `f(a) = fa` and `f(b) = fb` have
/// opposite signs (neither zero). Each step takes the secant point (the midpoint when
/// it falls outside the bracket) and halves the retained end's value when the same
/// end is kept twice. Stops when the bracket is at most `tol` wide, when `|f| <= ftol`
/// at a point, when `f` returns `None`, or after `max` evaluations. Returns the end
/// of the final bracket on `b`'s side of the zero (a point exactly at a zero is
/// that end).
pub(crate) fn illinois(
    mut f: impl FnMut(f64) -> Option<f64>,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tol: f64,
    ftol: f64,
    max: usize,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..max {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !c.is_finite() || (c - a) * (c - b) >= 0.0 {
            c = 0.5 * (a + b);
        }
        let Some(fc) = f(c) else {
            break;
        };
        if fc.abs() <= ftol {
            return c;
        }
        if (fc < 0.0) == (fb < 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    b
}
