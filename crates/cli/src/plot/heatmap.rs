//! Heatmaps of a quantity over a grid of two parameters, one panel per value of a third
//! (small multiples): cells coloured by value with a colour bar, a diverging palette
//! centred on zero when the values change sign, the zero boundary drawn between cells
//! whose values differ in sign by more than their standard error, failed cells grey
//! with a cross, cells where some replicates failed hatched with the count, and values
//! printed (in small grids) to the precision the scale needs, never rounder than they
//! are. Titles shrink or wrap to fit.

use super::{err, register_font};
use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One cell: its value (the mean over its replicates), standard error and counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatCell {
    /// The value, `None` where no point of the cell finished.
    pub value: Option<f64>,
    /// Its standard error (NaN where unknown).
    pub stderr: f64,
    /// Points of the cell that finished.
    pub ok: usize,
    /// Points in the cell (replicates).
    pub total: usize,
}

impl HeatCell {
    /// A cell of one point: `value` (`None`: failed) and its standard error.
    #[cfg(test)]
    pub fn one(value: Option<f64>, stderr: f64) -> Self {
        Self {
            value,
            stderr,
            ok: usize::from(value.is_some()),
            total: 1,
        }
    }

    /// Whether some, but not all, of its replicates failed.
    pub fn partial(&self) -> bool {
        self.value.is_some() && self.ok < self.total
    }
}

/// Whether the values of two neighbouring cells change sign by more than their combined
/// standard error (an unknown one counts as zero): noise of ±0.002 around zero is no
/// boundary.
pub fn sign_change(a: &HeatCell, b: &HeatCell) -> bool {
    match (a.value, b.value) {
        (Some(x), Some(y)) if (x < 0.0) != (y < 0.0) => {
            let se = |c: &HeatCell| if c.stderr.is_finite() { c.stderr } else { 0.0 };
            (x - y).abs() > se(a).hypot(se(b))
        }
        _ => false,
    }
}

