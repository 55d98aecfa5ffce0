//! The README's walkthrough, run: the wagon declared in `src/main.rs` (a crate outside
//! the `models` crate, as a user's would be) through its command line, against the
//! shipped `models::Wagon` (the same physics declared independently), and the README
//! quoting `src/main.rs` verbatim.

use kane::LinearModel;
use serde_json::Value;

#[path = "../src/main.rs"]
#[allow(dead_code)]
mod wagon;

fn run(args: &[&str]) -> (u8, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let mut all = vec!["wagon"];
    all.extend_from_slice(args);
    let code = kane::cli::run_with(wagon::MyWagon::loaded(), all, &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

#[test]
fn the_walkthrough_wagon_hunts_where_the_shipped_wagon_does() {
    let (code, out, err) = run(&["--json", "critical-speed", "--hi", "60"]);
    assert_eq!(code, 0, "{err}");
    let j: Value = serde_json::from_str(&out).unwrap();
    let shipped = models::Wagon::freight().stability(1.0, 60.0).unwrap();
    let mine = j["critical_speed"].as_f64().unwrap();
    let theirs = shipped.critical_speed().unwrap().speed;
    assert!((mine - theirs).abs() < 1e-9 * theirs, "{mine} vs {theirs}");
    assert_eq!(
        j["changes"].as_array().unwrap().len(),
        shipped.changes.len(),
        "every window"
    );
    assert_eq!(j["certified"], true);
}

#[test]
fn the_walkthrough_root_locus_has_every_eigenvalue() {
    let (code, out, err) = run(&["root-locus", "--lo", "1", "--hi", "60", "--points", "5"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    // A header, then one line per eigenvalue per speed.
    let n = wagon::MyWagon::STATE_NAMES.len();
    assert_eq!(lines.len(), 1 + 5 * n, "{out}");
}

#[test]
fn the_readme_quotes_the_walkthrough_verbatim() {
    let readme = include_str!("../../../README.md");
    let main = include_str!("../src/main.rs");
    assert!(
        readme.contains(main),
        "README.md must contain examples/wagon/src/main.rs verbatim"
    );
}
