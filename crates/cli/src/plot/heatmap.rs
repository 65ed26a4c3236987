//! Heatmaps of a quantity over a grid of two parameters, one panel per value of a third
//! (small multiples): cells coloured by value with a colour bar, a diverging palette
//! centred on zero when the values change sign, the zero boundary drawn between cells of
//! opposite sign, failed cells grey with a cross, and values printed in small grids.

use super::{err, register_font};
use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One panel: values row-major, `values[iy * nx + ix]`; `None` for a failed point.
pub struct HeatPanel {
    /// Panel title (the third parameter's value), empty for one panel.
    pub title: String,
    /// The cells.
    pub values: Vec<Option<f64>>,
}

/// A heatmap figure.
pub struct Heatmap<'a> {
    /// Title above the panels.
    pub title: &'a str,
    /// Label of the x axis (the parameter along a row).
    pub x_label: &'a str,
    /// Label of the y axis.
    pub y_label: &'a str,
    /// The x parameter's values, as labels.
    pub x_ticks: Vec<String>,
    /// The y parameter's values, as labels.
    pub y_ticks: Vec<String>,
    /// What the colour shows, with its unit.
    pub value_label: &'a str,
    /// The panels, top to bottom.
    pub panels: Vec<HeatPanel>,
}

/// Writes the heatmap to `path` (`.svg` or `.png`).
pub fn write_heatmap(path: &Path, h: &Heatmap<'_>) -> Result<()> {
    register_font();
    let (nx, ny) = (h.x_ticks.len(), h.y_ticks.len());
    if nx == 0 || ny == 0 || h.panels.iter().any(|p| p.values.len() != nx * ny) {
        bail!(
            "heatmap: {} panels of {nx} × {ny} cells do not match their values",
            h.panels.len()
        );
    }
    let size = (1000, (h.panels.len() as u32 * 420 + 60).min(4000));
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => draw(SVGBackend::new(path, size).into_drawing_area(), h),
        Some("png") => draw(BitMapBackend::new(path, size).into_drawing_area(), h),
        _ => bail!("{}: plot files must end in .svg or .png", path.display()),
    }
    .with_context(|| format!("cannot write plot {}", path.display()))
}

/// The colour scale: diverging around 0 when the values change sign, else sequential.
struct Scale {
    lo: f64,
    hi: f64,
    diverging: bool,
}

impl Scale {
    fn of(values: impl Iterator<Item = f64>) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return Scale {
                lo: -1.0,
                hi: 1.0,
                diverging: true,
            };
        }
        let diverging = lo < 0.0 && hi > 0.0;
        if diverging {
            let m = lo.abs().max(hi);
            return Scale {
                lo: -m,
                hi: m,
                diverging,
            };
        }
        if hi - lo <= 1e-12 * hi.abs().max(1.0) {
            (lo, hi) = (lo - 0.5, hi + 0.5);
        }
        Scale { lo, hi, diverging }
    }

    /// Colour of `v`: blue (negative) through white to vermilion (positive), or light
    /// to dark blue for one sign.
    fn color(&self, v: f64) -> RGBColor {
        let f = ((v - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0);
        let mix = |a: (f64, f64, f64), b: (f64, f64, f64), t: f64| {
            RGBColor(
                (a.0 + (b.0 - a.0) * t) as u8,
                (a.1 + (b.1 - a.1) * t) as u8,
                (a.2 + (b.2 - a.2) * t) as u8,
            )
        };
        let (blue, white, red) = (
            (0.0, 114.0, 178.0),
            (247.0, 247.0, 247.0),
            (213.0, 94.0, 0.0),
        );
        if self.diverging {
            if f < 0.5 {
                mix(blue, white, f * 2.0)
            } else {
                mix(white, red, (f - 0.5) * 2.0)
            }
        } else {
            mix((235.0, 243.0, 250.0), (8.0, 48.0, 107.0), f)
        }
    }
}

