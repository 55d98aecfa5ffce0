//! The built-in functions: one entry each. The first four keep their handles
//! (`Func::SIN` ...), the rest follow in table order.

use super::{Func, Piece, RustForm, real};
use crate::{Context, Error, Id, Rational, Result};

/// A piece of a static printing template.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Tpl {
    /// Literal text.
    S(&'static str),
    /// Argument `i`.
    A(usize),
}

impl Tpl {
    pub(crate) fn piece(&self) -> Piece {
        match *self {
            Tpl::S(s) => Piece::Text(s.to_string()),
            Tpl::A(i) => Piece::Arg(i),
        }
    }
}

/// How a built-in is written in Rust.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Rs {
    /// `x.name()` / `x.name(y)`.
    Method(&'static str),
    /// `::kane::core::func::real::name(..)`.
    Real(&'static str),
}

impl Rs {
    pub(crate) fn form(self) -> RustForm {
        match self {
            Rs::Method(m) => RustForm::Method(m.to_string()),
            Rs::Real(n) => RustForm::Path(format!("::kane::core::func::real::{n}")),
        }
    }
}

/// How a series about a point is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Series {
    /// The fast paths of the polynomial algebra.
    Sin,
    /// As `Sin`.
    Cos,
    /// As `Sin`.
    Tan,
    /// `sqrt(c0 + h)` by the binomial series.
    Sqrt,
    /// Zero near a point inside the dead band at zero (`deadzone(h, d)` with `h`
    /// small and the width `d > 0`, recorded as an assumption); Taylor elsewhere.
    Deadzone,
    /// The Taylor series from the partial derivatives (after the kink check).
    Taylor,
    /// Zero to every order: `nonlinear_only(x)` is kept by the nonlinear equations
    /// and dropped from the linear ones, whatever `x` is (a kink included).
    Drop,
}

type Canon = fn(&mut Context, &[Id]) -> Result<Option<Id>>;
type Partial = fn(&mut Context, Id, &[Id], usize) -> Result<Id>;
type Kinks = fn(&mut Context, &[Id]) -> Result<Vec<Id>>;

/// One built-in function: everything the engine needs of it.
#[derive(Debug)]
pub(crate) struct Builtin {
    pub(crate) name: &'static str,
    pub(crate) arity: usize,
    /// The value.
    pub(crate) eval: fn(&[f64]) -> f64,
    /// The canonical form of a call, when it is not the call itself.
    pub(crate) canon: Canon,
    /// `d f / d args[i]`, given the call node itself.
    pub(crate) partial: Partial,
    /// Expressions whose zeros are kinks or jumps.
    pub(crate) kinks: Kinks,
    /// How it expands about a point.
    pub(crate) series: Series,
    /// Text template (`None`: `name(a, b)`).
    pub(crate) text: Option<&'static [Tpl]>,
    /// LaTeX template (`None`: `\operatorname{name}\left(a, b\right)`).
    pub(crate) latex: Option<&'static [Tpl]>,
    /// Rust form.
    pub(crate) rust: Rs,
}

/// The table, in handle order.
pub(crate) static BUILTINS: &[&Builtin] = &[
    &SIN,
    &COS,
    &TAN,
    &SQRT,
    &ABS,
    &SIGN,
    &EXP,
    &LN,
    &TANH,
    &ATAN,
    &ATAN2,
    &HYPOT,
    &MIN,
    &MAX,
    &CLAMP,
    &DEADZONE,
    &SELECT_LT,
    &SELECT_LE,
    &NONLINEAR_ONLY,
];

/// Handles of the built-ins after the first four (their positions in [`BUILTINS`]),
/// for the rules that build calls of other functions.
pub(crate) mod handle {
    use super::Func;
    pub(crate) const ABS: Func = Func(4);
    pub(crate) const SIGN: Func = Func(5);
    pub(crate) const EXP: Func = Func(6);
    pub(crate) const TANH: Func = Func(8);
    pub(crate) const ATAN: Func = Func(9);
    pub(crate) const HYPOT: Func = Func(11);
    pub(crate) const MIN: Func = Func(12);
    pub(crate) const MAX: Func = Func(13);
    pub(crate) const DEADZONE: Func = Func(15);
    pub(crate) const SELECT_LT: Func = Func(16);
    pub(crate) const SELECT_LE: Func = Func(17);
    pub(crate) const NONLINEAR_ONLY: Func = Func(18);
}

