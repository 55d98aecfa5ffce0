//! The layering of the generator and the crate boundaries, checked on the sources:
//! each module of kane-gen uses only modules of lower layers (no import circle), no
//! `#[path]` reaches into another crate, and kane-core never mentions syn.

use std::fs;
use std::path::{Path, PathBuf};

/// The layers of kane-gen, lowest first (see the crate documentation).
const LAYERS: &[(&str, u32)] = &[
    ("diag", 1),
    ("kinds", 1),
    ("ast", 2),
    ("parse", 3),
    ("compose", 4),
    ("scope", 5),
    ("eval", 6),
    ("sites", 6),
    ("units", 6),
    ("lower", 7),
    ("emit", 8),
    ("expand", 9),
    ("lib", 10),
];

fn layer(module: &str) -> u32 {
    LAYERS
        .iter()
        .find(|(m, _)| *m == module)
        .map(|p| p.1)
        .unwrap_or_else(|| panic!("module `{module}` has no layer: add it to LAYERS"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The top-level module of a file under `kane-gen/src`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).expect("under src");
    let first = rel.components().next().expect("a component");
    let name = first.as_os_str().to_string_lossy();
    name.trim_end_matches(".rs").to_string()
}

#[test]
fn each_module_uses_only_lower_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(files.len() > 20, "{files:?}");
    let mut violations = Vec::new();
    for f in &files {
        let me = module_of(&src, f);
        let text = fs::read_to_string(f).expect("readable");
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let mut rest = code;
            while let Some(at) = rest.find("crate::") {
                let after = &rest[at + "crate::".len()..];
                let used: String = after
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                rest = after;
                if used.is_empty() || used == me {
                    continue;
                }
                // `crate::{a, b}` lists: every name counts.
                if layer(&used) >= layer(&me) {
                    violations.push(format!(
                        "{}:{}: `{me}` (layer {}) uses `{used}` (layer {})",
                        f.display(),
                        i + 1,
                        layer(&me),
                        layer(&used)
                    ));
                }
            }
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}

#[test]
fn no_path_attribute_reaches_into_another_crate() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the workspace")
        .to_path_buf();
    let crates = ["kane-core", "kane-gen", "kane-derive", "models"];
    let mut files = Vec::new();
    for c in crates {
        rust_files(&root.join(c), &mut files);
    }
    for d in ["src", "tests"] {
        rust_files(&root.join(d), &mut files);
    }
    let mut violations = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(&root).expect("in the workspace");
        let home = match rel.components().next() {
            Some(c) if crates.iter().any(|k| c.as_os_str() == *k) => root.join(c),
            _ => root.clone(),
        };
        let text = fs::read_to_string(f).expect("readable");
        for (i, line) in text.lines().enumerate() {
            let Some(at) = line.find("#[path = \"") else {
                continue;
            };
            let target: String = line[at + 10..].chars().take_while(|c| *c != '"').collect();
            let resolved = f.parent().expect("a directory").join(&target);
            let resolved = fs::canonicalize(&resolved).unwrap_or(resolved);
            let inside = resolved.starts_with(&home)
                && (home != root || !crates.iter().any(|k| resolved.starts_with(root.join(k))));
            if !inside {
                violations.push(format!(
                    "{}:{}: #[path = \"{target}\"]",
                    rel.display(),
                    i + 1
                ));
            }
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}

#[test]
fn kane_core_never_depends_on_syn() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the workspace")
        .join("kane-core");
    let manifest = fs::read_to_string(root.join("Cargo.toml")).expect("manifest");
    let deps = manifest
        .split("[dev-dependencies]")
        .next()
        .unwrap_or_default();
    assert!(!deps.contains("syn"), "kane-core depends on syn");
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    for f in files {
        let text = fs::read_to_string(&f).expect("readable");
        assert!(!text.contains("syn::"), "{} mentions syn", f.display());
    }
}
