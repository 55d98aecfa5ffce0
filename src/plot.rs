//! SVG plots of sweeps and root loci, drawn with plotters: panels of line or dot
//! series with optional vertical marks (critical speeds). Output is a string, the
//! same for the same data on every run.

use plotters::coord::Shift;
use plotters::prelude::*;

/// The colours of successive series.
const PALETTE: [RGBColor; 6] = [
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x8c, 0x56, 0x4b),
];

/// One data series. `None` values leave a gap (no critical speed at that value).
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// `(x, y)`, in order of x for lines.
    pub points: Vec<(f64, Option<f64>)>,
    /// Dots instead of a line (eigenvalue branches, which cross).
    pub dots: bool,
}

/// One set of axes.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// Logarithmic horizontal axis.
    pub log_x: bool,
    /// The data.
    pub series: Vec<Series>,
    /// Vertical dashed lines with a label, e.g. a critical speed.
    pub marks: Vec<(String, f64)>,
    /// A horizontal line (e.g. zero growth rate).
    pub zero_line: bool,
    /// A fixed vertical range; points outside it are left out (fast, well-damped
    /// roots would otherwise flatten a root locus).
    pub y_range: Option<(f64, f64)>,
}

/// A drawing failure (plotters' message).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlotError(pub String);

impl std::fmt::Display for PlotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot draw the plot: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

fn fail<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError(e.to_string())
}

/// The extent of the data (and marks), padded by 5 % vertically.
fn extent(p: &Panel) -> Option<((f64, f64), (f64, f64))> {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &p.series {
        for &(px, py) in &s.points {
            x = (x.0.min(px), x.1.max(px));
            if let Some(py) = py.filter(|v| v.is_finite()) {
                y = (y.0.min(py), y.1.max(py));
            }
        }
    }
    if p.zero_line {
        y = (y.0.min(0.0), y.1.max(0.0));
    }
    if let Some(r) = p.y_range {
        y = r;
    }
    if !(x.0 < x.1 && y.0 <= y.1) {
        return None;
    }
    let pad = if y.1 > y.0 { 0.05 * (y.1 - y.0) } else { 1.0 };
    Some((x, (y.0 - pad, y.1 + pad)))
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let Some(((x0, x1), (y0, y1))) = extent(p) else {
        return Err(PlotError(format!("`{}` has no data to plot", p.title)));
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&p.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70);
    if p.log_x {
        let mut chart = builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .draw()
            .map_err(fail)?;
        draw_series(&mut chart, p, (y0, y1))
    } else {
        let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(fail)?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .draw()
            .map_err(fail)?;
        draw_series(&mut chart, p, (y0, y1))
    }
}

fn draw_series<'a, DB, X>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>,
    p: &Panel,
    (y0, y1): (f64, f64),
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
{
    if p.zero_line {
        let (a, b) = (chart.x_range().start, chart.x_range().end);
        chart
            .draw_series(LineSeries::new([(a, 0.0), (b, 0.0)], BLACK.mix(0.4)))
            .map_err(fail)?;
    }
    let inside = |y: f64| y.is_finite() && (y0..=y1).contains(&y);
    for (i, s) in p.series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        if s.dots {
            let dots = s.points.iter().filter_map(|&(x, y)| {
                y.filter(|&y| inside(y))
                    .map(|y| Circle::new((x, y), 1, colour.filled()))
            });
            chart
                .draw_series(dots)
                .map_err(fail)?
                .label(&s.name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
        } else {
            // Runs of consecutive points with values, drawn as separate lines.
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for &(x, y) in &s.points {
                match y {
                    Some(y) if inside(y) => {
                        if let Some(run) = runs.last_mut() {
                            run.push((x, y));
                        }
                    }
                    _ => runs.push(Vec::new()),
                }
            }
            let mut first = true;
            for run in runs.into_iter().filter(|r| !r.is_empty()) {
                let drawn = chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(2)))
                    .map_err(fail)?;
                if first {
                    drawn.label(&s.name).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                    first = false;
                }
            }
        }
    }
    for (label, x) in &p.marks {
        let line = DashedLineSeries::new([(*x, y0), (*x, y1)], 6, 4, BLACK.stroke_width(1));
        chart.draw_series(line).map_err(fail)?;
        chart
            .draw_series([Text::new(
                label.clone(),
                (*x, y1),
                ("sans-serif", 13).into_font().color(&BLACK),
            )])
            .map_err(fail)?;
    }
    chart
        .configure_series_labels()
        .position(legend_corner(p, (y0, y1)))
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()
        .map_err(fail)
}

/// The upper corner where the data stay lowest (the legend covers the least there):
/// the mean height of the points in the left and the right fifth of the x range.
fn legend_corner(p: &Panel, (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    let xs = p
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let fifth = (xs.1 - xs.0) / 5.0;
    let mean = |lo: f64, hi: f64| {
        let (sum, n) = p
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|q| q.0 >= lo && q.0 <= hi)
            .filter_map(|q| q.1)
            .map(|y| y.clamp(y0, y1))
            .fold((0.0, 0usize), |(s, n), y| (s + y, n + 1));
        if n == 0 { y1 } else { sum / n as f64 }
    };
    if mean(xs.0, xs.0 + fifth) <= mean(xs.1 - fifth, xs.1) {
        SeriesLabelPosition::UpperLeft
    } else {
        SeriesLabelPosition::UpperRight
    }
}

/// The panels stacked in `rows` rows and `cols` columns (row by row), `width` x
/// `height` pixels, as an SVG document.
pub fn svg(
    panels: &[Panel],
    rows: usize,
    cols: usize,
    (width, height): (u32, u32),
) -> Result<String, PlotError> {
    if rows * cols < panels.len() || panels.is_empty() {
        return Err(PlotError(format!(
            "{} panels do not fit {rows} x {cols}",
            panels.len()
        )));
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(fail)?;
        let areas = root.split_evenly((rows, cols));
        for (p, area) in panels.iter().zip(areas.iter()) {
            draw_panel(area, p)?;
        }
        root.present().map_err(fail)?;
    }
    Ok(out)
}
