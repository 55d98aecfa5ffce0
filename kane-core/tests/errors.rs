//! Bad input gives typed errors that print the offending expression, never panics.

use kane_core::{Context, Error, Orders, Role};

#[test]
fn division_by_an_identically_zero_expression() {
    let mut cx = Context::new();
    let x = cx.parameter("x").unwrap();
    let y = cx.parameter("y").unwrap();
    let d = cx.sub(y, y);
    let err = cx.div(x, d).unwrap_err();
    assert_eq!(err, Error::DivisionByZero { expr: "0".into() });
    // Substituting a zero under a division is caught too, naming the divided term.
    let r = cx.recip(y).unwrap();
    let e = cx.add(x, r);
    let zero = cx.zero();
    let err = cx.subs(e, &[(y, zero)]).unwrap_err();
    assert!(matches!(err, Error::DivisionByZero { .. }), "{err}");
    assert!(cx.rational(1, 0).is_err());
    assert!(cx.pow(zero, -2).is_err());
}

#[test]
fn truncation_in_an_unknown_or_repeated_symbol() {
    let mut cx = Context::new();
    let x = cx.symbol("x", Role::Coordinate).unwrap();
    let err = Orders::new()
        .group_named(&cx, "states", 1, &["x", "psi"])
        .unwrap_err();
    assert_eq!(err, Error::UnknownSymbol { name: "psi".into() });
    assert_eq!(err.to_string(), "unknown symbol `psi`");
    let e = cx.sym(x);
    let o = Orders::new().group("a", 1, &[x]).group("b", 2, &[x]);
    let err = cx.truncate(e, &o).unwrap_err();
    assert!(matches!(err, Error::BadTruncation { .. }), "{err}");
    let o = Orders::new().group("empty", 1, &[]);
    assert!(matches!(
        cx.truncate(e, &o),
        Err(Error::BadTruncation { .. })
    ));
}

#[test]
fn expansion_about_a_singular_point() {
    let mut cx = Context::new();
    let xs = cx.symbol("x", Role::Coordinate).unwrap();
    let x = cx.sym(xs);
    let a = cx.parameter("a").unwrap();
    let r = cx.recip(x).unwrap();
    let e = cx.mul(a, r);
    let o = Orders::new().group("x", 1, &[xs]);
    let err = cx.truncate(e, &o).unwrap_err();
    assert_eq!(err, Error::NotAnalytic { expr: "x".into() });
    assert!(err.to_string().contains("not analytic"), "{err}");
    let s = cx.sqrt(x).unwrap();
    assert!(matches!(cx.truncate(s, &o), Err(Error::NotAnalytic { .. })));
    // Fine about a non-zero point: 1/(a + x) = 1/a - x/a^2 + ...
    let ax = cx.add(a, x);
    let r = cx.recip(ax).unwrap();
    let t = cx.truncate(r, &o).unwrap();
    assert_eq!(cx.to_text(t), "1/a - x/a^2");
}

#[test]
fn coefficients_of_a_non_polynomial() {
    let mut cx = Context::new();
    let xs = cx.symbol("x", Role::Coordinate).unwrap();
    let x = cx.sym(xs);
    let s = cx.sin(x);
    let err = cx.coefficients(s, &[xs]).unwrap_err();
    assert_eq!(
        err,
        Error::NotPolynomial {
            expr: "sin(x)".into(),
            symbol: "x".into()
        }
    );
    let r = cx.recip(x).unwrap();
    assert!(matches!(
        cx.coefficients(r, &[xs]),
        Err(Error::NotPolynomial { .. })
    ));
}

#[test]
fn roles_handles_and_values() {
    let mut cx = Context::new();
    cx.symbol("q", Role::Coordinate).unwrap();
    assert_eq!(
        cx.symbol("q", Role::Speed).unwrap_err(),
        Error::SymbolRoleConflict { name: "q".into() }
    );
    let m = cx.int(-4);
    assert_eq!(
        cx.sqrt(m).unwrap_err(),
        Error::NegativeSqrt { expr: "-4".into() }
    );
    let q = cx.lookup("q").unwrap();
    let e = cx.sym(q);
    assert_eq!(
        cx.eval(e, &|_| None).unwrap_err(),
        Error::UnboundSymbol { name: "q".into() }
    );
    // Handles from a bigger context are rejected, not indexed out of bounds.
    let mut big = Context::new();
    for k in 0..10 {
        big.parameter(&format!("p{k}")).unwrap();
    }
    let foreign_sym = big.lookup("p9").unwrap();
    let foreign_id = big.sym(foreign_sym);
    let mut small = Context::new();
    assert!(matches!(
        small.diff(small.one(), foreign_sym),
        Err(Error::ForeignHandle { .. })
    ));
    assert!(matches!(
        small.expand(foreign_id),
        Err(Error::ForeignHandle { .. })
    ));
    assert!(matches!(
        small.truncate(small.one(), &Orders::new().group("g", 1, &[foreign_sym])),
        Err(Error::ForeignHandle { .. })
    ));
    // Infallible builders read a foreign id as the reserved `<foreign>` symbol.
    let e = small.add(foreign_id, foreign_id);
    assert_eq!(small.to_text(e), "2*<foreign>");
    let e = small.sin(foreign_id);
    assert_eq!(small.to_text(foreign_id), "<foreign>");
    assert_eq!(small.name(foreign_sym), "<foreign>");
    assert!(matches!(
        small.eval(e, &|_| None),
        Err(Error::UnboundSymbol { ref name }) if name == "<foreign>"
    ));
    assert_eq!(small.symbols().count(), 0);
}
