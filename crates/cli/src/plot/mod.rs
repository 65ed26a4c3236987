//! Figures: SVG or PNG by the file extension, drawn with plotters and a bundled font so
//! that the binary needs no system font libraries. One style for every figure: the
//! colour-blind-safe palette below, a line style per series (solid, dashed, dotted) so
//! that coinciding or grey-printed lines stay apart, numeric or category x axes, error
//! bars, and outliers clipped at the edge with their value.

mod envelope;
mod heatmap;
mod layout;

pub use envelope::{EnvelopeMap, MapPanel, Mark, write_envelope_map};
pub use heatmap::{HeatCell, HeatPanel, Heatmap, label_decimals, sign_change, write_heatmap};
use heatmap::{draw_title, fit_title};

use layout::{LOG_DECADES, category_tick, coincident, emptiest_corner, keep, tick, y_range};

use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::DrawingErrorKind;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; a failure here would be a build defect.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One line (or set of markers) of a panel.
#[derive(Clone)]
pub struct Series {
    /// Draw markers at the points instead of a line.
    pub markers: bool,
    /// Markers drawn as rings, not discs (estimates that are not to be trusted).
    pub hollow: bool,
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Standard errors of the points' y (drawn as ±1 s.e. bars); empty for none.
    pub errors: Vec<f64>,
    /// Colour and line style of the series at this index (default: its own index), so that
    /// a fit drawn over its data shares their colour; an empty label adds no legend entry.
    pub color: Option<usize>,
}

/// One panel: lines sharing axes, with an optional reference band.
#[derive(Clone)]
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
    /// The y ranges are those of the points from this x on (`None`: all points): an early
    /// transient that would flatten the rest runs off the scale (say so in the title).
    pub y_from: Option<f64>,
    /// Category names of a category x axis: point x = 1, 2, … is the first, second, …
    /// category (series side by side within it); empty for a numeric axis.
    pub categories: Vec<String>,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// Okabe–Ito's palette (distinguishable with the common colour-vision deficiencies),
/// blue first, yellow last (weak on white).
const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// Line styles in turn with the colours: solid, dashed, dotted.
#[derive(Clone, Copy)]
enum Dash {
    Solid,
    Dashed,
    Dotted,
}

/// The palette's colours by name, as a legend refers to them.
const COLOR_NAMES: [&str; 8] = [
    "blue",
    "vermilion",
    "green",
    "purple",
    "sky-blue",
    "orange",
    "black",
    "yellow",
];

/// How a reader finds series `look` on the figure: "the dashed vermilion line".
fn look_name(look: usize, markers: bool) -> String {
    let color = COLOR_NAMES[look % COLORS.len()];
    if markers {
        return format!("the {color} markers");
    }
    let style = match dash(look) {
        Dash::Solid => "solid",
        Dash::Dashed => "dashed",
        Dash::Dotted => "dotted",
    };
    format!("the {style} {color} line")
}

fn dash(k: usize) -> Dash {
    match (k / COLORS.len() + k) % 3 {
        0 => Dash::Solid,
        1 => Dash::Dashed,
        _ => Dash::Dotted,
    }
}

/// Writes the figure to `path`; the format follows the extension (`.svg` or `.png`).
pub fn write_figure(path: &Path, fig: &Figure<'_>) -> Result<()> {
    register_font();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    // A panel is tall enough for its legend to take under half of it.
    let panel_px = |p: &Panel| (entries(p) as u32 * 48 + 80).max(180);
    let height = fig
        .panels
        .iter()
        .map(panel_px)
        .sum::<u32>()
        .clamp(400, 2000)
        + 60;
    let size = (1000, height);
    match ext.as_deref() {
        Some("svg") => draw(SVGBackend::new(path, size).into_drawing_area(), fig),
        Some("png") => draw(BitMapBackend::new(path, size).into_drawing_area(), fig),
        _ => bail!("{}: plot files must end in .svg or .png", path.display()),
    }
    .with_context(|| format!("cannot write plot {}", path.display()))
}

