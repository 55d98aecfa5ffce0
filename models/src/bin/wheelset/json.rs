//! The results as JSON (serde_json).

use kane::core::analysis::{AnalysisError, Crossing, Direction, Stability};
use serde_json::{Map, Value, json};

use super::compute::{Results, Row};
use super::files::Written;

/// Rounded to four decimals (as the tables show two): stable text across machines.
fn round(x: f64) -> Value {
    json!((x * 1e4).round() / 1e4)
}

fn kmh(c: &Result<Crossing, AnalysisError>) -> Value {
    c.as_ref().map_or(Value::Null, |c| round(c.speed * 3.6))
}

fn hz(c: &Result<Crossing, AnalysisError>) -> Value {
    c.as_ref().map_or(Value::Null, |c| round(c.frequency_hz))
}

/// Every change and the stable windows, speeds scaled by `scale` (3.6 for km/h).
pub fn stability(s: &Result<Stability, AnalysisError>, scale: f64) -> Value {
    let s = match s {
        Ok(s) => s,
        Err(e) => return json!({ "error": e.to_string() }),
    };
    let changes: Vec<Value> = s
        .changes
        .iter()
        .map(|c| {
            json!({
                "speed": round(c.crossing.speed * scale),
                "direction": match c.crossing.direction {
                    Direction::BecomesUnstable => "destabilising",
                    Direction::BecomesStable => "stabilising",
                },
                "frequency_hz": round(c.crossing.frequency_hz),
                "unstable_roots": [c.unstable_roots.0, c.unstable_roots.1],
                "certified_bracket": c.certified_bracket.map(|(a, b)| json!([a * scale, b * scale])),
            })
        })
        .collect();
    let stable: Vec<Value> = s
        .stable_windows()
        .map(|w| json!([round(w.from * scale), round(w.to * scale)]))
        .collect();
    json!({
        "certified": s.certified(),
        "changes": changes,
        "stable_windows": stable,
        "uncertified": s.uncertified.iter().map(|(a, b)| json!([a * scale, b * scale])).collect::<Vec<_>>(),
    })
}

fn by_key(rows: &[Row], f: impl Fn(&Row) -> Value) -> Value {
    let mut m = Map::new();
    for r in rows {
        m.insert(r.key.to_string(), f(r));
    }
    Value::Object(m)
}

pub fn render(r: &Results, written: &Written, nonlinear: &Value) -> String {
    let mode = match &r.bogie_mode {
        Ok(m) => {
            let mut o = Map::new();
            for c in m {
                o.insert(
                    c.state.to_string(),
                    json!({"magnitude": round(c.magnitude()), "phase_deg": (c.phase_deg() * 100.0).round() / 100.0}),
                );
            }
            Value::Object(o)
        }
        Err(_) => Value::Null,
    };
    let figures: Vec<Value> = r
        .figures
        .iter()
        .chain(&r.bogie_figures)
        .map(|f| {
            let mut missing = Map::new();
            for c in &f.curves {
                let n = c.points.iter().filter(|p| p.result.is_err()).count();
                missing.insert(c.model.to_string(), json!(n));
            }
            json!({
                "id": f.spec.id,
                "parameter": f.range.parameter,
                "points": f.range.points,
                "points_without_critical_speed": missing,
            })
        })
        .collect();
    let claims: Vec<Value> = r
        .verdicts
        .iter()
        .map(|v| json!({"claim": v.claim, "printed_eq93": v.printed, "generated": v.generated}))
        .collect();
    let out = json!({
        "critical_speed_kmh": by_key(&r.rows, |row| kmh(&row.eig())),
        "critical_speed_kmh_routh": by_key(&r.rows, |row| kmh(&row.routh)),
        "stability_kmh": by_key(&r.rows, |row| stability(&row.stability, 3.6)),
        "hunting_frequency_hz": hz(&r.rows[0].eig()),
        "bogie": {
            "critical_speed_kmh": kmh(&r.bogie.eig()),
            "critical_speed_kmh_routh": kmh(&r.bogie.routh),
            "frequency_hz": hz(&r.bogie.eig()),
            "mode_at_onset": mode,
            "stability_kmh": stability(&r.bogie.stability, 3.6),
        },
        "wagon": {
            "critical_speed_ms": r.wagon.eig().map_or(Value::Null, |c| round(c.speed)),
            "stability_ms": stability(&r.wagon.stability, 1.0),
        },
        "bicycle": { "stability_ms": stability(&r.bicycle, 1.0) },
        "nonlinear": nonlinear,
        "figures": figures,
        "claims": claims,
        "files": written.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "file_errors": written.errors,
    });
    serde_json::to_string_pretty(&out).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// A sweep as JSON: the parameter, its values and each model's critical speed.
pub fn sweep(range: &models::sweep::Range, curves: &[models::sweep::Curve]) -> String {
    let values = range.values();
    let mut models = Map::new();
    for c in curves {
        let points: Vec<Value> = c
            .points
            .iter()
            .map(|p| match &p.result {
                Ok(x) => json!({"critical_speed_kmh": round(x.speed * 3.6), "frequency_hz": round(x.frequency_hz)}),
                Err(e) => json!({"critical_speed_kmh": Value::Null, "status": e.to_string()}),
            })
            .collect();
        models.insert(c.model.to_string(), Value::Array(points));
    }
    let out = json!({
        "parameter": range.parameter,
        "unit": range.unit,
        "values": values,
        "models": models,
    });
    serde_json::to_string_pretty(&out).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
