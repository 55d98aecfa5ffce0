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

/// The `(value, km/h)` points of a curve; a value with no critical speed in the
/// searched interval counts as `+inf` (stable up to its top), so it takes part in the
/// trend checks instead of being skipped.
fn points(c: &Curve) -> Vec<(f64, f64)> {
    c.points
        .iter()
        .map(|p| (p.value, p.kmh().unwrap_or(f64::INFINITY)))
        .collect()
}

/// The finite speeds of `pts`.
fn finite(pts: &[(f64, f64)]) -> impl Iterator<Item = f64> + '_ {
    pts.iter().map(|p| p.1).filter(|v| v.is_finite())
}

/// One step of a trend up (`sign = 1`) or down (`-1`), up to a relative 1e-9 of
/// noise; `+inf` (no critical speed) is above every speed.
fn step(prev: f64, next: f64, sign: f64) -> bool {
    match (prev.is_finite(), next.is_finite()) {
        (true, true) => sign * (next - prev) > -1e-9 * prev,
        (false, false) => true,
        (false, true) => sign < 0.0,
        (true, false) => sign > 0.0,
    }
}

/// Every step up (`sign = 1`) or down (`-1`), and the ends at least 0.1 % apart.
fn monotone(pts: &[(f64, f64)], sign: f64) -> bool {
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return false;
    };
    let moved = match (first.1.is_finite(), last.1.is_finite()) {
        (true, true) => sign * (last.1 - first.1) > 1e-3 * first.1,
        (a, b) => a != b,
    };
    pts.len() >= 2 && moved && pts.windows(2).all(|w| step(w[0].1, w[1].1, sign))
}

/// Down to an interior minimum, then up, the minimum at least 1 % below both ends.
fn valley(pts: &[(f64, f64)]) -> bool {
    let Some((i, lo)) = pts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
        .map(|(i, p)| (i, p.1))
    else {
        return false;
    };
    let deep = |end: f64| !end.is_finite() || lo < 0.99 * end;
    i > 0
        && i + 1 < pts.len()
        && deep(pts[0].1)
        && deep(pts[pts.len() - 1].1)
        && pts[..=i].windows(2).all(|w| step(w[0].1, w[1].1, -1.0))
        && pts[i..].windows(2).all(|w| step(w[0].1, w[1].1, 1.0))
}

/// Total relative spread `(max - min) / min` of the finite speeds (infinite if any
/// value has no critical speed).
fn spread(pts: &[(f64, f64)]) -> f64 {
    if pts.iter().any(|p| !p.1.is_finite()) {
        return f64::INFINITY;
    }
    let lo = finite(pts).fold(f64::INFINITY, f64::min);
    let hi = finite(pts).fold(f64::NEG_INFINITY, f64::max);
    (hi - lo) / lo
}

/// The first value at which `a` rises above `b` after being at or below it (both
/// curves over one range; no critical speed counts as above every speed).
fn overtakes(a: &Curve, b: &Curve) -> Option<f64> {
    let (pa, pb) = (points(a), points(b));
    let below = pa.iter().zip(&pb).position(|(p, q)| p.1 <= q.1)?;
    pa.iter()
        .zip(&pb)
        .skip(below)
        .find(|(p, q)| p.1 > q.1)
        .map(|(p, _)| p.0)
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
            let pts = curve(f, m).map(points).unwrap_or_default();
            let (first, last) = match (pts.first(), pts.last()) {
                (Some(a), Some(b)) => (a.1, b.1),
                _ => return (false, "no curve".to_string()),
            };
            let ok = match kind {
                "down" => monotone(&pts, -1.0),
                "up" => monotone(&pts, 1.0),
                "valley" => valley(&pts),
                _ => spread(&pts) < 0.02,
            };
            let lo = finite(&pts).fold(f64::INFINITY, f64::min);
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
    // The trends of the six figures: (claim, parameter, expected shape).
    const TRENDS: [(&str, &str, &str); 6] = [
        (
            "the larger lambda the smaller V_cr (Fig. 5a)",
            "lambda",
            "down",
        ),
        ("the larger k_y the larger V_cr (Fig. 5b)", "k_y", "up"),
        (
            "as f11 increases V_cr falls to a minimum, then rises (Fig. 6a)",
            "f11",
            "valley",
        ),
        (
            "f12 has a negligible effect on V_cr (Fig. 6b; spread under 2 %)",
            "f12",
            "flat",
        ),
        ("V_cr increases with I2 (Fig. 7a)", "I2", "up"),
        (
            "V_cr increases with W_A (Fig. 7b; by more than 0.1 %)",
            "W_A",
            "up",
        ),
    ];
    for (claim, parameter, kind) in TRENDS {
        push(claim, on(parameter, &shape(parameter, kind)));
    }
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
            let worse = points(a)
                .iter()
                .zip(&points(b))
                .filter(|(p, q)| p.1 > q.1)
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