fn num(cx: &Context, x: Id) -> Option<Rational> {
    cx.as_number(x).cloned()
}

fn none(_: &mut Context, _: &[Id]) -> Result<Vec<Id>> {
    Ok(Vec::new())
}

fn arg0(cx: &mut Context, a: &[Id]) -> Result<Vec<Id>> {
    let _ = cx;
    Ok(vec![a[0]])
}

/// `f(-x) = -f(x)`: the call of the negated argument, negated, when `x` has a
/// negative form.
fn odd(cx: &mut Context, f: Func, a: &[Id]) -> Result<Option<Id>> {
    if cx.is_negative_form(a[0]) {
        let mut args = a.to_vec();
        args[0] = cx.neg(a[0]);
        let v = cx.call(f, &args)?;
        return Ok(Some(cx.neg(v)));
    }
    Ok(None)
}

/// `f(-x) = f(x)`.
fn even(cx: &mut Context, f: Func, a: &[Id]) -> Result<Option<Id>> {
    if cx.is_negative_form(a[0]) {
        let mut args = a.to_vec();
        args[0] = cx.neg(a[0]);
        return cx.call(f, &args).map(Some);
    }
    Ok(None)
}

fn sel(cx: &mut Context, f: Func, args: [Id; 4]) -> Result<Id> {
    cx.call(f, &args)
}

