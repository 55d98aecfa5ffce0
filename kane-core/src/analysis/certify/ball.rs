//! Midpoint-radius arithmetic: a real number known to lie within `r` of `c`.
//!
//! Every operation returns a ball that contains every result of the operation on
//! members of its operands, with the rounding of the centre and of the radius
//! covered: the radius is computed with an inflation by `(1 + 4ε)` and the centre's
//! rounding, `ε |c|`, is added (Rump's midpoint-radius arithmetic, without directed
//! rounding). A ball whose radius is not finite contains everything.

use std::ops::{Add, Mul, Neg, Sub};

const EPS: f64 = f64::EPSILON;

/// Inflation of a computed radius that covers its own rounding.
const UP: f64 = 1.0 + 4.0 * EPS;

/// The absolute rounding error of a product or quotient whose result is below the
/// normal range (a branch rarely taken: adding it to every radius would make exact
/// zeros carry subnormal radii, whose arithmetic is slow).
fn underflow(c: f64, x: f64, y: f64) -> f64 {
    if c.abs() < f64::MIN_POSITIVE && x != 0.0 && y != 0.0 {
        f64::MIN_POSITIVE
    } else {
        0.0
    }
}

/// `[c - r, c + r]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Ball {
    /// Centre.
    pub c: f64,
    /// Radius (at least 0).
    pub r: f64,
}

impl Ball {
    /// A ball from its centre and radius.
    pub fn new(c: f64, r: f64) -> Ball {
        Ball { c, r }
    }

    /// The exact number `c`.
    pub fn exact(c: f64) -> Ball {
        Ball { c, r: 0.0 }
    }

    /// True when every member has the same sign, none zero.
    pub fn excludes_zero(&self) -> bool {
        self.r.is_finite() && self.c.is_finite() && self.c.abs() > self.r
    }

    /// The sign of every member (`0` when the ball holds zero or is not finite).
    pub fn sign(&self) -> i8 {
        if !self.excludes_zero() {
            0
        } else if self.c > 0.0 {
            1
        } else {
            -1
        }
    }

    /// `self / d`, or `None` when `d` holds zero.
    pub fn div(self, d: Ball) -> Option<Ball> {
        if !d.excludes_zero() {
            return None;
        }
        let c = self.c / d.c;
        let low = (d.c.abs() - d.r) / UP;
        let r = (self.r + c.abs() * d.r) / low * UP + EPS * c.abs() + underflow(c, self.c, d.c);
        Some(Ball { c, r })
    }
}

impl Add for Ball {
    type Output = Ball;
    fn add(self, o: Ball) -> Ball {
        let c = self.c + o.c;
        Ball {
            c,
            r: (self.r + o.r) * UP + EPS * c.abs(),
        }
    }
}

impl Sub for Ball {
    type Output = Ball;
    fn sub(self, o: Ball) -> Ball {
        self + (-o)
    }
}

impl Neg for Ball {
    type Output = Ball;
    fn neg(self) -> Ball {
        Ball {
            c: -self.c,
            r: self.r,
        }
    }
}

impl Mul for Ball {
    type Output = Ball;
    fn mul(self, o: Ball) -> Ball {
        let c = self.c * o.c;
        let r = (self.c.abs() * o.r + self.r * o.c.abs() + self.r * o.r) * UP;
        Ball {
            c,
            r: r + EPS * c.abs() + underflow(c, self.c, o.c),
        }
    }
}

/// `Σ x_i y_i` over the pairs, as one ball: the centres' products summed in floating
/// point, with one bound for the sum's rounding (`k ε Σ |x_i y_i|` for `k` terms, and
/// the smallest normal number per term where a product falls below the normal range)
/// and the radii's contribution `Σ |x_i| ρ(y_i) + ρ(x_i) |y_i| + ρ(x_i) ρ(y_i)`, each
/// computed sum inflated for its own rounding. About half the work of the same sum
/// by [`Ball`]'s operations, with a radius about the same.
pub(super) fn dot(pairs: impl Iterator<Item = (Ball, Ball)>) -> Ball {
    let (mut c, mut size, mut rad) = (0.0f64, 0.0f64, 0.0f64);
    let mut k = 0usize;
    let mut small = false;
    for (x, y) in pairs {
        let p = x.c * y.c;
        c += p;
        size += p.abs();
        rad += x.c.abs() * y.r + x.r * (y.c.abs() + y.r);
        small |= p.abs() < f64::MIN_POSITIVE && x.c != 0.0 && y.c != 0.0;
        k += 1;
    }
    let kf = k as f64;
    let up = 1.0 + 2.0 * (kf + 3.0) * EPS;
    let tiny = if small { kf * f64::MIN_POSITIVE } else { 0.0 };
    Ball {
        c,
        r: (rad + kf * EPS * size) * up + EPS * c.abs() + tiny,
    }
}

