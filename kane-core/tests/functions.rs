//! The function table: every built-in's derivative against finite differences of its
//! own value, canonical folds, series about a point (and kinks), printing and parsing,
//! and a user's function.

use kane_core::{Context, Error, Id, Orders, Role, RustForm, Symbol, UserFunction};

/// A context with `x` and `y` (coordinates) and `d` (a parameter).
fn cx3() -> (Context, Symbol, Symbol, Symbol) {
    let mut cx = Context::new();
    let x = cx.symbol("x", Role::Coordinate).unwrap();
    let y = cx.symbol("y", Role::Coordinate).unwrap();
    let d = cx.symbol("d", Role::Parameter).unwrap();
    (cx, x, y, d)
}

#[track_caller]
fn text(cx: &mut Context, e: &str) -> String {
    let id = cx.parse(e).unwrap();
    cx.to_text(id)
}

/// Points (one per argument) away from every kink of the built-ins.
const POINTS: [[f64; 4]; 5] = [
    [0.7, 1.3, -0.4, 2.1],
    [-1.1, 0.6, 1.7, -0.3],
    [2.3, -0.8, 0.5, 1.9],
    [0.35, 0.95, -1.6, 0.25],
    [-0.45, -1.35, 0.9, 1.15],
];

#[test]
fn every_derivative_matches_finite_differences_of_the_value() {
    let (mut cx, ..) = cx3();
    let names = cx.functions();
    assert!(names.len() >= 18, "{names:?}");
    let args: Vec<Symbol> = (0..4)
        .map(|i| cx.symbol(&format!("a{i}"), Role::Coordinate).unwrap())
        .collect();
    for (name, arity) in names {
        let f = cx.function(&name).unwrap();
        let ids: Vec<Id> = args[..arity].iter().map(|s| cx.sym(*s)).collect();
        // ln and sqrt need positive arguments; the points are shifted for them.
        let call = cx.call(f, &ids).unwrap();
        let positive = matches!(name.as_str(), "ln" | "sqrt");
        for point in POINTS {
            let mut p = point;
            if positive {
                p.iter_mut().for_each(|v| *v = v.abs() + 0.1);
            }
            // The bounds of `clamp` in order, the width of `deadzone` not negative.
            if name == "clamp" {
                p[1] = -p[1].abs() - 0.1;
                p[2] = p[2].abs() + 0.1;
            }
            if name == "deadzone" {
                p[1] = p[1].abs();
            }
            let at = |s: Symbol, shift: Option<(usize, f64)>| {
                args.iter().position(|a| *a == s).map(|i| {
                    let h = shift.filter(|(j, _)| *j == i).map_or(0.0, |(_, h)| h);
                    p[i] + h
                })
            };
            for (i, s) in args[..arity].iter().enumerate() {
                let d = cx.diff(call, *s).unwrap();
                let exact = cx.eval(d, &|t| at(t, None)).unwrap();
                let h = 1e-6;
                let up = cx.eval(call, &|t| at(t, Some((i, h)))).unwrap();
                let down = cx.eval(call, &|t| at(t, Some((i, -h)))).unwrap();
                let fd = (up - down) / (2.0 * h);
                assert!(
                    (exact - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                    "d {name} / d arg{i} at {p:?}: {exact} against {fd}"
                );
            }
        }
    }
}

#[test]
fn calls_fold_and_keep_their_symmetries() {
    let (mut cx, ..) = cx3();
    for (input, expected) in [
        ("abs(-3)", "3"),
        ("abs(-x)", "abs(x)"),
        ("abs(abs(x))", "abs(x)"),
        ("sign(-2)", "-1"),
        ("sign(-x)", "-sign(x)"),
        ("min(y, x)", "min(x, y)"),
        ("max(x, x)", "x"),
        ("min(2, 3)", "2"),
        ("max(2, 3)", "3"),
        ("deadzone(0, d)", "0"),
        ("deadzone(x, 0)", "x"),
        ("deadzone(-x, d)", "-deadzone(x, d)"),
        ("deadzone(5, 2)", "3"),
        ("deadzone(-1, 2)", "0"),
        ("hypot(3, 4)", "5"),
        ("hypot(-x, 0)", "abs(x)"),
        ("clamp(5, 0, 1)", "1"),
        ("clamp(1/2, 0, 1)", "1/2"),
        ("exp(0)", "1"),
        ("ln(1)", "0"),
        ("ln(exp(x))", "x"),
        ("tanh(-x)", "-tanh(x)"),
        ("atan(-x)", "-atan(x)"),
        ("select(1 < 2, x, y)", "x"),
        ("select(2 <= 2, x, y)", "x"),
        ("select(3 > 4, x, y)", "y"),
        ("select(x < d, y, y)", "y"),
        ("select(x >= d, x, y)", "select(d <= x, x, y)"),
    ] {
        assert_eq!(text(&mut cx, input), expected, "{input}");
    }
}

#[test]
fn arguments_outside_the_domain_and_wrong_arities_are_errors() {
    let (mut cx, ..) = cx3();
    assert!(matches!(
        cx.parse("deadzone(x, -1)"),
        Err(Error::Domain { function, .. }) if function == "deadzone"
    ));
    assert!(matches!(cx.parse("ln(-2)"), Err(Error::Domain { .. })));
    assert!(matches!(cx.parse("ln(0)"), Err(Error::Domain { .. })));
    assert!(matches!(
        cx.parse("sqrt(-4)"),
        Err(Error::NegativeSqrt { .. })
    ));
    assert!(matches!(
        cx.parse("clamp(x, 2, 1)"),
        Err(Error::Domain { .. })
    ));
    let f = cx.function("atan2").unwrap();
    let one = cx.one();
    assert!(matches!(
        cx.call(f, &[one]),
        Err(Error::Arity {
            expected: 2,
            found: 1,
            ..
        })
    ));
}

#[test]
fn printing_round_trips_through_the_parser() {
    let (mut cx, ..) = cx3();
    for e in [
        "deadzone(x, d)*exp(-y)",
        "select(abs(x) <= d, 0, 1)",
        "atan2(y, 1 + x) + hypot(x, y)",
        "clamp(x, -d, d)/tanh(y)",
        "min(x, y) - max(x, d)*sign(y)",
        "ln(1 + x^2) + atan(y)",
    ] {
        let id = cx.parse(e).unwrap();
        let t = cx.to_text(id);
        let back = cx.parse(&t).unwrap();
        assert_eq!(back, id, "{e} printed as {t}");
    }
}

#[test]
fn latex_and_rust_forms() {
    let (mut cx, ..) = cx3();
    let e = cx
        .parse("abs(x) + select(x < d, y, 2*y) + deadzone(y, d)")
        .unwrap();
    let latex = cx.to_latex(e);
    assert!(latex.contains("\\left|x\\right|"), "{latex}");
    assert!(latex.contains("\\begin{cases}"), "{latex}");
    let src = cx
        .to_rust_source(&[e], &|s| format!("v_{}", cx.name(s)))
        .unwrap();
    let all = format!("{}{}", src.bindings, src.outputs[0]);
    assert!(all.contains("v_x.abs()"), "{all}");
    assert!(
        all.contains("::kane::core::func::real::select_lt(v_x, v_d, v_y, "),
        "{all}"
    );
    assert!(
        all.contains("::kane::core::func::real::deadzone(v_y, v_d)"),
        "{all}"
    );
    // A method on a literal receiver is called by path (`2.0.atan2(x)` does not type).
    let e = cx.parse("atan2(2, x)").unwrap();
    let src = cx.to_rust_source(&[e], &|_| "v".into()).unwrap();
    assert_eq!(src.outputs[0], "f64::atan2(2.0, v)");
}

/// Truncation to `order` in `x` and `y`.
fn series(cx: &mut Context, e: &str, order: u32) -> Result<String, Error> {
    let id = cx.parse(e)?;
    let x = cx.lookup("x")?;
    let y = cx.lookup("y")?;
    let orders = Orders::new().group("s", order, &[x, y]);
    let t = cx.truncate(id, &orders)?;
    Ok(cx.to_text(t))
}

#[test]
fn series_about_a_point_by_the_table() {
    let (mut cx, ..) = cx3();
    for (e, order, expected) in [
        ("exp(x)", 3, "1 + x + x^2/2 + x^3/6"),
        ("tanh(x)", 3, "x - x^3/3"),
        ("atan(x)", 3, "x - x^3/3"),
        ("ln(1 + x)", 2, "x - x^2/2"),
        ("abs(1 + x)", 2, "1 + x"),
        ("abs(-1 + x)", 1, "1 - x"),
        ("hypot(3 + x, 4)", 1, "5 + 3*x/5"),
        ("atan2(y, 1 + x)", 1, "y"),
        ("deadzone(y, d)", 1, "0"),
        ("deadzone(2 + x, 1)", 1, "1 + x"),
        ("min(x, 1)", 1, "x"),
        ("max(x, 1)", 1, "1"),
        ("clamp(x, -1, 1)", 2, "x"),
        ("select(x < 1, 2*y, y)", 1, "2*y"),
    ] {
        assert_eq!(series(&mut cx, e, order).unwrap(), expected, "{e}");
    }
    // Inside the dead band the series is zero, assuming a positive width.
    let d = cx.parse("d").unwrap();
    assert!(cx.assumptions().iter().any(|a| a.positive == d));
    // A symbolic point keeps its branch as an expression, decided at run time.
    assert_eq!(
        series(&mut cx, "abs(d + x)", 1).unwrap(),
        "abs(d) + sign(d)*x"
    );
}

#[test]
fn a_series_at_a_kink_is_an_error_naming_it() {
    let (mut cx, ..) = cx3();
    for (e, at) in [
        ("abs(x)", "x"),
        ("sign(y)", "y"),
        ("min(x, y)", "x - y"),
        ("deadzone(1 + x, 1)", "x"),
        ("clamp(x, 0, 1)", "x"),
        ("select(x < 0, 1, y)", "x"),
        ("hypot(x, y)", "x^2 + y^2"),
    ] {
        match series(&mut cx, e, 1) {
            Err(Error::Kink { expr, at: found }) => {
                assert_eq!(found, at, "{e}: {expr}");
            }
            other => panic!("{e}: {other:?}"),
        }
    }
}

fn polach(a: &[f64]) -> f64 {
    a[0] / (1.0 + a[0] * a[0])
}

fn polach_d(a: &[f64]) -> f64 {
    let s = 1.0 + a[0] * a[0];
    (1.0 - a[0] * a[0]) / (s * s)
}

#[test]
fn a_users_function_differentiates_linearises_and_emits_by_its_path() {
    let (mut cx, x, ..) = cx3();
    let d = cx
        .user_function(UserFunction {
            name: "polach_d".into(),
            arity: 1,
            rust_path: "crate::polach_d".into(),
            partials: vec![None],
            eval: Some(polach_d),
        })
        .unwrap();
    let f = cx
        .user_function(UserFunction {
            name: "polach".into(),
            arity: 1,
            rust_path: "crate::polach".into(),
            partials: vec![Some(d)],
            eval: Some(polach),
        })
        .unwrap();
    let xe = cx.sym(x);
    let three = cx.int(3);
    let arg = cx.mul(three, xe);
    let e = cx.call(f, &[arg]).unwrap();
    let de = cx.diff(e, x).unwrap();
    assert_eq!(cx.to_text(de), "3*polach_d(3*x)");
    let v = cx.eval(de, &|_| Some(0.2)).unwrap();
    assert!((v - 3.0 * polach_d(&[0.6])).abs() < 1e-15);
    // Linearised about x = 0: polach(0) + 3 polach_d(0) x.
    let orders = Orders::new().group("s", 1, &[x]);
    let t = cx.truncate(e, &orders).unwrap();
    assert_eq!(cx.to_text(t), "polach(0) + 3*polach_d(0)*x");
    let src = cx.to_rust_source(&[e], &|_| "x".into()).unwrap();
    assert_eq!(src.outputs[0], "crate::polach(3.0 * x)");
    assert_eq!(cx.function("polach"), Some(f));
    // Its second derivative was not given.
    assert!(matches!(
        cx.diff(de, x),
        Err(Error::NoDerivative { function, argument: 0 }) if function == "polach_d"
    ));
    // A name is declared once.
    let again = UserFunction {
        name: "polach".into(),
        arity: 1,
        rust_path: "crate::polach".into(),
        partials: vec![None],
        eval: None,
    };
    assert!(matches!(
        cx.user_function(again),
        Err(Error::DuplicateName { .. })
    ));
    let _ = RustForm::Method("sin".into());
}

/// The fast `hypot` against the C library's, over magnitudes from 1e-300 to 1e300
/// (no overflow or underflow in the squares), and its special values.
#[test]
fn hypot_is_accurate_and_safe() {
    use kane_core::func::real::hypot;
    let mut worst = 0.0_f64;
    let mut v = 1e-300_f64;
    while v < 1e300 {
        for r in [0.0, 1e-20, 0.3, 0.7, 1.0, 3.0, 1e8] {
            let (x, y) = (v, -v * r);
            let want = x.hypot(y);
            let got = hypot(x, y);
            worst = worst.max((got - want).abs() / want);
        }
        v *= 7.3;
    }
    assert!(worst < 4.0 * f64::EPSILON, "{worst:e}");
    assert_eq!(hypot(0.0, 0.0), 0.0);
    assert_eq!(hypot(f64::INFINITY, f64::NAN), f64::INFINITY);
    assert!(hypot(f64::NAN, 1.0).is_nan());
    assert_eq!(hypot(-3.0, 4.0), 5.0);
}