fn x_range(fig: &Figure<'_>) -> (f64, f64) {
    if !fig.categories.is_empty() {
        return (0.5, fig.categories.len() as f64 + 0.5);
    }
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
    if x1 - x0 <= 1e-12 * x0.abs().max(1.0) {
        // One x: centred, so that a vertical line is not drawn on the frame.
        (x0, x1) = if fig.log_x {
            (x0 / 3.0, x0 * 3.0)
        } else {
            (x0 - 1.0, x0 + 1.0)
        };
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

/// Legend entries of a panel: its labelled series.
fn entries(p: &Panel) -> usize {
    p.series.iter().filter(|s| !s.label.is_empty()).count()
}

/// A legend entry's sample: the series' marker, or a short line in its style.
struct LegendSample {
    at: (i32, i32),
    color: RGBColor,
    style: Dash,
    markers: bool,
    hollow: bool,
}

impl<'a> plotters::element::PointCollection<'a, (i32, i32)> for &'a LegendSample {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> plotters::element::Drawable<DB> for LegendSample {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        if self.markers {
            let style = if self.hollow {
                self.color.stroke_width(2)
            } else {
                self.color.filled()
            };
            return backend.draw_circle((x + 10, y), 4, &style, !self.hollow);
        }
        let segments: &[(i32, i32)] = match self.style {
            Dash::Solid => &[(0, 20)],
            Dash::Dashed => &[(0, 8), (12, 20)],
            Dash::Dotted => &[(0, 2), (6, 8), (12, 14), (18, 20)],
        };
        let line = self.color.stroke_width(2);
        for (a, b) in segments {
            backend.draw_line((x + a, y), (x + b, y), &line)?;
        }
        Ok(())
    }
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("{e:?}")
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure<'_>) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    // The title shrinks (or wraps) to fit: never clipped at the edges.
    let (lines, size) = fit_title(fig.title, root.dim_in_pixel().0 as f64 - 20.0, 24.0);
    let used = draw_title(&root, &lines, size)?;
    let (_, root) = root.split_vertically(used);
    // Panels share the height in proportion to what their legends need.
    let weights: Vec<f64> = fig
        .panels
        .iter()
        .map(|p| (entries(p) as f64 * 48.0 + 80.0).max(180.0))
        .collect();
    let total: f64 = weights.iter().sum::<f64>().max(1.0);
    let height = root.dim_in_pixel().1 as f64;
    let mut cuts = Vec::new();
    let mut acc = 0.0;
    for w in &weights[..weights.len().saturating_sub(1)] {
        acc += w;
        cuts.push((acc / total * height).round() as i32);
    }
    let areas = if fig.panels.len() > 1 {
        root.split_by_breakpoints(Vec::<i32>::new(), cuts)
    } else {
        vec![root.clone()]
    };
    let (x0, x1) = x_range(fig);
    let categories = &fig.categories;
    for (i, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let last = i + 1 == fig.panels.len();
        let ((y0, y1), _clipped) = y_range(panel, fig.log_x, fig.y_from.unwrap_or(x0).max(x0));
        // The legend's height as a share of the plotting area (rows of 14 px text).
        let plot_px = area.dim_in_pixel().1 as f64 - if last { 74.0 } else { 50.0 };
        let legend_h = ((entries(panel) as f64 * 19.0 + 14.0) / plot_px.max(40.0)).min(1.0);
        let (y0, y1) = layout::with_legend_room(panel, (x0, x1), (y0, y1), fig.log_x, legend_h);
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(10)
            // Room for the rightmost tick label, centred on the frame's edge.
            .margin_right(36)
            .x_label_area_size(if last || !categories.is_empty() {
                44
            } else {
                20
            })
            .y_label_area_size(80);
        let (x_step, y_step) = ((x1 - x0) / 10.0, (y1 - y0) / 5.0);
        let x_tick = move |v: &f64| {
            if categories.is_empty() {
                tick(*v, x_step)
            } else {
                category_tick(*v, categories)
            }
        };
        let y_tick = move |v: &f64| tick(*v, y_step);
        let same = coincident(&panel.series, y1 - y0);
        // Side by side within a category by look, so that a series' discs and rings (the
        // same look) share a place, as in the figure's other panels.
        let mut looks: Vec<usize> = panel
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.points.is_empty())
            .map(|(k, s)| s.color.unwrap_or(k))
            .collect();
        looks.sort_unstable();
        looks.dedup();
        let m = looks.len().max(1) as f64;
        macro_rules! body {
            ($chart:expr) => {{
                let mut chart = $chart;
                let mut mesh = chart.configure_mesh();
                mesh.y_desc(panel.y_label.as_str())
                    .label_style(("sans-serif", 14))
                    .y_labels(5)
                    .y_label_formatter(&y_tick);
                mesh.x_label_formatter(&x_tick);
                if !categories.is_empty() {
                    // Ticks every half: the names at the whole positions.
                    mesh.x_labels(2 * categories.len() + 1).disable_x_mesh();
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
                // The k-th series has the same colour and style in every panel.
                for (k, s) in panel.series.iter().enumerate() {
                    let look = s.color.unwrap_or(k);
                    let color = COLORS[look % COLORS.len()];
                    let style = dash(look);
                    let shift = if categories.is_empty() {
                        0.0
                    } else {
                        let place = looks.iter().position(|&l| l == look).unwrap_or(0);
                        (place as f64 - (m - 1.0) / 2.0) * 0.6 / m
                    };
                    let pts: Vec<(usize, (f64, f64))> = s
                        .points
                        .iter()
                        .copied()
                        .enumerate()
                        .filter(|(_, p)| keep(fig.log_x)(p) && p.0 >= x0)
                        .map(|(j, (x, y))| (j, (x + shift, y)))
                        .collect();
                    // Points beyond a clipped axis sit on its edge, as triangles.
                    let (inside, outside): (Vec<_>, Vec<_>) =
                        pts.iter().partition(|(_, (_, y))| *y >= y0 && *y <= y1);
                    let xy: Vec<(f64, f64)> = pts.iter().map(|(_, p)| *p).collect();
                    // A line is cut where it leaves the scale (not pressed flat on the frame).
                    let mut pieces = layout::clip_line(&xy, y0, y1);
                    let first = if pieces.is_empty() {
                        Vec::new()
                    } else {
                        pieces.remove(0)
                    };
                    macro_rules! line {
                        ($xy:expr) => {
                            match style {
                                Dash::Solid => {
                                    chart.draw_series(LineSeries::new($xy, color.stroke_width(2)))
                                }
                                Dash::Dashed => chart.draw_series(DashedLineSeries::new(
                                    $xy,
                                    9,
                                    5,
                                    color.stroke_width(2),
                                )),
                                Dash::Dotted => chart.draw_series(DashedLineSeries::new(
                                    $xy,
                                    2,
                                    4,
                                    color.stroke_width(2),
                                )),
                            }
                        };
                    }
                    // The pieces after the first, then the first (which carries the legend).
                    if !s.markers {
                        for piece in pieces {
                            line!(piece).map_err(err)?;
                        }
                    }
                    let drawn = if s.markers {
                        let fill = if s.hollow {
                            color.stroke_width(2)
                        } else {
                            color.filled()
                        };
                        chart.draw_series(inside.iter().map(|(_, p)| Circle::new(*p, 4, fill)))
                    } else {
                        line!(first)
                    };
                    let label = match same[k] {
                        Some(j) => {
                            let other = &panel.series[j];
                            let under = look_name(other.color.unwrap_or(j), other.markers);
                            format!("{} (coincides with {under})", s.label)
                        }
                        None => s.label.clone(),
                    };
                    // The legend shows what the series draws: a marker or the line's style.
                    let (markers, hollow) = (s.markers, s.hollow);
                    let drawn = drawn.map_err(err)?;
                    if !s.label.is_empty() {
                        drawn.label(label).legend(move |at| LegendSample {
                            at,
                            color,
                            style,
                            markers,
                            hollow,
                        });
                    }
                    // ±1 standard error.
                    let bars = inside.iter().filter_map(|(j, (x, y))| {
                        let e = *s.errors.get(*j)?;
                        (e.is_finite() && e > 0.0).then(|| {
                            ErrorBar::new_vertical(
                                *x,
                                (y - e).max(y0),
                                *y,
                                (y + e).min(y1),
                                color.stroke_width(1),
                                8,
                            )
                        })
                    });
                    chart.draw_series(bars).map_err(err)?;
                    // A line leaving the scale (an early transient) is clipped by the
                    // frame; markers beyond it are drawn at its edge with their value.
                    for (_, (x, y)) in outside.iter().filter(|_| s.markers) {
                        let at = if *y > y1 { y1 } else { y0 };
                        chart
                            .draw_series(std::iter::once(TriangleMarker::new(
                                (*x, at),
                                6,
                                color.filled(),
                            )))
                            .map_err(err)?;
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!("{} (clipped)", crate::human::num((y * 1e3).round() / 1e3)),
                                (*x + 0.015 * (x1 - x0), at),
                                ("sans-serif", 12).into_font().color(&color),
                            )))
                            .map_err(err)?;
                    }
                }
                chart
                    .configure_series_labels()
                    .position(emptiest_corner(
                        panel,
                        (x0, x1),
                        (y0, y1),
                        fig.log_x,
                        legend_h,
                    ))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `<text>` of an SVG: its anchor and content.
    fn texts(svg: &str) -> Vec<(f64, f64, String)> {
        let mut out = Vec::new();
        for part in svg.split("<text").skip(1) {
            let attr = |name: &str| -> f64 {
                let key = format!(" {name}=\"");
                let at = part.find(&key).map(|i| i + key.len()).unwrap_or(0);
                part[at..]
                    .split('"')
                    .next()
                    .unwrap_or("nan")
                    .parse()
                    .unwrap_or(f64::NAN)
            };
            let body = part
                .split('>')
                .nth(1)
                .unwrap_or("")
                .split('<')
                .next()
                .unwrap_or("");
            out.push((attr("x"), attr("y"), body.trim().to_string()));
        }
        out
    }

    #[test]
    fn tick_labels_lie_inside_the_figure_and_categories_are_named() {
        let dir = std::env::temp_dir().join(format!("tetherlyap-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("categories.svg");
        let series = |label: &str, ys: [f64; 6]| Series {
            markers: true,
            hollow: false,
            label: label.into(),
            points: ys
                .iter()
                .enumerate()
                .map(|(c, y)| ((c + 1) as f64, *y))
                .collect(),
            errors: vec![0.01; 6],
            color: None,
        };
        let mut outlier = [0.1, -0.2, 0.05, 0.3, -0.1, 0.2];
        outlier[4] = -10.56;
        let fig = Figure {
            title: "categories",
            x_label: "channel",
            log_x: false,
            y_from: None,
            categories: ["x", "y", "z", "φ", "θ", "ψ"].map(String::from).to_vec(),
            panels: vec![Panel {
                y_label: "λ (1/s)".into(),
                series: vec![
                    series("takeoff", [0.1, 0.2, 0.3, 0.2, 0.1, 0.0]),
                    series("landing", outlier),
                    series("hover", [0.12, 0.22, 0.31, 0.21, 0.11, 0.01]),
                ],
                band: None,
            }],
        };
        write_figure(&path, &fig).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let (w, h) = (1000.0, 460.0);
        let t = texts(&svg);
        for (x, y, s) in &t {
            assert!(
                (0.0..=w).contains(x) && (0.0..=h).contains(y),
                "`{s}` at ({x}, {y}) outside the {w}×{h} view"
            );
            assert!(s != "-0" && !s.contains("000000"), "tick `{s}`");
        }
        for name in ["x", "y", "z", "φ", "θ", "ψ"] {
            assert!(
                t.iter().any(|(_, _, s)| s == name),
                "category `{name}` not labelled"
            );
        }
        // The outlier is clipped and marked with its value.
        assert!(
            t.iter().any(|(_, _, s)| s.contains("-10.56 (clipped)")),
            "{t:?}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn heatmap_labels_lie_inside_and_read_cleanly() {
        let dir = std::env::temp_dir().join(format!("tetherlyap-heat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("heat.svg");
        let h = Heatmap {
            title: "heat",
            x_label: "wind (m/s)",
            y_label: "tension (N)",
            x_ticks: ["0", "1.5", "3"].map(String::from).to_vec(),
            y_ticks: ["15", "20"].map(String::from).to_vec(),
            value_label: "λ1 (1/s)",
            panels: vec![HeatPanel {
                title: String::new(),
                cells: [
                    Some(-0.3),
                    Some(-0.1),
                    None,
                    Some(0.2),
                    Some(0.25),
                    Some(0.31),
                ]
                .into_iter()
                .map(|v| HeatCell::one(v, f64::NAN))
                .collect(),
            }],
        };
        write_heatmap(&path, &h).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let t = texts(&svg);
        for (x, y, s) in &t {
            assert!(
                (0.0..=1000.0).contains(x) && (0.0..=480.0).contains(y),
                "`{s}` at ({x}, {y}) outside the view"
            );
            assert!(s != "-0" && !s.contains("e-1"), "label `{s}`");
        }
        for want in ["0", "1.5", "3", "15", "20", "λ1 (1/s)", "-0.3", "0.31"] {
            assert!(
                t.iter().any(|(_, _, s)| s == want),
                "`{want}` missing: {t:?}"
            );
        }
        // (That the colour bar is centred on 0 is `heatmap`'s own test of its scale.)
        // A grid whose panels do not match the ticks is refused, not drawn.
        let bad = Heatmap {
            panels: vec![HeatPanel {
                title: String::new(),
                cells: vec![HeatCell::one(Some(1.0), f64::NAN)],
            }],
            ..h
        };
        assert!(write_heatmap(&dir.join("bad.svg"), &bad).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
