//! The symbolic linear solver against known inverses and closed forms.

use kane_core::{Context, Error, Id, Rational, Role, Symbol};

fn syms(cx: &mut Context, names: &[&str]) -> Vec<Id> {
    names.iter().map(|n| cx.parameter(n).unwrap()).collect()
}

fn eval(cx: &Context, e: Id, vals: &[(Symbol, f64)]) -> f64 {
    cx.eval(e, &|s| vals.iter().find(|v| v.0 == s).map(|v| v.1))
        .unwrap()
}

#[test]
fn two_by_two_matches_the_adjugate_formula() {
    let mut cx = Context::new();
    let v = syms(&mut cx, &["a", "b", "c", "d"]);
    let (a, b, c, d) = (v[0], v[1], v[2], v[3]);
    let (one, zero) = (cx.one(), cx.zero());
    let x = cx
        .solve_linear(
            &[vec![a, b], vec![c, d]],
            &[vec![one, zero], vec![zero, one]],
            None,
        )
        .unwrap();
    // inverse = 1/(ad - bc) [[d, -b], [-c, a]]
    let ad = cx.mul(a, d);
    let bc = cx.mul(b, c);
    let det = cx.sub(ad, bc);
    let nb = cx.neg(b);
    let nc = cx.neg(c);
    let expected = [[d, nb], [nc, a]];
    let vals: Vec<(Symbol, f64)> = ["a", "b", "c", "d"]
        .iter()
        .zip([1.3, -0.7, 0.4, 2.1])
        .map(|(n, x)| (cx.lookup(n).unwrap(), x))
        .collect();
    for i in 0..2 {
        for j in 0..2 {
            let e = cx.div(expected[i][j], det).unwrap();
            let (got, want) = (eval(&cx, x[i][j], &vals), eval(&cx, e, &vals));
            assert!(
                (got - want).abs() < 1e-12,
                "entry ({i},{j}): {got} vs {want}"
            );
        }
    }
}

#[test]
fn hilbert_matrix_inverse_is_exact() {
    // The inverse of the 4x4 Hilbert matrix has known integer entries.
    let mut cx = Context::new();
    let h: Vec<Vec<Id>> = (0..4)
        .map(|i| (0..4).map(|j| cx.rational(1, i + j + 1).unwrap()).collect())
        .collect();
    let id: Vec<Vec<Id>> = (0..4)
        .map(|i| (0..4).map(|j| cx.int(i64::from(i == j))).collect())
        .collect();
    let inv = cx.solve_linear(&h, &id, None).unwrap();
    let known = [
        [16, -120, 240, -140],
        [-120, 1200, -2700, 1680],
        [240, -2700, 6480, -4200],
        [-140, 1680, -4200, 2800],
    ];
    for i in 0..4 {
        for j in 0..4 {
            assert_eq!(
                cx.as_number(inv[i][j]),
                Some(&Rational::from_int(known[i][j])),
                "entry ({i},{j})"
            );
        }
    }
}

#[test]
fn pivoting_avoids_an_entry_that_vanishes_identically() {
    // The (0,0) entry sin^2 + cos^2 - 1 is zero but not canonically so; the solver must
    // not divide by it.
    let mut cx = Context::new();
    let q = cx.symbol("q", Role::Coordinate).unwrap();
    let q = cx.sym(q);
    let s = cx.sin(q);
    let c = cx.cos(q);
    let s2 = cx.pow(s, 2).unwrap();
    let c2 = cx.pow(c, 2).unwrap();
    let m1 = cx.int(-1);
    let z = cx.sum([s2, c2, m1]);
    let (one, two) = (cx.one(), cx.int(2));
    let x = cx
        .solve_linear(
            &[vec![z, one], vec![one, one]],
            &[vec![one], vec![two]],
            None,
        )
        .unwrap();
    let v = [
        cx.eval(x[0][0], &|_| Some(0.3)).unwrap(),
        cx.eval(x[1][0], &|_| Some(0.3)).unwrap(),
    ];
    assert!(
        (v[0] - 1.0).abs() < 1e-12 && (v[1] - 1.0).abs() < 1e-12,
        "{v:?}"
    );
}

