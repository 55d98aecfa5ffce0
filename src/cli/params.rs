//! Parameter files of the command line: JSON or TOML (by the file's extension), each
//! parameter by name, its value a number, `"VALUE UNIT"`, or `{ value, unit }`; a unit
//! given in the file must be the model's (SI, radians aside; no conversion).

use crate::{ModelInfo, Parameter};
use kane_core::Unit;
use serde_json::Value;
use std::path::Path;

/// One value read from a file: the parameter, the value, and where it was written.
struct Entry {
    name: String,
    value: f64,
    unit: Option<String>,
    at: String,
}

/// `line L, column C` of the first place `key` is written as a key.
fn position(text: &str, key: &str, toml: bool) -> String {
    for (i, line) in text.lines().enumerate() {
        let found = if toml {
            let t = line.trim_start();
            let rest = t
                .strip_prefix(key)
                .or_else(|| t.strip_prefix(&format!("\"{key}\"")));
            rest.is_some_and(|r| r.trim_start().starts_with('='))
                .then(|| line.len() - t.len())
        } else {
            line.find(&format!("\"{key}\""))
        };
        if let Some(c) = found {
            return format!("line {}, column {}", i + 1, c + 1);
        }
    }
    "(position unknown)".to_string()
}

/// The entries of a file's text.
fn entries(path: &Path, text: &str) -> Result<Vec<Entry>, String> {
    let p = path.display();
    let toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let v: Value = if toml {
        let t: toml::Table = toml::from_str(text).map_err(|e| {
            let at = e.span().map_or_else(String::new, |s| {
                let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                format!(" at line {line}")
            });
            format!("{p}: not TOML{at}: {}", e.message())
        })?;
        serde_json::to_value(t).map_err(|e| format!("{p}: {e}"))?
    } else {
        serde_json::from_str(text).map_err(|e| {
            format!(
                "{p}: not JSON at line {}, column {}: {e}",
                e.line(),
                e.column()
            )
        })?
    };
    let Value::Object(map) = v else {
        return Err(format!(
            "{p}: expected a table (an object) of parameter values by name"
        ));
    };
    let mut out = Vec::with_capacity(map.len());
    for (k, v) in &map {
        let at = position(text, k, toml);
        let bad = || {
            format!(
                "{p}, {at}: `{k}` is {v}, not a finite number: give a number, \"VALUE UNIT\" \
                 or {{ value = .., unit = \"..\" }}"
            )
        };
        let (value, unit) = match v {
            Value::Number(n) => (n.as_f64(), None),
            Value::String(s) => {
                let s = s.trim();
                let (num, unit) = s.split_once(char::is_whitespace).unwrap_or((s, ""));
                (num.parse::<f64>().ok(), Some(unit.trim().to_string()))
            }
            Value::Object(o) => {
                let value = o.get("value").and_then(Value::as_f64);
                let unit = o.get("unit").and_then(Value::as_str).map(str::to_string);
                if o.keys().any(|x| x != "value" && x != "unit")
                    || o.get("unit").is_some_and(|u| !u.is_string())
                {
                    return Err(bad());
                }
                (value, unit)
            }
            _ => (None, None),
        };
        let value = value.filter(|x| x.is_finite()).ok_or_else(bad)?;
        out.push(Entry {
            name: k.clone(),
            value,
            unit,
            at,
        });
    }
    Ok(out)
}

/// Every value of a parameter file, checked against the model's parameters and
/// units, by parameter: nothing is set unless the whole file is right.
pub fn read<M: ModelInfo>(
    path: &Path,
    lookup: &dyn Fn(&str) -> Result<&'static Parameter<M>, String>,
) -> Result<Vec<(&'static Parameter<M>, f64)>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let p = path.display();
    let mut out = Vec::new();
    for e in entries(path, &text)? {
        let param = lookup(&e.name).map_err(|m| format!("{p}, {}: {m}", e.at))?;
        if let Some(given) = e.unit.as_deref().filter(|u| !u.is_empty()) {
            let g = Unit::parse(given).map_err(|m| format!("{p}, {}: `{}`: {m}", e.at, e.name))?;
            match param.unit {
                Some(model_unit) => {
                    let want = Unit::parse(model_unit).map_err(|m| {
                        format!("the model's unit of `{}` is not a unit: {m}", e.name)
                    })?;
                    if !g.same(want) {
                        return Err(format!(
                            "{p}, {}: `{}` is given in {given}, but the model's unit is \
                             {model_unit}: give the value in {model_unit}",
                            e.at, e.name
                        ));
                    }
                }
                None => {
                    return Err(format!(
                        "{p}, {}: `{}` is given in {given}, but the model declares no unit for \
                         it: give a plain number",
                        e.at, e.name
                    ));
                }
            }
        }
        out.push((param, e.value));
    }
    Ok(out)
}
