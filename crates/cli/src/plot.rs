//! Figures: SVG or PNG by the file extension, drawn with plotters and a bundled font so
//! that the binary needs no system font libraries.

use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; a failure here would be a build defect.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One line (or set of markers) of a panel.
pub struct Series {
    /// Draw markers at the points instead of a line.
    pub markers: bool,
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
}

/// One panel: lines sharing axes, with an optional reference band.
pub struct Panel {
    /// Label of the y axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// A horizontal reference `(value, half-width)`, drawn as a line in a shaded band.
    pub band: Option<(f64, f64)>,
}

/// A figure: panels stacked vertically over a shared x axis.
pub struct Figure<'a> {
    /// Title above the panels.
    pub title: &'a str,
    /// Label of the x axis.
    pub x_label: &'a str,
    /// Logarithmic x axis (positive x only).
    pub log_x: bool,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Writes the figure to `path`; the format follows the extension (`.svg` or `.png`).
pub fn write_figure(path: &Path, fig: &Figure<'_>) -> Result<()> {
    register_font();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let height = (180 * fig.panels.len() as u32).clamp(400, 1400) + 60;
    let size = (1000, height);
    match ext.as_deref() {
        Some("svg") => draw(SVGBackend::new(path, size).into_drawing_area(), fig),
        Some("png") => draw(BitMapBackend::new(path, size).into_drawing_area(), fig),
        _ => bail!("{}: plot files must end in .svg or .png", path.display()),
    }
    .with_context(|| format!("cannot write plot {}", path.display()))
}

fn keep(log_x: bool) -> impl Fn(&(f64, f64)) -> bool {
    move |(x, y)| x.is_finite() && y.is_finite() && (!log_x || *x > 0.0)
}

fn x_range(fig: &Figure<'_>) -> (f64, f64) {
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in fig
        .panels
        .iter()
        .flat_map(|p| p.series.iter())
        .flat_map(|s| s.points.iter())
    {
        if keep(fig.log_x)(p) {
            x0 = x0.min(p.0);
            x1 = x1.max(p.0);
        }
    }
    if !x0.is_finite() {
        return (1.0, 10.0);
    }
    if x1 <= x0 {
        x1 = if fig.log_x { x0 * 10.0 } else { x0 + 1.0 };
    }
    if fig.log_x {
        x0 = x0.max(x1 / 10f64.powf(LOG_DECADES));
    } else if fig.panels.iter().flat_map(|p| &p.series).any(|s| s.markers) {
        // Markers at the ends would sit half outside the frame.
        let pad = 0.03 * (x1 - x0);
        (x0, x1) = (x0 - pad, x1 + pad);
    }
    (x0, x1)
}

