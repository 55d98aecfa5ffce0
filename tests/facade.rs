//! The facade re-exports the engine: a user crate needs only `kane`.

use kane::core::{Context, Orders, Role};

#[test]
fn engine_is_reachable_through_the_facade() {
    let mut cx = Context::new();
    let q = cx.symbol("q", Role::Coordinate).unwrap();
    let l = cx.parameter("l").unwrap();
    let qe = cx.sym(q);
    let s = cx.sin(qe);
    let e = cx.mul(l, s);
    // l*sin(q) to first order in q is l*q; its derivative in q is cos(q)*l (factors in canonical order).
    let t = cx.truncate(e, &Orders::new().group("q", 1, &[q])).unwrap();
    assert_eq!(cx.to_text(t), "l*q");
    let d = cx.diff(e, q).unwrap();
    assert_eq!(cx.to_text(d), "cos(q)*l");
}
