//! Exact rational numbers on big integers: arithmetic never wraps or overflows.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::fmt;

/// An exact rational number with arbitrary-precision numerator and denominator.
///
/// Always kept in lowest terms with a positive denominator, so equal values are equal
/// structurally (which the hash-consing of expressions relies on).
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Rational(BigRational);

impl Rational {
    /// Zero.
    pub fn zero() -> Self {
        Rational(BigRational::zero())
    }

    /// One.
    pub fn one() -> Self {
        Rational(BigRational::one())
    }

    /// One half.
    pub fn half() -> Self {
        Rational(BigRational::new(BigInt::one(), BigInt::from(2)))
    }

    /// The integer `n`.
    pub fn from_int(n: i64) -> Self {
        Rational(BigRational::from_integer(BigInt::from(n)))
    }

    /// `num / den`, or `None` when `den` is zero.
    pub fn new(num: i64, den: i64) -> Option<Self> {
        if den == 0 {
            return None;
        }
        Some(Rational(BigRational::new(
            BigInt::from(num),
            BigInt::from(den),
        )))
    }

    /// True for zero.
    pub fn is_zero(&self) -> bool {
        self.0.is_zero()
    }

    /// True for one.
    pub fn is_one(&self) -> bool {
        self.0.is_one()
    }

    /// True for minus one.
    pub fn is_minus_one(&self) -> bool {
        self.0.is_integer() && self.0.numer() == &BigInt::from(-1)
    }

    /// True when strictly negative.
    pub fn is_negative(&self) -> bool {
        self.0.is_negative()
    }

    /// True when the value is an integer.
    pub fn is_integer(&self) -> bool {
        self.0.is_integer()
    }

    /// Absolute value.
    pub fn abs(&self) -> Self {
        Rational(self.0.abs())
    }

    /// Sum.
    pub fn add(&self, other: &Self) -> Self {
        Rational(&self.0 + &other.0)
    }

    /// Product.
    pub fn mul(&self, other: &Self) -> Self {
        Rational(&self.0 * &other.0)
    }

    /// Negation.
    pub fn neg(&self) -> Self {
        Rational(-&self.0)
    }

    /// Reciprocal, or `None` for zero.
    pub fn recip(&self) -> Option<Self> {
        if self.is_zero() {
            None
        } else {
            Some(Rational(self.0.recip()))
        }
    }

    /// Integer power, or `None` for a negative power of zero.
    pub fn pow(&self, e: i64) -> Option<Self> {
        if e < 0 && self.is_zero() {
            return None;
        }
        let mag = e.unsigned_abs();
        let mut result = BigRational::one();
        let mut base = self.0.clone();
        let mut m = mag;
        while m > 0 {
            if m & 1 == 1 {
                result *= &base;
            }
            m >>= 1;
            if m > 0 {
                base = &base * &base;
            }
        }
        Some(Rational(if e < 0 { result.recip() } else { result }))
    }

    /// The exact square root when the value is the square of a rational, else `None`.
    pub fn sqrt_exact(&self) -> Option<Self> {
        if self.is_negative() {
            return None;
        }
        let n = self.0.numer().sqrt();
        let d = self.0.denom().sqrt();
        if &(&n * &n) == self.0.numer() && &(&d * &d) == self.0.denom() {
            Some(Rational(BigRational::new(n, d)))
        } else {
            None
        }
    }

    /// Nearest `f64` (infinite when out of range).
    pub fn to_f64(&self) -> f64 {
        self.0.to_f64().unwrap_or(f64::NAN)
    }

    /// The numerator, as a rational (integer) of the same sign as the value.
    pub fn numer(&self) -> Self {
        Rational(BigRational::from_integer(self.0.numer().clone()))
    }

    /// The (positive) denominator, as a rational integer.
    pub fn denom(&self) -> Self {
        Rational(BigRational::from_integer(self.0.denom().clone()))
    }

    /// The value as a small integer, when it is one.
    pub fn to_i64(&self) -> Option<i64> {
        if self.is_integer() {
            self.0.numer().to_i64()
        } else {
            None
        }
    }

    /// `n!` as a rational; used for series coefficients.
    pub fn factorial(n: u32) -> Self {
        let mut acc = BigInt::one();
        for k in 2..=n {
            acc *= BigInt::from(k);
        }
        Rational(BigRational::from_integer(acc))
    }

    /// Generalised binomial coefficient `binom(1/2, k)` for the square-root series.
    pub fn binom_half(k: u32) -> Self {
        let half = BigRational::new(BigInt::one(), BigInt::from(2));
        let mut acc = BigRational::one();
        for j in 0..k {
            acc = acc * (&half - BigRational::from_integer(BigInt::from(j)))
                / BigRational::from_integer(BigInt::from(j + 1));
        }
        Rational(acc)
    }

    /// Bytes that identify the value, for structural hashing.
    pub(crate) fn hash_words(&self) -> (Vec<u8>, Vec<u8>) {
        (
            self.0.numer().to_signed_bytes_le(),
            self.0.denom().to_signed_bytes_le(),
        )
    }

    /// Greatest common divisor of numerators over least common multiple of
    /// denominators: the largest rational that divides both exactly (sign of `self`).
    pub fn gcd(&self, other: &Self) -> Self {
        let n = self.0.numer().gcd(other.0.numer());
        let d = self.0.denom().lcm(other.0.denom());
        if n.is_zero() {
            return Rational::one();
        }
        Rational(BigRational::new(n, d))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_integer() {
            write!(f, "{}", self.0.numer())
        } else {
            write!(f, "{}/{}", self.0.numer(), self.0.denom())
        }
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Rational::from_int(n)
    }
}