/// One panel: cells row-major, `cells[iy * nx + ix]`.
pub struct HeatPanel {
    /// Panel title (the third parameter's value), empty for one panel.
    pub title: String,
    /// The cells.
    pub cells: Vec<HeatCell>,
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
    if nx == 0 || ny == 0 || h.panels.iter().any(|p| p.cells.len() != nx * ny) {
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
pub(super) struct Scale {
    pub(super) lo: f64,
    pub(super) hi: f64,
    diverging: bool,
}

impl Scale {
    /// Diverging around `centre`, symmetric, over the finite values.
    pub(super) fn around(centre: f64, values: impl Iterator<Item = f64>) -> Self {
        let m = values
            .filter(|v| v.is_finite())
            .map(|v| (v - centre).abs())
            .fold(0.0, f64::max);
        let m = if m > 0.0 { m } else { 1.0 };
        Scale {
            lo: centre - m,
            hi: centre + m,
            diverging: true,
        }
    }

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
    pub(super) fn color(&self, v: f64) -> RGBColor {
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

/// Decimals that print `v` to at least three significant digits and to the colour
/// scale's tick `step` (so that values the scale tells apart read apart), and never as a
/// rounder whole number than it is: where rounding to a whole number carries into a 0
/// (11999.7 to 12000 beside a limit of 12000 rpm), one decimal more.
pub fn label_decimals(v: f64, step: f64) -> usize {
    if v == 0.0 || !v.is_finite() {
        return 0;
    }
    let sig3 = (2.0 - v.abs().log10().floor()).max(0.0) as usize;
    let from_step = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).max(0.0) as usize
    } else {
        0
    };
    let d = sig3.max(from_step).min(12);
    let (down, near) = (v.abs().trunc(), v.abs().round());
    // A whole number that rounding carried into a 0: one decimal shows it is not that.
    if d == 0 && near != down && near % 10.0 == 0.0 {
        return 1;
    }
    d
}

/// `v` printed with [`label_decimals`]; trailing zeros dropped where the shorter form is
/// the value exactly (−0.3, not −0.300; but 0.140 for 0.1400001).
pub fn label(v: f64, step: f64) -> String {
    let d = label_decimals(v, step);
    let mut text = format!("{v:.d$}");
    while text.contains('.') && text.ends_with('0') {
        let shorter = text[..text.len() - 1].trim_end_matches('.').to_string();
        if shorter.parse::<f64>() != Ok(v) {
            break;
        }
        text = shorter;
    }
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        text
    }
}

/// The title fitted to `width` pixels: its font shrunk from `size` to at most 14 px, then
/// wrapped into two lines at a space near the middle. Returns the lines and the size.
pub fn fit_title(title: &str, width: f64, size: f64) -> (Vec<String>, f64) {
    // DejaVu Sans averages about 0.56 em per character.
    let wide = |text: &str, size: f64| text.chars().count() as f64 * 0.56 * size;
    let mut s = size;
    while s > 14.0 && wide(title, s) > width {
        s -= 1.0;
    }
    if wide(title, s) <= width {
        return (vec![title.to_string()], s);
    }
    let chars: Vec<char> = title.chars().collect();
    let mid = chars.len() / 2;
    let cut = (0..chars.len())
        .filter(|&i| chars[i] == ' ')
        .min_by_key(|&i| i.abs_diff(mid))
        .unwrap_or(mid);
    let (a, b): (String, String) = (
        chars[..cut].iter().collect(),
        chars[cut..].iter().collect::<String>().trim().to_string(),
    );
    let longest = wide(&a, 1.0).max(wide(&b, 1.0));
    let s = (width / longest).clamp(10.0, size);
    (vec![a, b], s)
}

/// Draws `lines` centred at the top of `area` in `size` px; returns the height used.
pub fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lines: &[String],
    size: f64,
) -> Result<u32>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let line_h = (size * 1.3).ceil() as i32;
    let style = TextStyle::from(("sans-serif", size).into_font()).pos(
        plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ),
    );
    for (k, line) in lines.iter().enumerate() {
        area.draw(&Text::new(
            line.clone(),
            (w as i32 / 2, 6 + k as i32 * line_h),
            style.clone(),
        ))
        .map_err(err)?;
    }
    Ok((12 + lines.len() as i32 * line_h) as u32)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, h: &Heatmap<'_>) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (width, _) = root.dim_in_pixel();
    let (lines, size) = fit_title(h.title, width as f64 - 20.0, 22.0);
    let used = draw_title(&root, &lines, size)?;
    let (_, root) = root.split_vertically(used);
    let scale = Scale::of(
        h.panels
            .iter()
            .flat_map(|p| p.cells.iter().filter_map(|c| c.value)),
    );
    // The colour bar's tick step: cell labels carry its precision.
    let step = (scale.hi - scale.lo) / 6.0;
    let (nx, ny) = (h.x_ticks.len(), h.y_ticks.len());
    let areas = root.split_evenly((h.panels.len(), 1));
    for (panel, area) in h.panels.iter().zip(areas) {
        let (main, bar) = area.split_horizontally(860);
        let (caption, caption_size) = fit_title(&panel.title, 840.0, 16.0);
        let mut chart = ChartBuilder::on(&main)
            .caption(caption.join(" "), ("sans-serif", caption_size))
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
                let cell = panel.cells[iy * nx + ix];
                let v = cell.value;
                let fill = v.map_or(RGBColor(170, 170, 170), |v| scale.color(v));
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x, y), (x + 1.0, y + 1.0)],
                        fill.filled(),
                    )))
                    .map_err(err)?;
                if cell.partial() {
                    // Hatched: the mean is of the replicates that finished.
                    let c = BLACK.mix(0.35).stroke_width(1);
                    chart
                        .draw_series((1..6).map(|k| {
                            let f = k as f64 / 6.0;
                            PathElement::new(vec![(x + f, y), (x, y + f)], c)
                        }))
                        .map_err(err)?;
                    chart
                        .draw_series((1..6).map(|k| {
                            let f = k as f64 / 6.0;
                            PathElement::new(vec![(x + 1.0, y + f), (x + f, y + 1.0)], c)
                        }))
                        .map_err(err)?;
                }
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
                        let at = if cell.partial() { y + 0.62 } else { y + 0.5 };
                        chart
                            .draw_series(std::iter::once(Text::new(
                                label(v, step),
                                (x + 0.5, at),
                                style.clone(),
                            )))
                            .map_err(err)?;
                        if cell.partial() {
                            chart
                                .draw_series(std::iter::once(Text::new(
                                    format!("{} of {}", cell.ok, cell.total),
                                    (x + 0.5, y + 0.32),
                                    style,
                                )))
                                .map_err(err)?;
                        }
                    }
                    _ => {}
                }
            }
        }
        // The zero boundary: between neighbouring cells whose values change sign by more
        // than their standard error.
        if scale.diverging {
            let at = |ix: usize, iy: usize| &panel.cells[iy * nx + ix];
            let mut edges = Vec::new();
            for iy in 0..ny {
                for ix in 0..nx {
                    let a = at(ix, iy);
                    if ix + 1 < nx && sign_change(a, at(ix + 1, iy)) {
                        let x = (ix + 1) as f64;
                        edges.push(vec![(x, iy as f64), (x, iy as f64 + 1.0)]);
                    }
                    if iy + 1 < ny && sign_change(a, at(ix, iy + 1)) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn item_12_labels_carry_the_scales_precision_and_are_never_rounder_than_the_value() {
        // Beside a limit of 12000 rpm: 11999.7 is not 12000.
        assert_eq!(label(11999.7, 500.0), "11999.7");
        assert_eq!(label(12000.0, 500.0), "12000");
        assert_eq!(label(0.1996, 0.05), "0.200");
        // A scale from −9.014 to −9.013 tells its cells apart.
        assert_eq!(label(-9.01334, 1.7e-4), "-9.0133");
        assert_ne!(label(-9.01334, 1.7e-4), label(-9.01372, 1.7e-4));
        // Three significant digits otherwise; exact values without padding.
        assert_eq!(label(-0.2463, 0.08), "-0.246");
        assert_eq!(label(-0.3, 0.08), "-0.3");
        assert_eq!(label(0.1400001, 0.08), "0.140");
        assert_eq!(label(0.0, 1.0), "0");
    }

    #[test]
    fn a_scale_that_changes_sign_is_centred_on_zero() {
        let s = Scale::of([-0.3, -0.1, 0.2, 0.31].into_iter());
        assert!(s.diverging);
        assert_eq!((s.lo, s.hi), (-0.31, 0.31));
        // Zero is the palette's white; the extremes are its blue and vermilion.
        assert_eq!(s.color(0.0), RGBColor(247, 247, 247));
        assert_eq!(s.color(-0.31), RGBColor(0, 114, 178));
        assert_eq!(s.color(0.31), RGBColor(213, 94, 0));
        // One sign: a sequential scale over the values' own range.
        let one = Scale::of([0.2, 0.5].into_iter());
        assert!(!one.diverging);
        assert_eq!((one.lo, one.hi), (0.2, 0.5));
    }

    #[test]
    fn item_12_noise_around_zero_is_no_sign_change() {
        let c = |v: f64, se: f64| HeatCell::one(Some(v), se);
        assert!(!sign_change(&c(0.002, 0.003), &c(-0.002, 0.003)));
        assert!(sign_change(&c(0.2, 0.01), &c(-0.2, 0.01)));
        // Unknown errors count as zero; a failed cell is no boundary.
        assert!(sign_change(&c(0.002, f64::NAN), &c(-0.002, f64::NAN)));
        assert!(!sign_change(&c(0.2, 0.01), &HeatCell::one(None, f64::NAN)));
        assert!(!sign_change(&c(-9.01, 0.0), &c(-9.02, 0.0)));
    }

    #[test]
    fn item_12_a_long_title_fits_the_figure() {
        let t = "Sweep: λ1 (largest exponent, 1/s), mean over the replicates of the phase `hover` (grey ×: failed or not computed; hatched: some replicates failed, the mean is of the rest; black line: a change of sign larger than its standard error)";
        let (lines, size) = fit_title(t, 980.0, 22.0);
        assert!(lines.len() <= 2 && size >= 10.0);
        for l in &lines {
            assert!(
                l.chars().count() as f64 * 0.56 * size <= 980.0 + 1e-9,
                "{l} at {size}"
            );
        }
        assert_eq!(
            fit_title("short", 980.0, 22.0),
            (vec!["short".to_string()], 22.0)
        );
    }
}