/// The determinant of the `k × k` matrix `a` (row-major, overwritten): up to `k = 3`
/// by its expansion (no division, no pivot that can hold zero), else by Gaussian
/// elimination with partial pivoting on the centres; `None` when a pivot holds zero.
pub(super) fn determinant(a: &mut [Ball], k: usize) -> Option<Ball> {
    match k {
        0 => return Some(Ball::exact(1.0)),
        1 => return Some(a[0]),
        2 => return Some(dot([(a[0], a[3]), (-a[1], a[2])].into_iter())),
        3 => {
            let minor = |p: usize, q: usize, r: usize, t: usize| {
                dot([(a[p], a[q]), (-a[r], a[t])].into_iter())
            };
            let (m0, m1, m2) = (minor(4, 8, 5, 7), minor(3, 8, 5, 6), minor(3, 7, 4, 6));
            return Some(dot([(a[0], m0), (-a[1], m1), (a[2], m2)].into_iter()));
        }
        _ => {}
    }
    let mut det = Ball::exact(1.0);
    for col in 0..k {
        let p =
            (col..k).max_by(|&i, &j| a[i * k + col].c.abs().total_cmp(&a[j * k + col].c.abs()))?;
        if p != col {
            for j in 0..k {
                a.swap(p * k + j, col * k + j);
            }
            det = -det;
        }
        let pivot = a[col * k + col];
        if !pivot.excludes_zero() {
            return None;
        }
        det = det * pivot;
        for i in col + 1..k {
            let f = a[i * k + col].div(pivot)?;
            if f.c == 0.0 && f.r == 0.0 {
                continue;
            }
            for j in col + 1..k {
                a[i * k + j] = a[i * k + j] - f * a[col * k + j];
            }
        }
    }
    Some(det)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_contain_their_results() {
        let (x, y) = (Ball::new(1.0 / 3.0, 1e-16), Ball::new(-2.0 / 7.0, 1e-15));
        for (b, want) in [
            (x + y, 1.0 / 3.0 - 2.0 / 7.0),
            (x - y, 1.0 / 3.0 + 2.0 / 7.0),
            (x * y, -2.0 / 21.0),
            (x.div(y).unwrap(), -7.0 / 6.0),
        ] {
            assert!((b.c - want).abs() <= b.r && b.r < 1e-14, "{b:?} {want}");
        }
        assert!(x.div(Ball::new(0.0, 1e-3)).is_none());
        assert_eq!(Ball::new(-1.0, 0.5).sign(), -1);
        assert_eq!(Ball::new(1.0, 1.5).sign(), 0);
    }

    #[test]
    fn a_dot_product_encloses_its_exact_value() {
        // 1e16 + 1 - 1e16 rounds to 0 in double precision; the exact value 1 is inside.
        let ones = [Ball::exact(1.0); 3];
        let x = [Ball::exact(1e16), Ball::exact(1.0), Ball::exact(-1e16)];
        let d = dot(x.iter().copied().zip(ones));
        assert!((d.c - 1.0).abs() <= d.r && d.r < 100.0, "{d:?}");
        // Against the same sum by the ball operations: the same centre within both
        // radii, a radius about theirs, for inexact data.
        let a = [1.0 / 3.0, -2.0 / 7.0, 5.0 / 11.0, 1e-3 / 13.0];
        let b = [3.0 / 17.0, 19.0 / 23.0, -1.0 / 29.0, 7.0];
        let (xa, xb): (Vec<Ball>, Vec<Ball>) = a
            .iter()
            .zip(b)
            .map(|(&p, q)| (Ball::new(p, 1e-15), Ball::new(q, 3e-16)))
            .unzip();
        let d = dot(xa.iter().copied().zip(xb.iter().copied()));
        let chained = xa
            .iter()
            .zip(&xb)
            .fold(Ball::exact(0.0), |acc, (p, q)| acc + *p * *q);
        assert!(
            (d.c - chained.c).abs() <= d.r + chained.r,
            "{d:?} {chained:?}"
        );
        assert!(d.r <= 1.5 * chained.r, "{d:?} {chained:?}");
        // A product below the normal range is covered.
        let t = dot([(Ball::exact(1e-200), Ball::exact(1e-200))].into_iter());
        assert!(t.r >= f64::MIN_POSITIVE);
    }

    #[test]
    fn expansion_and_elimination_enclose_the_same_determinants() {
        // 2 x 2 and 3 x 3 by expansion against the 4 x 4 block-diagonal matrix with a
        // unit entry, which goes by elimination: the same determinant.
        for m in [
            vec![4.0, -1.0, 2.5, 3.0],
            vec![2.0, 1.0, 0.5, 1.0, 3.0, 1.0, 0.25, 1.0, 4.0],
        ] {
            let k = if m.len() == 4 { 2 } else { 3 };
            let mut small: Vec<Ball> = m.iter().map(|&c| Ball::new(c, 1e-13)).collect();
            let mut big = vec![Ball::exact(0.0); 16];
            for i in 0..4 {
                for j in 0..4 {
                    big[i * 4 + j] = if i < k && j < k {
                        Ball::new(m[i * k + j], 1e-13)
                    } else if i == j {
                        Ball::exact(1.0)
                    } else {
                        Ball::exact(0.0)
                    };
                }
            }
            let (d1, d2) = (
                determinant(&mut small, k).unwrap(),
                determinant(&mut big, 4).unwrap(),
            );
            assert!(
                (d1.c - d2.c).abs() <= d1.r + d2.r && d1.r < 1e-11,
                "{d1:?} {d2:?}"
            );
        }
    }

    #[test]
    fn determinant_of_a_known_matrix() {
        // det [[2, 1, 0], [1, 3, 1], [0, 1, 4]] = 2 (12 - 1) - 1 (4 - 0) = 18.
        let mut a: Vec<Ball> = [2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0]
            .iter()
            .map(|&c| Ball::new(c, 1e-12))
            .collect();
        let d = determinant(&mut a, 3).unwrap();
        assert!((d.c - 18.0).abs() <= d.r && d.r < 1e-9, "{d:?}");
        // A singular matrix has no certified sign.
        let mut s: Vec<Ball> = [1.0, 2.0, 2.0, 4.0]
            .iter()
            .map(|&c| Ball::new(c, 1e-14))
            .collect();
        assert!(determinant(&mut s, 2).is_none_or(|d| !d.excludes_zero()));
    }
}
