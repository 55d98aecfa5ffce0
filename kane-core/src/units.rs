//! Units of measurement: SI base dimensions (kg, m, s, A, K) with the radian kept as a
//! tracked but dimensionless factor, exponents in sixths (a square root of a square
//! root is refused); parsing of unit strings (`"N s/m"`, `"kg m^2"`, `"1"`) and
//! printing in the engineer's form (`N s/m`, not `kg/s`). The macro checks a model's
//! units with it at compile time; the command line checks parameter files with it.

use std::fmt;

/// Exponents are stored times this (so that `sqrt` of an odd power is exact).
const SCALE: i32 = 6;

/// The base dimensions, in storage order; `rad` last (ignored by [`Unit::same`]).
const BASE: [&str; 6] = ["kg", "m", "s", "A", "K", "rad"];

/// A unit: a product of base dimensions with rational exponents (in sixths).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Unit {
    exp: [i32; 6],
}

/// The named units a unit string may use, as exponents of the base dimensions.
const NAMED: &[(&str, [i32; 6])] = &[
    ("kg", [1, 0, 0, 0, 0, 0]),
    ("m", [0, 1, 0, 0, 0, 0]),
    ("s", [0, 0, 1, 0, 0, 0]),
    ("A", [0, 0, 0, 1, 0, 0]),
    ("K", [0, 0, 0, 0, 1, 0]),
    ("rad", [0, 0, 0, 0, 0, 1]),
    ("N", [1, 1, -2, 0, 0, 0]),
    ("Pa", [1, -1, -2, 0, 0, 0]),
    ("J", [1, 2, -2, 0, 0, 0]),
    ("W", [1, 2, -3, 0, 0, 0]),
    ("Hz", [0, 0, -1, 0, 0, 0]),
    ("V", [1, 2, -3, -1, 0, 0]),
    ("1", [0, 0, 0, 0, 0, 0]),
];

impl Unit {
    /// The dimensionless unit.
    pub const ONE: Unit = Unit { exp: [0; 6] };

    fn of(e: [i32; 6]) -> Unit {
        Unit {
            exp: e.map(|x| x * SCALE),
        }
    }

    /// Metres.
    pub fn metre() -> Unit {
        Unit::of([0, 1, 0, 0, 0, 0])
    }

    /// Seconds.
    pub fn second() -> Unit {
        Unit::of([0, 0, 1, 0, 0, 0])
    }

    /// Kilograms.
    pub fn kilogram() -> Unit {
        Unit::of([1, 0, 0, 0, 0, 0])
    }

    /// Radians.
    pub fn radian() -> Unit {
        Unit::of([0, 0, 0, 0, 0, 1])
    }

    /// Newtons.
    pub fn newton() -> Unit {
        Unit::of([1, 1, -2, 0, 0, 0])
    }

    /// The product.
    pub fn times(self, o: Unit) -> Unit {
        let mut exp = self.exp;
        for (a, b) in exp.iter_mut().zip(o.exp) {
            *a = a.saturating_add(b);
        }
        Unit { exp }
    }

    /// The quotient.
    pub fn per(self, o: Unit) -> Unit {
        self.times(o.powi(-1))
    }

    /// An integer power.
    pub fn powi(self, n: i32) -> Unit {
        Unit {
            exp: self.exp.map(|x| x.saturating_mul(n)),
        }
    }

    /// The square root, when its exponents stay sixths.
    pub fn sqrt(self) -> Option<Unit> {
        if self.exp.iter().any(|x| x % 2 != 0) {
            return None;
        }
        Some(Unit {
            exp: self.exp.map(|x| x / 2),
        })
    }

    /// The same dimension, radians aside (`N m/rad * rad` is `N m`).
    pub fn same(self, o: Unit) -> bool {
        self.exp[..5] == o.exp[..5]
    }

    /// Dimensionless (radians aside).
    pub fn is_dimensionless(self) -> bool {
        self.same(Unit::ONE)
    }

    /// Parse a unit string: factors `name` or `name^n` (named units of SI: kg, m, s,
    /// A, K, rad, N, Pa, J, W, Hz, V; `1` for none) separated by spaces or `*`, and at
    /// most one `/` before the factors of the denominator.
    pub fn parse(text: &str) -> Result<Unit, String> {
        let t = text.trim();
        if t.is_empty() {
            return Ok(Unit::ONE);
        }
        let mut parts = t.split('/');
        let num = parts.next().unwrap_or("");
        let den = parts.next();
        if parts.next().is_some() {
            return Err(format!(
                "`{text}` has more than one `/`: write the denominator's factors after one \
                 `/`, e.g. \"N s/m\" or \"m/s^2\""
            ));
        }
        let mut u = factors(num, text)?;
        if let Some(d) = den {
            if d.trim().is_empty() {
                return Err(format!("`{text}` has nothing after `/`"));
            }
            u = u.per(factors(d, text)?);
        }
        Ok(u)
    }
}

