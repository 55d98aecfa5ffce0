//! Canonical forms: the simplifications the engine promises, checked on exact text.

use kane_core::{Context, Id, Rational, Role};

struct Fx {
    cx: Context,
    x: Id,
    y: Id,
    a: Id,
}

fn fx() -> Fx {
    let mut cx = Context::new();
    let x = cx.symbol("x", Role::Coordinate).unwrap();
    let y = cx.symbol("y", Role::Coordinate).unwrap();
    let a = cx.symbol("a", Role::Parameter).unwrap();
    let (x, y, a) = (cx.sym(x), cx.sym(y), cx.sym(a));
    Fx { cx, x, y, a }
}

#[track_caller]
fn check(cx: &Context, id: Id, expected: &str) {
    assert_eq!(cx.to_text(id), expected);
}

#[test]
fn like_terms_combine_and_numbers_fold() {
    let Fx { mut cx, x, y, .. } = fx();
    let two = cx.int(2);
    let three = cx.int(3);
    let t1 = cx.mul(two, x);
    let t2 = cx.mul(three, x);
    let s = cx.sum([t1, y, t2, two, three]);
    check(&cx, s, "5 + 5*x + y");
    let minus = cx.sub(s, y);
    let m5 = cx.int(-5);
    let back = cx.add(minus, m5);
    check(&cx, back, "5*x");
}

#[test]
fn zero_and_one_identities() {
    let Fx { mut cx, x, .. } = fx();
    let zero = cx.zero();
    let one = cx.one();
    assert_eq!(cx.add(x, zero), x);
    assert_eq!(cx.mul(x, one), x);
    assert_eq!(cx.mul(x, zero), zero);
    assert_eq!(cx.pow(x, 0).unwrap(), one);
    assert_eq!(cx.pow(x, 1).unwrap(), x);
    let d = cx.sub(x, x);
    assert_eq!(d, zero);
    let r = cx.div(x, x).unwrap();
    assert_eq!(r, one);
}

#[test]
fn powers_merge_and_cancel() {
    let Fx { mut cx, x, y, .. } = fx();
    let x2 = cx.pow(x, 2).unwrap();
    let x3 = cx.mul(x2, x);
    check(&cx, x3, "x^3");
    let p = cx.pow(x3, -2).unwrap();
    check(&cx, p, "1/x^6");
    let q = cx.product([p, x3, x3, y]);
    check(&cx, q, "y");
    let h = cx.rational(3, 4).unwrap();
    let r = cx.product([h, x, y]);
    let r = cx.div(r, x2).unwrap();
    check(&cx, r, "3*y/(4*x)");
}

#[test]
fn trig_symmetry() {
    let Fx { mut cx, x, y, .. } = fx();
    let mx = cx.neg(x);
    let s = cx.sin(mx);
    let sx = cx.sin(x);
    let nsx = cx.neg(sx);
    assert_eq!(s, nsx);
    let c = cx.cos(mx);
    assert_eq!(c, cx.cos(x));
    let t = cx.tan(mx);
    let tx = cx.tan(x);
    assert_eq!(t, cx.neg(tx));
    // Sums are odd-symmetric too: sin(y - x) = -sin(x - y).
    let a = cx.sub(y, x);
    let b = cx.sub(x, y);
    let sa = cx.sin(a);
    let sb = cx.sin(b);
    assert_eq!(sa, cx.neg(sb));
    assert_eq!(cx.cos(a), cx.cos(b));
    let zero = cx.zero();
    assert_eq!(cx.sin(zero), zero);
    assert_eq!(cx.cos(zero), cx.one());
}

#[test]
fn sqrt_rules() {
    let Fx { mut cx, x, .. } = fx();
    let four = cx.rational(4, 9).unwrap();
    let s = cx.sqrt(four).unwrap();
    check(&cx, s, "2/3");
    let sx = cx.sqrt(x).unwrap();
    let sq = cx.pow(sx, 2).unwrap();
    assert_eq!(sq, x);
    let cube = cx.pow(sx, 3).unwrap();
    check(&cx, cube, "sqrt(x)*x");
    let two = cx.int(2);
    let s2 = cx.sqrt(two).unwrap();
    let p = cx.mul(s2, s2);
    assert_eq!(p, two);
    let m = cx.int(-1);
    assert!(cx.sqrt(m).is_err());
}

#[test]
fn equal_expressions_share_one_id_whatever_the_order() {
    let Fx { mut cx, x, y, a } = fx();
    let s1 = cx.sin(x);
    let e1 = {
        let p = cx.product([a, s1, y]);
        cx.sum([p, x, a])
    };
    let e2 = {
        let s = cx.sin(x);
        let p = cx.product([y, s, a]);
        cx.sum([a, p, x])
    };
    assert_eq!(e1, e2);
}

#[test]
fn exact_rationals_do_not_overflow() {
    let mut cx = Context::new();
    let big = cx.num(Rational::from_int(i64::MAX));
    let sq = cx.mul(big, big);
    let back = cx.div(sq, big).unwrap();
    assert_eq!(back, big);
    // (2^63 - 1)^8, the reference value computed by Python big integers.
    let p = cx.pow(big, 8).unwrap();
    assert_eq!(
        cx.to_text(p),
        "52374249726338269874783614880766155793371912454611337886264179577532000370919343764787541041733925104025910035567032750922845842742640075519159173120001"
    );
}