/// At most `most` evenly spread indices of `n`, for tick labels.
fn every(n: usize, most: usize) -> impl Iterator<Item = usize> {
    let step = n.div_ceil(most).max(1);
    (0..n).filter(move |i| i % step == 0 || *i + 1 == n)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, h: &Heatmap<'_>) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(h.title, ("sans-serif", 22)).map_err(err)?;
    let scale = Scale::of(
        h.panels
            .iter()
            .flat_map(|p| p.values.iter().flatten().copied()),
    );
    let (nx, ny) = (h.x_ticks.len(), h.y_ticks.len());
    let areas = root.split_evenly((h.panels.len(), 1));
    for (panel, area) in h.panels.iter().zip(areas) {
        let (main, bar) = area.split_horizontally(860);
        let mut chart = ChartBuilder::on(&main)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(50)
            .y_label_area_size(110)
            .build_cartesian_2d(0f64..nx as f64, 0f64..ny as f64)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(h.x_label)
            .y_desc(h.y_label)
            .x_labels(0)
            .y_labels(0)
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(err)?;
        let cells = nx * ny;
        for iy in 0..ny {
            for ix in 0..nx {
                let (x, y) = (ix as f64, iy as f64);
                let v = panel.values[iy * nx + ix];
                let fill = v.map_or(RGBColor(170, 170, 170), |v| scale.color(v));
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x, y), (x + 1.0, y + 1.0)],
                        fill.filled(),
                    )))
                    .map_err(err)?;
                match v {
                    None => {
                        let c = BLACK.stroke_width(2);
                        chart
                            .draw_series([
                                PathElement::new(vec![(x + 0.3, y + 0.3), (x + 0.7, y + 0.7)], c),
                                PathElement::new(vec![(x + 0.3, y + 0.7), (x + 0.7, y + 0.3)], c),
                            ])
                            .map_err(err)?;
                    }
                    Some(v) if cells <= 150 => {
                        let dark = scale.diverging
                            && ((v - scale.lo) / (scale.hi - scale.lo) - 0.5).abs() > 0.35
                            || !scale.diverging && (v - scale.lo) / (scale.hi - scale.lo) > 0.6;
                        let color = if dark { WHITE } else { BLACK };
                        let style = TextStyle::from(("sans-serif", 12).into_font())
                            .color(&color)
                            .pos(plotters::style::text_anchor::Pos::new(
                                plotters::style::text_anchor::HPos::Center,
                                plotters::style::text_anchor::VPos::Center,
                            ));
                        chart
                            .draw_series(std::iter::once(Text::new(
                                crate::human::num(round3(v)),
                                (x + 0.5, y + 0.5),
                                style,
                            )))
                            .map_err(err)?;
                    }
                    _ => {}
                }
            }
        }
        // The zero boundary: between neighbouring cells of opposite sign.
        if scale.diverging {
            let at = |ix: usize, iy: usize| panel.values[iy * nx + ix];
            let mut edges = Vec::new();
            for iy in 0..ny {
                for ix in 0..nx {
                    let Some(a) = at(ix, iy) else { continue };
                    if ix + 1 < nx && at(ix + 1, iy).is_some_and(|b| (a < 0.0) != (b < 0.0)) {
                        let x = (ix + 1) as f64;
                        edges.push(vec![(x, iy as f64), (x, iy as f64 + 1.0)]);
                    }
                    if iy + 1 < ny && at(ix, iy + 1).is_some_and(|b| (a < 0.0) != (b < 0.0)) {
                        let y = (iy + 1) as f64;
                        edges.push(vec![(ix as f64, y), (ix as f64 + 1.0, y)]);
                    }
                }
            }
            chart
                .draw_series(
                    edges
                        .into_iter()
                        .map(|e| PathElement::new(e, BLACK.stroke_width(3))),
                )
                .map_err(err)?;
        }
        // Tick labels at the cell centres.
        let style = TextStyle::from(("sans-serif", 13).into_font());
        // The chart's coordinates are the backend's; the area's are from its corner.
        let base = main.get_base_pixel();
        for ix in every(nx, 10) {
            let (px, py) = chart.backend_coord(&(ix as f64 + 0.5, 0.0));
            let (px, py) = (px - base.0, py - base.1);
            main.draw(&Text::new(
                h.x_ticks[ix].clone(),
                (px, py + 8),
                style.pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                )),
            ))
            .map_err(err)?;
        }
        for iy in every(ny, 12) {
            let (px, py) = chart.backend_coord(&(0.0, iy as f64 + 0.5));
            let (px, py) = (px - base.0, py - base.1);
            main.draw(&Text::new(
                h.y_ticks[iy].clone(),
                (px - 6, py),
                style.pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Right,
                    plotters::style::text_anchor::VPos::Center,
                )),
            ))
            .map_err(err)?;
        }
        colour_bar(&bar, &scale, h.value_label)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn round3(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let p = 10f64.powi(2 - v.abs().log10().floor() as i32);
    (v * p).round() / p
}

fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Scale,
    label: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(58)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(60)
        .build_cartesian_2d(0f64..1.0, s.lo..s.hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_formatter(&|v: &f64| super::layout::tick(*v, (s.hi - s.lo) / 6.0))
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    let n = 100;
    let step = (s.hi - s.lo) / n as f64;
    chart
        .draw_series((0..n).map(|k| {
            let y = s.lo + k as f64 * step;
            Rectangle::new(
                [(0.0, y), (1.0, y + step)],
                s.color(y + step / 2.0).filled(),
            )
        }))
        .map_err(err)?;
    let (px, py) = chart.backend_coord(&(0.0, s.hi));
    let base = area.get_base_pixel();
    let (px, py) = (px - base.0, py - base.1);
    area.draw(&Text::new(
        label.to_string(),
        (px - 30, py - 28),
        ("sans-serif", 13).into_font(),
    ))
    .map_err(err)?;
    Ok(())
}