/// The product of the factors of one side of a unit string.
fn factors(side: &str, whole: &str) -> Result<Unit, String> {
    let mut u = Unit::ONE;
    for f in side.split([' ', '*', '\u{b7}']).filter(|f| !f.is_empty()) {
        let (name, power) = match f.split_once('^') {
            Some((n, p)) => {
                let p: i32 = p
                    .parse()
                    .ok()
                    .filter(|p: &i32| p.abs() <= 12)
                    .ok_or_else(|| {
                        format!("`{f}` in \"{whole}\": the power must be an integer from -12 to 12")
                    })?;
                (n, p)
            }
            None => (f, 1),
        };
        let Some((_, e)) = NAMED.iter().find(|(n, _)| *n == name) else {
            let prefixed = ["km", "mm", "cm", "g", "ms", "kN", "MN", "deg", "h", "min"];
            let hint = if prefixed.contains(&name) {
                " (units are SI without prefixes or other scales: the generated code takes \
                 SI values)"
            } else {
                ""
            };
            return Err(format!(
                "unknown unit `{name}` in \"{whole}\"{hint}: units are products of kg, m, s, \
                 A, K, rad, N, Pa, J, W, Hz or V with powers `^n` and one `/`, or \"1\""
            ));
        };
        u = u.times(Unit::of(*e).powi(power));
    }
    Ok(u)
}

impl fmt::Display for Unit {
    /// `N s/m`, `kg m^2`, `N m/rad`, `1`: newtons where mass comes with an inverse time.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut e = self.exp;
        let mut names: Vec<(&str, i32)> = Vec::new();
        if e[0] > 0 && e[2] < 0 {
            let k = e[0];
            names.push(("N", k));
            e[0] = 0;
            e[1] -= k;
            e[2] += 2 * k;
        }
        for (i, b) in BASE.iter().enumerate() {
            names.push((b, e[i]));
        }
        let show = |(n, x): (&str, i32)| -> String {
            let p = x.abs();
            let power = if p == SCALE {
                String::new()
            } else if p % SCALE == 0 {
                format!("^{}", p / SCALE)
            } else if (2 * p) % SCALE == 0 {
                format!("^({}/2)", 2 * p / SCALE)
            } else {
                format!("^({p}/{SCALE})")
            };
            format!("{n}{power}")
        };
        let num: Vec<String> = names.iter().filter(|p| p.1 > 0).map(|&p| show(p)).collect();
        let den: Vec<String> = names.iter().filter(|p| p.1 < 0).map(|&p| show(p)).collect();
        let top = if num.is_empty() {
            "1".to_string()
        } else {
            num.join(" ")
        };
        if den.is_empty() {
            write!(f, "{top}")
        } else {
            write!(f, "{top}/{}", den.join(" "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Unit;

    #[test]
    fn parse_and_print_round_trip() {
        for (text, shown) in [
            ("N s/m", "N s/m"),
            ("kg m^2", "kg m^2"),
            ("N m/rad", "N m/rad"),
            ("N m s/rad", "N m s/rad"),
            ("m/s^2", "m/s^2"),
            ("N/m", "N/m"),
            ("1", "1"),
            ("kg", "kg"),
            ("N m^2", "N m^2"),
            ("J", "N m"),
            ("Hz", "1/s"),
        ] {
            let u = Unit::parse(text).unwrap();
            assert_eq!(u.to_string(), shown, "{text}");
            assert!(Unit::parse(shown).unwrap() == u, "{shown}");
        }
    }

    #[test]
    fn algebra() {
        let n = Unit::parse("N").unwrap();
        let c = Unit::parse("N s/m").unwrap();
        let v = Unit::parse("m/s").unwrap();
        assert!(c.times(v).same(n));
        let k = Unit::parse("N m/rad").unwrap();
        assert!(k.times(Unit::radian()).same(Unit::parse("N m").unwrap()));
        assert!(k.same(Unit::parse("N m").unwrap()), "radians aside");
        assert_eq!(Unit::parse("m^2").unwrap().sqrt(), Some(Unit::metre()));
        assert_eq!(
            Unit::metre().sqrt().unwrap().to_string(),
            "m^(1/2)",
            "half powers print"
        );
        assert!(Unit::metre().sqrt().unwrap().sqrt().is_none());
        assert!(!Unit::metre().same(Unit::second()));
    }

    #[test]
    fn bad_units_say_what_to_write() {
        let e = Unit::parse("km/h").unwrap_err();
        assert!(e.contains("SI without prefixes"), "{e}");
        assert!(Unit::parse("m/s/s").unwrap_err().contains("more than one"));
        assert!(Unit::parse("m^x").unwrap_err().contains("integer"));
        assert!(Unit::parse("furlong").unwrap_err().contains("unknown unit"));
    }
}
