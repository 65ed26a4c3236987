//! The envelope's figure: panels of two axes, each with the evaluated points coloured by
//! the quantity (diverging around the level: blue on the stable side, vermilion on the
//! unstable), inconclusive points hollow, failed points as grey crosses, and the boundary
//! drawn as line segments (solid where conclusive, dashed where within the noise).

use super::heatmap::{Scale, draw_title, fit_title};
use super::{err, register_font};
use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// How a point is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// Filled, in the quantity's colour.
    Conclusive,
    /// Hollow, in the quantity's colour.
    Inconclusive,
    /// A grey cross.
    Failed,
    /// A small black dot: a boundary point (in a projection).
    Boundary,
}

/// A boundary segment: its ends `(x, y)` and whether it is drawn solid (conclusive).
pub type Piece = ((f64, f64), (f64, f64), bool);

/// One panel: its axes, points `(x, y, value, mark)` and boundary segments.
pub struct MapPanel {
    /// Caption.
    pub title: String,
    /// x axis label (with unit).
    pub x_label: String,
    /// y axis label (with unit).
    pub y_label: String,
    /// x range and whether it is logarithmic.
    pub x: ((f64, f64), bool),
    /// y range and whether it is logarithmic.
    pub y: ((f64, f64), bool),
    /// The points.
    pub points: Vec<(f64, f64, f64, Mark)>,
    /// The boundary's pieces.
    pub segments: Vec<Piece>,
}

/// A figure of panels (slices over the same two axes, or projections onto pairs).
pub struct EnvelopeMap<'a> {
    /// Title.
    pub title: &'a str,
    /// The colour bar's label.
    pub value_label: &'a str,
    /// The level the colours diverge around.
    pub level: f64,
    /// The panels.
    pub panels: Vec<MapPanel>,
}

/// Writes the figure as SVG or PNG, by the extension.
pub fn write_envelope_map(path: &Path, m: &EnvelopeMap<'_>) -> Result<()> {
    register_font();
    if m.panels.is_empty() {
        bail!("envelope figure: no panels");
    }
    let cols = (m.panels.len() as f64).sqrt().ceil() as u32;
    let rows = (m.panels.len() as u32).div_ceil(cols);
    let size = ((cols * 620 + 140).min(3200), (rows * 560 + 70).min(3200));
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => draw(SVGBackend::new(path, size).into_drawing_area(), m, cols),
        Some("png") => draw(BitMapBackend::new(path, size).into_drawing_area(), m, cols),
        _ => bail!("{}: plot files must end in .svg or .png", path.display()),
    }
    .with_context(|| format!("cannot write plot {}", path.display()))
}

/// A coordinate on the chart: the value, or its base-10 logarithm on a log axis.
fn at(v: f64, log: bool) -> f64 {
    if log { v.log10() } else { v }
}

/// A tick label: the value (10^t on a log axis), to three significant digits.
fn tick(t: f64, log: bool) -> String {
    let v = if log { 10f64.powf(t) } else { t };
    if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e5) {
        let text = format!("{:.3}", v);
        let text = text.trim_end_matches('0').trim_end_matches('.').to_string();
        if text == "-0" { "0".into() } else { text }
    } else {
        format!("{v:.2e}")
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    m: &EnvelopeMap<'_>,
    cols: u32,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (width, _) = root.dim_in_pixel();
    let (lines, size) = fit_title(m.title, width as f64 - 20.0, 22.0);
    let used = draw_title(&root, &lines, size)?;
    let (_, root) = root.split_vertically(used);
    let (main, bar) = root.split_horizontally(width - 130);
    let scale = Scale::around(
        m.level,
        m.panels.iter().flat_map(|p| p.points.iter().map(|q| q.2)),
    );
    let rows = (m.panels.len() as u32).div_ceil(cols);
    let areas = main.split_evenly((rows as usize, cols as usize));
    for (panel, area) in m.panels.iter().zip(areas) {
        let ((x0, x1), lx) = panel.x;
        let ((y0, y1), ly) = panel.y;
        let (cx0, cx1, cy0, cy1) = (at(x0, lx), at(x1, lx), at(y0, ly), at(y1, ly));
        let (px, py) = ((cx1 - cx0) * 0.02, (cy1 - cy0) * 0.02);
        let (caption, caption_size) = fit_title(&panel.title, 560.0, 16.0);
        let mut chart = ChartBuilder::on(&area)
            .caption(caption.join(" "), ("sans-serif", caption_size))
            .margin(10)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d(cx0 - px..cx1 + px, cy0 - py..cy1 + py)
            .map_err(err)?;
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(225, 225, 225))
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .x_label_formatter(&|t| tick(*t, lx))
            .y_label_formatter(&|t| tick(*t, ly))
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(err)?;
        let grey = RGBColor(120, 120, 120);
        for &(x, y, v, mark) in &panel.points {
            let p = (at(x, lx), at(y, ly));
            match mark {
                Mark::Conclusive => chart
                    .draw_series(std::iter::once(Circle::new(p, 3, scale.color(v).filled())))
                    .map_err(err)?,
                Mark::Inconclusive => chart
                    .draw_series(std::iter::once(Circle::new(
                        p,
                        4,
                        RGBColor(60, 60, 60).stroke_width(1),
                    )))
                    .map_err(err)?,
                Mark::Failed => chart
                    .draw_series(std::iter::once(Cross::new(p, 3, grey.stroke_width(1))))
                    .map_err(err)?,
                Mark::Boundary => chart
                    .draw_series(std::iter::once(Circle::new(p, 2, BLACK.filled())))
                    .map_err(err)?,
            };
        }
        for &(a, b, solid) in &panel.segments {
            let ends = vec![(at(a.0, lx), at(a.1, ly)), (at(b.0, lx), at(b.1, ly))];
            if solid {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        ends,
                        BLACK.stroke_width(2),
                    )))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(DashedLineSeries::new(ends, 3, 3, grey.stroke_width(2)))
                    .map_err(err)?;
            }
        }
    }
    colour_bar(&bar, &scale, m.value_label)
}