/// The corner of a panel with the fewest points under where its legend goes (about a
/// third of the width and a quarter of the height), so that the legend hides no data.
fn emptiest_corner(
    p: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    log_x: bool,
) -> SeriesLabelPosition {
    let fx = |x: f64| {
        if log_x {
            (x.ln() - x0.ln()) / (x1.ln() - x0.ln())
        } else {
            (x - x0) / (x1 - x0)
        }
    };
    let fy = |y: f64| (y - y0) / (y1 - y0);
    let rows = p.series.len().max(1) as f64;
    let h = (0.08 * rows + 0.06).min(0.6);
    let corners = [
        (SeriesLabelPosition::UpperRight, (0.62, 1.0), (1.0 - h, 1.0)),
        (SeriesLabelPosition::UpperLeft, (0.0, 0.38), (1.0 - h, 1.0)),
        (SeriesLabelPosition::LowerRight, (0.62, 1.0), (0.0, h)),
        (SeriesLabelPosition::LowerLeft, (0.0, 0.38), (0.0, h)),
    ];
    let count = |(xa, xb): (f64, f64), (ya, yb): (f64, f64)| {
        p.series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|pt| keep(log_x)(pt))
            .filter(|(x, y)| {
                let (u, v) = (fx(*x), fy(*y));
                (xa..=xb).contains(&u) && (ya..=yb).contains(&v)
            })
            .count()
    };
    // Ties go to the first (upper right, then upper left, …).
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, xs, ys) in corners {
        let n = count(xs, ys);
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// A tick label: the shortest form of the value at the precision ticks carry, and no
/// "-0" (a tick at zero computed as −1e-17 reads 0).
fn tick(v: f64, step: f64) -> String {
    if v.abs() < 1e-9 * step.abs().max(f64::MIN_POSITIVE) {
        return "0".into();
    }
    crate::human::num(v)
}

/// Decades shown on a log-x figure: earlier points (the first estimates, which swing
/// widely) would flatten what a reader looks at, the approach to the final value.
const LOG_DECADES: f64 = 3.0;

/// The y range of a panel over `x >= x0`.
fn y_range(p: &Panel, log_x: bool, x_from: f64) -> (f64, f64) {
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for pt in p.series.iter().flat_map(|s| s.points.iter()) {
        if keep(log_x)(pt) && pt.0 >= x_from {
            y0 = y0.min(pt.1);
            y1 = y1.max(pt.1);
        }
    }
    if let Some((v, w)) = p.band {
        y0 = y0.min(v - w);
        y1 = y1.max(v + w);
    }
    if !y0.is_finite() {
        return (-1.0, 1.0);
    }
    if y1 - y0 <= 1e-12 * y0.abs().max(1.0) {
        // A constant series: centre it in a unit-wide window.
        return (y0 - 1.0, y1 + 1.0);
    }
    let pad = ((y1 - y0) * 0.08).max(1e-6 * y0.abs().max(y1.abs()).max(1e-9));
    (y0 - pad, y1 + pad)
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("{e:?}")
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure<'_>) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(fig.title, ("sans-serif", 24)).map_err(err)?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    let (x0, x1) = x_range(fig);
    for (i, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let last = i + 1 == fig.panels.len();
        let (y0, y1) = y_range(panel, fig.log_x, x0);
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(10)
            // Room for the rightmost tick label, centred on the frame's edge.
            .margin_right(36)
            .x_label_area_size(if last { 44 } else { 20 })
            .y_label_area_size(80);
        let (x_step, y_step) = ((x1 - x0) / 10.0, (y1 - y0) / 5.0);
        let x_tick = move |v: &f64| tick(*v, x_step);
        let y_tick = move |v: &f64| tick(*v, y_step);
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                let mut mesh = chart.configure_mesh();
                mesh.y_desc(panel.y_label.as_str())
                    .label_style(("sans-serif", 14))
                    .y_labels(5)
                    .y_label_formatter(&y_tick);
                if !fig.log_x {
                    mesh.x_label_formatter(&x_tick);
                }
                if last {
                    mesh.x_desc(fig.x_label);
                }
                mesh.draw().map_err(err)?;
                if let Some((v, w)) = panel.band {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(x0, v - w), (x1, v + w)],
                            RGBColor(120, 120, 120).mix(0.2).filled(),
                        )))
                        .map_err(err)?;
                    chart
                        .draw_series(LineSeries::new([(x0, v), (x1, v)], BLACK.mix(0.6)))
                        .map_err(err)?;
                }
                // The k-th line has the same colour in every panel (a window, a phase…).
                for (k, s) in panel.series.iter().enumerate() {
                    let color = COLORS[k % COLORS.len()];
                    let pts: Vec<(f64, f64)> = s
                        .points
                        .iter()
                        .copied()
                        .filter(|p| keep(fig.log_x)(p) && p.0 >= x0)
                        .collect();
                    let drawn = if s.markers {
                        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())))
                    } else {
                        chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    };
                    // The legend shows what the series draws: a marker or a line.
                    let markers = s.markers;
                    drawn.map_err(err)?.label(s.label.clone()).legend(
                        move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                            if markers {
                                Circle::new((x + 10, y), 3, color.filled()).into_dyn()
                            } else {
                                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                                    .into_dyn()
                            }
                        },
                    );
                }
                chart
                    .configure_series_labels()
                    .position(emptiest_corner(panel, (x0, x1), (y0, y1), fig.log_x))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 14))
                    .draw()
                    .map_err(err)?;
            }};
        }
        if fig.log_x {
            body!(
                builder
                    .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(err)?
            );
        } else {
            body!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?);
        }
    }
    root.present().map_err(err)?;
    Ok(())
}