#[test]
fn singular_systems_name_the_undetermined_unknowns() {
    let mut cx = Context::new();
    let v = syms(&mut cx, &["a", "b"]);
    let (a, b) = (v[0], v[1]);
    let two = cx.int(2);
    let two_a = cx.mul(two, a);
    let two_b = cx.mul(two, b);
    let one = cx.one();
    let err = cx
        .solve_linear(
            &[vec![a, b], vec![two_a, two_b]],
            &[vec![one], vec![one]],
            Some(&["u1".to_string(), "u6".to_string()]),
        )
        .unwrap_err();
    assert_eq!(
        err,
        Error::SingularSystem {
            unknowns: vec!["u6".into()],
            rank: 1
        }
    );
    assert!(err.to_string().contains("u6"));
}

#[test]
fn affine_equations_solve_for_dependent_speeds() {
    // u1 + u2 = V, u1 - u2 = 2 w  ->  u1 = V/2 + w, u2 = V/2 - w.
    let mut cx = Context::new();
    let u1 = cx.symbol("u1", Role::Speed).unwrap();
    let u2 = cx.symbol("u2", Role::Speed).unwrap();
    let v = cx.parameter("V").unwrap();
    let w = cx.parameter("w").unwrap();
    let (x1, x2) = (cx.sym(u1), cx.sym(u2));
    let s = cx.sum([x1, x2]);
    let e1 = cx.sub(s, v);
    let d = cx.sub(x1, x2);
    let two = cx.int(2);
    let tw = cx.mul(two, w);
    let e2 = cx.sub(d, tw);
    let sol = cx.solve_affine(&[e1, e2], &[u1, u2]).unwrap();
    let sol: Vec<Id> = sol.iter().map(|&e| cx.expand(e).unwrap()).collect();
    assert_eq!(cx.to_text(sol[0]), "V/2 + w");
    assert_eq!(cx.to_text(sol[1]), "V/2 - w");
    // Not linear: u1^2 is named in the error.
    let sq = cx.pow(x1, 2).unwrap();
    let bad = cx.sub(sq, v);
    let err = cx.solve_affine(&[bad, e2], &[u1, u2]).unwrap_err();
    assert!(
        matches!(err, Error::NotLinear { ref term, .. } if term == "u1^2"),
        "{err}"
    );
}

#[test]
fn eight_unknowns_stay_polynomial_in_size() {
    // A dense 8x8 system of distinct symbols: the DAG of the solution grows like n^3,
    // far below the n! terms of a cofactor expansion (8! = 40320 per determinant).
    let mut cx = Context::new();
    let n = 8;
    let a: Vec<Vec<Id>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| cx.parameter(&format!("a{i}_{j}")).unwrap())
                .collect()
        })
        .collect();
    let b: Vec<Vec<Id>> = (0..n)
        .map(|i| vec![cx.parameter(&format!("b{i}")).unwrap()])
        .collect();
    let x = cx.solve_linear(&a, &b, None).unwrap();
    let roots: Vec<Id> = x.iter().map(|r| r[0]).collect();
    let size = cx.dag_size(&roots);
    assert!(size < 4 * n * n * n, "solution DAG has {size} nodes");
    // Residual A x - b vanishes numerically at a random point.
    let val = |s: Symbol| -> Option<f64> {
        let name = cx.name(s);
        // splitmix64 of the name bytes: values in [-1, 1) with no linear pattern.
        let mut h = name
            .bytes()
            .fold(7u64, |h, c| h.wrapping_mul(31).wrapping_add(u64::from(c)));
        h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        h ^= h >> 31;
        let diagonal = name
            .strip_prefix('a')
            .and_then(|r| r.split_once('_'))
            .is_some_and(|(i, j)| i == j);
        Some(((h % 1000) as f64) / 500.0 - 1.0 + if diagonal { 4.0 } else { 0.0 })
    };
    let xs: Vec<f64> = roots.iter().map(|&r| cx.eval(r, &val).unwrap()).collect();
    for i in 0..n {
        let mut r = -cx.eval(b[i][0], &val).unwrap();
        for j in 0..n {
            r += cx.eval(a[i][j], &val).unwrap() * xs[j];
        }
        assert!(r.abs() < 1e-9, "row {i} residual {r}");
    }
}
