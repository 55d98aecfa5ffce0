//! The bad-input suite of `kane::model!`: one minimal model per mistake under
//! `tests/ui/`, each with the compiler output it must give (`.stderr`). Regenerate
//! with `TRYBUILD=overwrite cargo test --test ui` and read the diff.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