/// A vertical colour bar with five ticks and the label above.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &Scale,
    label: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (_, h) = area.dim_in_pixel();
    let (top, bottom) = (60i32, (h as i32 - 150).max(120));
    area.draw(&Text::new(
        label.to_string(),
        (4, 20),
        ("sans-serif", 14).into_font(),
    ))
    .map_err(err)?;
    let n = 60;
    for k in 0..n {
        let f = k as f64 / n as f64;
        let v = scale.hi - f * (scale.hi - scale.lo);
        let y = top + ((bottom - top) as f64 * f) as i32;
        let y2 = top + ((bottom - top) as f64 * (f + 1.0 / n as f64)).ceil() as i32;
        area.draw(&Rectangle::new(
            [(10, y), (34, y2)],
            scale.color(v).filled(),
        ))
        .map_err(err)?;
    }
    for k in 0..5 {
        let f = k as f64 / 4.0;
        let v = scale.hi - f * (scale.hi - scale.lo);
        let y = top + ((bottom - top) as f64 * f) as i32;
        area.draw(&Text::new(
            tick(v, false),
            (40, y - 7),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(err)?;
    }
    // The key to the marks, under the bar.
    let font = ("sans-serif", 12).into_font();
    let y = bottom + 14;
    area.draw(&Circle::new((14, y), 3, RGBColor(0, 114, 178).filled()))
        .map_err(err)?;
    area.draw(&Text::new("computed", (24, y - 6), font.clone()))
        .map_err(err)?;
    area.draw(&Circle::new(
        (14, y + 16),
        4,
        RGBColor(60, 60, 60).stroke_width(1),
    ))
    .map_err(err)?;
    area.draw(&Text::new("inconclusive", (24, y + 10), font.clone()))
        .map_err(err)?;
    area.draw(&Cross::new(
        (14, y + 32),
        3,
        RGBColor(120, 120, 120).stroke_width(1),
    ))
    .map_err(err)?;
    area.draw(&Text::new("failed", (24, y + 26), font.clone()))
        .map_err(err)?;
    area.draw(&PathElement::new(
        vec![(6, y + 48), (22, y + 48)],
        BLACK.stroke_width(2),
    ))
    .map_err(err)?;
    area.draw(&Text::new("boundary", (24, y + 42), font.clone()))
        .map_err(err)?;
    area.draw(&PathElement::new(
        vec![(6, y + 64), (10, y + 64)],
        RGBColor(120, 120, 120).stroke_width(2),
    ))
    .map_err(err)?;
    area.draw(&PathElement::new(
        vec![(14, y + 64), (18, y + 64)],
        RGBColor(120, 120, 120).stroke_width(2),
    ))
    .map_err(err)?;
    area.draw(&Text::new("in the noise", (24, y + 58), font))
        .map_err(err)?;
    Ok(())
}
