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
    }
    (x0, x1)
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
            .x_label_area_size(if last { 44 } else { 20 })
            .y_label_area_size(80);
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                let mut mesh = chart.configure_mesh();
                mesh.y_desc(panel.y_label.as_str())
                    .label_style(("sans-serif", 14))
                    .y_labels(5);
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
                    drawn
                        .map_err(err)?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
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