pub(crate) static SIN: Builtin = Builtin {
    name: "sin",
    arity: 1,
    eval: |a| a[0].sin(),
    canon: |cx, a| {
        if cx.is_zero(a[0]) {
            return Ok(Some(cx.zero()));
        }
        odd(cx, Func::SIN, a)
    },
    partial: |cx, _, a, _| Ok(cx.cos(a[0])),
    kinks: none,
    series: Series::Sin,
    text: None,
    latex: Some(&[Tpl::S("\\sin\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("sin"),
};

pub(crate) static COS: Builtin = Builtin {
    name: "cos",
    arity: 1,
    eval: |a| a[0].cos(),
    canon: |cx, a| {
        if cx.is_zero(a[0]) {
            return Ok(Some(cx.one()));
        }
        even(cx, Func::COS, a)
    },
    partial: |cx, _, a, _| {
        let s = cx.sin(a[0]);
        Ok(cx.neg(s))
    },
    kinks: none,
    series: Series::Cos,
    text: None,
    latex: Some(&[Tpl::S("\\cos\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("cos"),
};

pub(crate) static TAN: Builtin = Builtin {
    name: "tan",
    arity: 1,
    eval: |a| a[0].tan(),
    canon: |cx, a| {
        if cx.is_zero(a[0]) {
            return Ok(Some(cx.zero()));
        }
        odd(cx, Func::TAN, a)
    },
    partial: |cx, me, _, _| {
        let t2 = cx.pow(me, 2)?;
        let one = cx.one();
        Ok(cx.add(one, t2))
    },
    kinks: none,
    series: Series::Tan,
    text: None,
    latex: Some(&[Tpl::S("\\tan\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("tan"),
};

pub(crate) static SQRT: Builtin = Builtin {
    name: "sqrt",
    arity: 1,
    eval: |a| a[0].sqrt(),
    canon: |cx, a| {
        if let Some(r) = num(cx, a[0]) {
            if r.is_negative() {
                return Err(Error::NegativeSqrt {
                    expr: r.to_string(),
                });
            }
            if let Some(s) = r.sqrt_exact() {
                return Ok(Some(cx.num(s)));
            }
        }
        Ok(None)
    },
    partial: |cx, me, _, _| {
        let inv = cx.pow(me, -1)?;
        Ok(cx.scale(inv, &Rational::half()))
    },
    kinks: none,
    series: Series::Sqrt,
    text: None,
    latex: Some(&[Tpl::S("\\sqrt{"), Tpl::A(0), Tpl::S("}")]),
    rust: Rs::Method("sqrt"),
};

pub(crate) static ABS: Builtin = Builtin {
    name: "abs",
    arity: 1,
    eval: |a| a[0].abs(),
    canon: |cx, a| {
        if let Some(r) = num(cx, a[0]) {
            return Ok(Some(cx.num(r.abs())));
        }
        if let crate::Node::Call(f, _) = cx.node(a[0])
            && (*f == handle::ABS || *f == Func::SQRT)
        {
            return Ok(Some(a[0]));
        }
        even(cx, handle::ABS, a)
    },
    partial: |cx, _, a, _| cx.call(handle::SIGN, &[a[0]]),
    kinks: arg0,
    series: Series::Taylor,
    text: None,
    latex: Some(&[Tpl::S("\\left|"), Tpl::A(0), Tpl::S("\\right|")]),
    rust: Rs::Method("abs"),
};

pub(crate) static SIGN: Builtin = Builtin {
    name: "sign",
    arity: 1,
    eval: |a| real::sign(a[0]),
    canon: |cx, a| {
        if let Some(r) = num(cx, a[0]) {
            let s = if r.is_zero() {
                0
            } else if r.is_negative() {
                -1
            } else {
                1
            };
            return Ok(Some(cx.int(s)));
        }
        odd(cx, handle::SIGN, a)
    },
    partial: |cx, _, _, _| Ok(cx.zero()),
    kinks: arg0,
    series: Series::Taylor,
    text: None,
    latex: Some(&[
        Tpl::S("\\operatorname{sign}\\left("),
        Tpl::A(0),
        Tpl::S("\\right)"),
    ]),
    rust: Rs::Real("sign"),
};

pub(crate) static EXP: Builtin = Builtin {
    name: "exp",
    arity: 1,
    eval: |a| a[0].exp(),
    canon: |cx, a| Ok(cx.is_zero(a[0]).then(|| cx.one())),
    partial: |_, me, _, _| Ok(me),
    kinks: none,
    series: Series::Taylor,
    text: None,
    latex: Some(&[Tpl::S("\\exp\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("exp"),
};

pub(crate) static LN: Builtin = Builtin {
    name: "ln",
    arity: 1,
    eval: |a| a[0].ln(),
    canon: |cx, a| {
        if let Some(r) = num(cx, a[0]) {
            if r.is_one() {
                return Ok(Some(cx.zero()));
            }
            if !r.is_positive() {
                return Err(Error::Domain {
                    function: "ln".into(),
                    reason: format!("the logarithm of {r}, which is not positive"),
                });
            }
        }
        if let crate::Node::Call(f, args) = cx.node(a[0])
            && *f == handle::EXP
        {
            return Ok(Some(args[0]));
        }
        Ok(None)
    },
    partial: |cx, _, a, _| cx.pow(a[0], -1),
    kinks: arg0,
    series: Series::Taylor,
    text: None,
    latex: Some(&[Tpl::S("\\ln\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("ln"),
};

pub(crate) static TANH: Builtin = Builtin {
    name: "tanh",
    arity: 1,
    eval: |a| a[0].tanh(),
    canon: |cx, a| {
        if cx.is_zero(a[0]) {
            return Ok(Some(cx.zero()));
        }
        odd(cx, handle::TANH, a)
    },
    partial: |cx, me, _, _| {
        let t2 = cx.pow(me, 2)?;
        let one = cx.one();
        Ok(cx.sub(one, t2))
    },
    kinks: none,
    series: Series::Taylor,
    text: None,
    latex: Some(&[Tpl::S("\\tanh\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("tanh"),
};

pub(crate) static ATAN: Builtin = Builtin {
    name: "atan",
    arity: 1,
    eval: |a| a[0].atan(),
    canon: |cx, a| {
        if cx.is_zero(a[0]) {
            return Ok(Some(cx.zero()));
        }
        odd(cx, handle::ATAN, a)
    },
    partial: |cx, _, a, _| {
        let x2 = cx.pow(a[0], 2)?;
        let one = cx.one();
        let d = cx.add(one, x2);
        cx.pow(d, -1)
    },
    kinks: none,
    series: Series::Taylor,
    text: None,
    latex: Some(&[Tpl::S("\\arctan\\left("), Tpl::A(0), Tpl::S("\\right)")]),
    rust: Rs::Method("atan"),
};

/// `x^2 + y^2`, the kink of the two-argument functions at the origin.
fn norm2(cx: &mut Context, a: &[Id]) -> Result<Vec<Id>> {
    let x2 = cx.pow(a[0], 2)?;
    let y2 = cx.pow(a[1], 2)?;
    Ok(vec![cx.add(x2, y2)])
}

pub(crate) static ATAN2: Builtin = Builtin {
    name: "atan2",
    arity: 2,
    eval: |a| a[0].atan2(a[1]),
    canon: |cx, a| {
        if cx.is_zero(a[0])
            && let Some(x) = num(cx, a[1])
            && x.is_positive()
        {
            return Ok(Some(cx.zero()));
        }
        Ok(None)
    },
    partial: |cx, _, a, i| {
        // d/dy = x / (x^2 + y^2), d/dx = -y / (x^2 + y^2)
        let r2 = norm2(cx, a)?[0];
        let inv = cx.pow(r2, -1)?;
        Ok(if i == 0 {
            cx.mul(a[1], inv)
        } else {
            let m = cx.mul(a[0], inv);
            cx.neg(m)
        })
    },
    kinks: norm2,
    series: Series::Taylor,
    text: None,
    latex: None,
    rust: Rs::Method("atan2"),
};

pub(crate) static HYPOT: Builtin = Builtin {
    name: "hypot",
    arity: 2,
    eval: |a| real::hypot(a[0], a[1]),
    canon: |cx, a| {
        let (mut x, mut y) = (a[0], a[1]);
        if cx.is_negative_form(x) {
            x = cx.neg(x);
        }
        if cx.is_negative_form(y) {
            y = cx.neg(y);
        }
        if cx.is_zero(y) {
            return cx.call(handle::ABS, &[x]).map(Some);
        }
        if cx.is_zero(x) {
            return cx.call(handle::ABS, &[y]).map(Some);
        }
        if num(cx, x).is_some() && num(cx, y).is_some() {
            let s = norm2(cx, &[x, y])?[0];
            return cx.sqrt(s).map(Some);
        }
        if cx.canonical_cmp(y, x).is_lt() {
            std::mem::swap(&mut x, &mut y);
        }
        if [x, y] != [a[0], a[1]] {
            return cx.call(handle::HYPOT, &[x, y]).map(Some);
        }
        Ok(None)
    },
    partial: |cx, me, a, i| {
        let inv = cx.pow(me, -1)?;
        Ok(cx.mul(a[i], inv))
    },
    kinks: norm2,
    series: Series::Taylor,
    text: None,
    latex: None,
    rust: Rs::Real("hypot"),
};

/// The canonical form of `min` / `max`: numbers fold, equal arguments collapse,
/// arguments in canonical order.
fn minmax(cx: &mut Context, f: Func, a: &[Id], take_min: bool) -> Result<Option<Id>> {
    let (x, y) = (a[0], a[1]);
    if x == y {
        return Ok(Some(x));
    }
    if let (Some(p), Some(q)) = (num(cx, x), num(cx, y)) {
        let x_smaller = p.sub(&q).is_negative();
        return Ok(Some(if x_smaller == take_min { x } else { y }));
    }
    if cx.canonical_cmp(y, x).is_lt() {
        return cx.call(f, &[y, x]).map(Some);
    }
    Ok(None)
}

pub(crate) static MIN: Builtin = Builtin {
    name: "min",
    arity: 2,
    eval: |a| real::min(a[0], a[1]),
    canon: |cx, a| minmax(cx, handle::MIN, a, true),
    partial: |cx, _, a, i| {
        // min(a, b) = a where a <= b.
        let (one, zero) = (cx.one(), cx.zero());
        let (p, q) = if i == 0 { (one, zero) } else { (zero, one) };
        sel(cx, handle::SELECT_LE, [a[0], a[1], p, q])
    },
    kinks: |cx, a| Ok(vec![cx.sub(a[0], a[1])]),
    series: Series::Taylor,
    text: None,
    latex: Some(&[
        Tpl::S("\\min\\left("),
        Tpl::A(0),
        Tpl::S(", "),
        Tpl::A(1),
        Tpl::S("\\right)"),
    ]),
    rust: Rs::Real("min"),
};

pub(crate) static MAX: Builtin = Builtin {
    name: "max",
    arity: 2,
    eval: |a| real::max(a[0], a[1]),
    canon: |cx, a| minmax(cx, handle::MAX, a, false),
    partial: |cx, _, a, i| {
        // max(a, b) = a where b <= a.
        let (one, zero) = (cx.one(), cx.zero());
        let (p, q) = if i == 0 { (one, zero) } else { (zero, one) };
        sel(cx, handle::SELECT_LE, [a[1], a[0], p, q])
    },
    kinks: |cx, a| Ok(vec![cx.sub(a[0], a[1])]),
    series: Series::Taylor,
    text: None,
    latex: Some(&[
        Tpl::S("\\max\\left("),
        Tpl::A(0),
        Tpl::S(", "),
        Tpl::A(1),
        Tpl::S("\\right)"),
    ]),
    rust: Rs::Real("max"),
};

pub(crate) static CLAMP: Builtin = Builtin {
    name: "clamp",
    arity: 3,
    eval: |a| real::clamp(a[0], a[1], a[2]),
    canon: |cx, a| {
        if let (Some(lo), Some(hi)) = (num(cx, a[1]), num(cx, a[2])) {
            if hi.sub(&lo).is_negative() {
                return Err(Error::Domain {
                    function: "clamp".into(),
                    reason: format!("the lower bound {lo} is above the upper bound {hi}"),
                });
            }
            if let Some(x) = num(cx, a[0]) {
                let v = if x.sub(&lo).is_negative() {
                    lo
                } else if hi.sub(&x).is_negative() {
                    hi
                } else {
                    x
                };
                return Ok(Some(cx.num(v)));
            }
        }
        Ok(None)
    },
    partial: |cx, _, a, i| {
        let (one, zero) = (cx.one(), cx.zero());
        match i {
            // x where lo <= x <= hi
            0 => {
                let inner = sel(cx, handle::SELECT_LT, [a[2], a[0], zero, one])?;
                sel(cx, handle::SELECT_LT, [a[0], a[1], zero, inner])
            }
            1 => sel(cx, handle::SELECT_LT, [a[0], a[1], one, zero]),
            _ => sel(cx, handle::SELECT_LT, [a[2], a[0], one, zero]),
        }
    },
    kinks: |cx, a| Ok(vec![cx.sub(a[0], a[1]), cx.sub(a[0], a[2])]),
    series: Series::Taylor,
    text: None,
    latex: None,
    rust: Rs::Real("clamp"),
};

pub(crate) static DEADZONE: Builtin = Builtin {
    name: "deadzone",
    arity: 2,
    eval: |a| real::deadzone(a[0], a[1]),
    canon: |cx, a| {
        if let Some(d) = num(cx, a[1]) {
            if d.is_negative() {
                return Err(Error::Domain {
                    function: "deadzone".into(),
                    reason: format!("a negative width {d} (the dead band is |x| <= width)"),
                });
            }
            if d.is_zero() {
                return Ok(Some(a[0]));
            }
            if let Some(x) = num(cx, a[0]) {
                let v = if x.sub(&d).is_positive() {
                    x.sub(&d)
                } else if x.add(&d).is_negative() {
                    x.add(&d)
                } else {
                    Rational::zero()
                };
                return Ok(Some(cx.num(v)));
            }
        }
        // Inside the band at zero (the width is never negative).
        if cx.is_zero(a[0]) {
            return Ok(Some(cx.zero()));
        }
        odd(cx, handle::DEADZONE, a)
    },
    partial: |cx, _, a, i| {
        let (one, zero) = (cx.one(), cx.zero());
        let ax = cx.call(handle::ABS, &[a[0]])?;
        match i {
            0 => sel(cx, handle::SELECT_LE, [ax, a[1], zero, one]),
            _ => {
                // -sign(x) outside the band, 0 inside.
                let s = cx.call(handle::SIGN, &[a[0]])?;
                let ms = cx.neg(s);
                sel(cx, handle::SELECT_LE, [ax, a[1], zero, ms])
            }
        }
    },
    kinks: |cx, a| Ok(vec![cx.sub(a[0], a[1]), cx.add(a[0], a[1])]),
    series: Series::Deadzone,
    text: None,
    latex: None,
    rust: Rs::Real("deadzone"),
};

/// The canonical form of a selection: a decided comparison picks its branch, equal
/// branches collapse.
fn select(cx: &mut Context, a: &[Id], strict: bool) -> Result<Option<Id>> {
    if a[2] == a[3] {
        return Ok(Some(a[2]));
    }
    let d = cx.sub(a[0], a[1]);
    if let Some(r) = num(cx, d) {
        let holds = r.is_negative() || (!strict && r.is_zero());
        return Ok(Some(if holds { a[2] } else { a[3] }));
    }
    Ok(None)
}

/// The derivative of a selection in its branches (its comparison only jumps).
fn select_partial(cx: &mut Context, f: Func, a: &[Id], i: usize) -> Result<Id> {
    let (one, zero) = (cx.one(), cx.zero());
    match i {
        0 | 1 => Ok(zero),
        2 => sel(cx, f, [a[0], a[1], one, zero]),
        _ => sel(cx, f, [a[0], a[1], zero, one]),
    }
}

pub(crate) static SELECT_LT: Builtin = Builtin {
    name: "select_lt",
    arity: 4,
    eval: |a| real::select_lt(a[0], a[1], a[2], a[3]),
    canon: |cx, a| select(cx, a, true),
    partial: |cx, _, a, i| select_partial(cx, handle::SELECT_LT, a, i),
    kinks: |cx, a| Ok(vec![cx.sub(a[0], a[1])]),
    series: Series::Taylor,
    text: Some(&[
        Tpl::S("select("),
        Tpl::A(0),
        Tpl::S(" < "),
        Tpl::A(1),
        Tpl::S(", "),
        Tpl::A(2),
        Tpl::S(", "),
        Tpl::A(3),
        Tpl::S(")"),
    ]),
    latex: Some(&[
        Tpl::S("\\begin{cases} "),
        Tpl::A(2),
        Tpl::S(" & "),
        Tpl::A(0),
        Tpl::S(" < "),
        Tpl::A(1),
        Tpl::S(" \\\\ "),
        Tpl::A(3),
        Tpl::S(" & \\text{otherwise} \\end{cases}"),
    ]),
    rust: Rs::Real("select_lt"),
};

pub(crate) static SELECT_LE: Builtin = Builtin {
    name: "select_le",
    arity: 4,
    eval: |a| real::select_le(a[0], a[1], a[2], a[3]),
    canon: |cx, a| select(cx, a, false),
    partial: |cx, _, a, i| select_partial(cx, handle::SELECT_LE, a, i),
    kinks: |cx, a| Ok(vec![cx.sub(a[0], a[1])]),
    series: Series::Taylor,
    text: Some(&[
        Tpl::S("select("),
        Tpl::A(0),
        Tpl::S(" <= "),
        Tpl::A(1),
        Tpl::S(", "),
        Tpl::A(2),
        Tpl::S(", "),
        Tpl::A(3),
        Tpl::S(")"),
    ]),
    latex: Some(&[
        Tpl::S("\\begin{cases} "),
        Tpl::A(2),
        Tpl::S(" & "),
        Tpl::A(0),
        Tpl::S(" \\le "),
        Tpl::A(1),
        Tpl::S(" \\\\ "),
        Tpl::A(3),
        Tpl::S(" & \\text{otherwise} \\end{cases}"),
    ]),
    rust: Rs::Real("select_le"),
};

/// `nonlinear_only(x)`: the value `x` in the nonlinear equations (its derivative is
/// one, so Jacobians of the nonlinear equations keep it), nothing in a series about
/// the operating point, so the linear equations drop it. A term whose linearisation
/// is not defined (a kink at the operating point) or not wanted is written inside it.
pub(crate) static NONLINEAR_ONLY: Builtin = Builtin {
    name: "nonlinear_only",
    arity: 1,
    eval: |a| real::nonlinear_only(a[0]),
    canon: |cx, a| {
        if cx.is_zero(a[0]) {
            return Ok(Some(a[0]));
        }
        // nonlinear_only(nonlinear_only(x)) is nonlinear_only(x).
        if let crate::Node::Call(f, _) = cx.node(a[0])
            && *f == handle::NONLINEAR_ONLY
        {
            return Ok(Some(a[0]));
        }
        Ok(None)
    },
    partial: |cx, _, _, _| Ok(cx.one()),
    kinks: none,
    series: Series::Drop,
    text: None,
    latex: Some(&[
        Tpl::S(r"\left\{"),
        Tpl::A(0),
        Tpl::S(r"\right\}_{\mathrm{nl}}"),
    ]),
    rust: Rs::Real("nonlinear_only"),
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Every handle constant names the entry at its position.
    #[test]
    fn handles_match_the_table() {
        let named = [
            (Func::SIN, "sin"),
            (Func::COS, "cos"),
            (Func::TAN, "tan"),
            (Func::SQRT, "sqrt"),
            (handle::ABS, "abs"),
            (handle::SIGN, "sign"),
            (handle::EXP, "exp"),
            (handle::TANH, "tanh"),
            (handle::ATAN, "atan"),
            (handle::HYPOT, "hypot"),
            (handle::MIN, "min"),
            (handle::MAX, "max"),
            (handle::DEADZONE, "deadzone"),
            (handle::SELECT_LT, "select_lt"),
            (handle::SELECT_LE, "select_le"),
            (handle::NONLINEAR_ONLY, "nonlinear_only"),
        ];
        for (f, name) in named {
            assert_eq!(BUILTINS[f.index()].name, name);
        }
    }
}
