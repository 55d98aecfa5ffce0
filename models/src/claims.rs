//! The qualitative claims of the paper's section 5 about Figures 5-7, as checks on the
//! computed curves, for the printed eq. (93) and for the generated model.

use crate::figures::{Figure, WheelsetModel};
use crate::sweep::Curve;

/// One claim's verdict for each model.
#[derive(Clone, Debug)]
pub struct Verdict {
    /// The claim, in the paper's words where possible.
    pub claim: &'static str,
    /// Whether it holds for the printed eq. (93) ("this work" in the paper).
    pub printed: bool,
    /// Whether it holds for the generated model.
    pub generated: bool,
    /// The figures behind the verdicts.
    pub detail: String,
}

/// The `(value, km/h)` points of a curve that have a critical speed.
fn found(c: &Curve) -> Vec<(f64, f64)> {
    c.points
        .iter()
        .filter_map(|p| p.kmh().map(|k| (p.value, k)))
        .collect()
}

/// Every step up (`sign = 1`) or down (`-1`), up to a relative 1e-9 of noise.
fn monotone(pts: &[(f64, f64)], sign: f64) -> bool {
    pts.len() >= 2
        && pts
            .windows(2)
            .all(|w| sign * (w[1].1 - w[0].1) > -1e-9 * w[0].1)
}

/// Down to an interior minimum, then up.
fn valley(pts: &[(f64, f64)]) -> bool {
    let Some((i, _)) = pts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
    else {
        return false;
    };
    i > 0 && i + 1 < pts.len() && monotone(&pts[..=i], -1.0) && monotone(&pts[i..], 1.0)
}

/// Total relative spread `(max - min) / min`.
fn spread(pts: &[(f64, f64)]) -> f64 {
    let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let hi = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    (hi - lo) / lo
}

/// The first value at which `a` rises above `b` (both curves over one range).
fn overtakes(a: &Curve, b: &Curve) -> Option<f64> {
    a.points
        .iter()
        .zip(&b.points)
        .find(|(p, q)| matches!((p.kmh(), q.kmh()), (Some(x), Some(y)) if x > y))
        .map(|(p, _)| p.value)
}

fn curve(fig: &Figure, m: WheelsetModel) -> Option<&Curve> {
    fig.curves.iter().find(|c| c.model == m.key())
}

fn figure<'a>(figs: &'a [Figure], parameter: &str) -> Option<&'a Figure> {
    figs.iter().find(|f| f.range.parameter == parameter)
}

/// The section 5 claims checked on `figs` (the paper's figures with all three models;
/// a claim whose figure is missing is reported as not holding).
pub fn check(figs: &[Figure]) -> Vec<Verdict> {
    let gd = WheelsetModel::GargDukkipatiEq97;
    let on = |parameter: &str, test: &dyn Fn(&Figure, WheelsetModel) -> (bool, String)| {
        let Some(f) = figure(figs, parameter) else {
            return (false, false, format!("no figure of {parameter}"));
        };
        let (p, dp) = test(f, WheelsetModel::PrintedEq93);
        let (g, dg) = test(f, WheelsetModel::Generated);
        (p, g, format!("printed: {dp}; generated: {dg}"))
    };
    let shape = |parameter: &'static str, kind: &'static str| {
        move |f: &Figure, m: WheelsetModel| {
            let pts = curve(f, m).map(found).unwrap_or_default();
            let (first, last) = match (pts.first(), pts.last()) {
                (Some(a), Some(b)) => (a.1, b.1),
                _ => return (false, "no critical speed found".to_string()),
            };
            let ok = match kind {
                "down" => monotone(&pts, -1.0),
                "up" => monotone(&pts, 1.0) && last > first * 1.001,
                "valley" => valley(&pts),
                _ => spread(&pts) < 0.02,
            };
            let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            (
                ok,
                format!(
                    "{first:.1} -> {last:.1} km/h over {parameter}, minimum {lo:.1}, spread {:.2} %",
                    100.0 * spread(&pts)
                ),
            )
        }
    };
    let mut out = Vec::new();
    let mut push = |claim: &'static str, (printed, generated, detail): (bool, bool, String)| {
        out.push(Verdict {
            claim,
            printed,
            generated,
            detail,
        })
    };
    push(
        "the larger lambda the smaller V_cr (Fig. 5a)",
        on("lambda", &shape("lambda", "down")),
    );
    push(
        "the larger k_y the larger V_cr (Fig. 5b)",
        on("k_y", &shape("k_y", "up")),
    );
    push(
        "as f11 increases V_cr falls to a minimum, then rises (Fig. 6a)",
        on("f11", &shape("f11", "valley")),
    );
    push(
        "f12 has a negligible effect on V_cr (Fig. 6b; spread under 2 %)",
        on("f12", &shape("f12", "flat")),
    );
    push(
        "V_cr increases with I2 (Fig. 7a)",
        on("I2", &shape("I2", "up")),
    );
    push(
        "V_cr increases with W_A (Fig. 7b; by more than 0.1 %)",
        on("W_A", &shape("W_A", "up")),
    );
    let above_gd = |parameter: &'static str, lo: f64, hi: f64| {
        move |f: &Figure, m: WheelsetModel| match (curve(f, m), curve(f, gd)) {
            (Some(a), Some(b)) => {
                let x = overtakes(a, b);
                let nominal = (crate::figures::wheelset_params()
                    .iter()
                    .find(|p| p.name == parameter)
                    .map(|p| (p.get)(&crate::Wheelset::paper())))
                .unwrap_or(f64::NAN);
                match x {
                    Some(x) => (
                        (lo..=hi).contains(&(x / nominal)),
                        format!(
                            "above (97) from {parameter} = {x:.4e} ({:.2} x nominal)",
                            x / nominal
                        ),
                    ),
                    None => (false, "never above (97)".to_string()),
                }
            }
            _ => (false, "missing curve".to_string()),
        }
    };
    push(
        "V_cr of this work rises above Garg and Dukkipati's once I2 reaches about three times its value (Fig. 7a; 2x to 4x)",
        on("I2", &above_gd("I2", 2.0, 4.0)),
    );
    let below_gd = |f: &Figure, m: WheelsetModel| match (curve(f, m), curve(f, gd)) {
        (Some(a), Some(b)) => {
            let worse = a
                .points
                .iter()
                .zip(&b.points)
                .filter(|(p, q)| matches!((p.kmh(), q.kmh()), (Some(x), Some(y)) if x > y))
                .count();
            (
                worse == 0,
                format!("above (97) at {worse} of {} values", a.points.len()),
            )
        }
        _ => (false, "missing curve".to_string()),
    };
    for (parameter, claim) in [
        (
            "lambda",
            "Garg and Dukkipati's V_cr is above this work's (Fig. 5a)",
        ),
        (
            "k_y",
            "Garg and Dukkipati's V_cr is above this work's (Fig. 5b)",
        ),
        (
            "W_A",
            "Garg and Dukkipati's V_cr is above this work's (Fig. 7b)",
        ),
    ] {
        push(claim, on(parameter, &below_gd));
    }
    out
}
