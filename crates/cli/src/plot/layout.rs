//! Where things go on a panel: the axis ranges (a few outliers clipped, marked, rather
//! than squashing the rest), tick labels, the legend's corner, which series coincide.

use super::{Panel, Series};
use plotters::prelude::SeriesLabelPosition;

/// Whether a point can be drawn on the axes.
pub(super) fn keep(log_x: bool) -> impl Fn(&(f64, f64)) -> bool {
    move |(x, y)| x.is_finite() && y.is_finite() && (!log_x || *x > 0.0)
}

/// Decades shown on a log-x figure: earlier points (the first estimates, which swing
/// widely) would flatten what a reader looks at, the approach to the final value.
pub(super) const LOG_DECADES: f64 = 3.0;

/// A panel's y range over `x ≥ x_from`, and whether points beyond it were clipped: in a
/// panel of markers only, when a few values dwarf the rest (the full range over 5 times the 5–95 % range), the axis
/// shows the bulk and the others are drawn at its edge, marked.
pub(super) fn y_range(p: &Panel, log_x: bool, x_from: f64) -> ((f64, f64), bool) {
    let mut ys: Vec<f64> = Vec::new();
    for s in &p.series {
        for (i, pt) in s.points.iter().enumerate() {
            if keep(log_x)(pt) && pt.0 >= x_from {
                let e = s
                    .errors
                    .get(i)
                    .copied()
                    .filter(|e| e.is_finite())
                    .unwrap_or(0.0);
                ys.push(pt.1 - e);
                ys.push(pt.1 + e);
            }
        }
    }
    if let Some((v, w)) = p.band {
        ys.push(v - w);
        ys.push(v + w);
    }
    if ys.is_empty() {
        return ((-1.0, 1.0), false);
    }
    ys.sort_by(f64::total_cmp);
    let (mut y0, mut y1) = (ys[0], ys[ys.len() - 1]);
    let mut clipped = false;
    // Only scattered markers are clipped: a line's early transient is part of its shape.
    let scatter = p.series.iter().all(|s| s.markers);
    if scatter && ys.len() >= 10 {
        let q = |f: f64| ys[((ys.len() - 1) as f64 * f).round() as usize];
        let (lo, hi) = (q(0.05), q(0.95));
        if hi > lo && y1 - y0 > 5.0 * (hi - lo) {
            let w = hi - lo;
            (y0, y1) = (y0.max(lo - 0.5 * w), y1.min(hi + 0.5 * w));
            clipped = true;
        }
    }
    if y1 - y0 <= 1e-12 * y0.abs().max(1.0) {
        // A constant series: centre it in a unit-wide window.
        return ((y0 - 1.0, y1 + 1.0), clipped);
    }
    let pad = ((y1 - y0) * 0.08).max(1e-6 * y0.abs().max(y1.abs()).max(1e-9));
    ((y0 - pad, y1 + pad), clipped)
}

/// A tick label: the shortest form of the value at the precision ticks carry, and no
/// "-0" (a tick at zero computed as −1e-17 reads 0).
pub(super) fn tick(v: f64, step: f64) -> String {
    if v.abs() < 1e-9 * step.abs().max(f64::MIN_POSITIVE) {
        return "0".into();
    }
    crate::human::num(v)
}

/// A category axis's tick label: the name at a whole position, nothing between.
pub(super) fn category_tick(v: f64, names: &[String]) -> String {
    let i = v.round();
    if (v - i).abs() > 1e-6 || i < 1.0 {
        return String::new();
    }
    names.get(i as usize - 1).cloned().unwrap_or_default()
}

/// The corner of a panel with the fewest points under where its legend goes (about a
/// third of the width and `h` of the height), so that the legend hides the least data.
pub(super) fn emptiest_corner(
    p: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    log_x: bool,
    h: f64,
) -> SeriesLabelPosition {
    let corners = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    // Ties go to the first (upper right, then upper left, …).
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for pos in corners {
        let n = corner_count(p, (x0, x1), (y0, y1), log_x, &pos, h);
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// The y range with headroom for the legend (`h` of the plot's height) when every corner
/// holds data: the top is raised so that the data lie below the legend's band.
pub(super) fn with_legend_room(
    p: &Panel,
    x: (f64, f64),
    (y0, y1): (f64, f64),
    log_x: bool,
    h: f64,
) -> (f64, f64) {
    let pos = emptiest_corner(p, x, (y0, y1), log_x, h);
    let occupied = corner_count(p, x, (y0, y1), log_x, &pos, h) > 0;
    if occupied && h < 0.8 {
        (y0, y1 + h / (1.0 - h) * (y1 - y0))
    } else {
        (y0, y1)
    }
}

/// Points under the legend at `pos`, `h` of the plot's height tall.
fn corner_count(
    p: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    log_x: bool,
    pos: &SeriesLabelPosition,
    h: f64,
) -> usize {
    let fx = |x: f64| {
        if log_x {
            (x.ln() - x0.ln()) / (x1.ln() - x0.ln())
        } else {
            (x - x0) / (x1 - x0)
        }
    };
    let fy = |y: f64| (y - y0) / (y1 - y0);
    let (xs, ys) = match pos {
        SeriesLabelPosition::UpperLeft => ((0.0, 0.38), (1.0 - h, 1.0)),
        SeriesLabelPosition::LowerRight => ((0.62, 1.0), (0.0, h)),
        SeriesLabelPosition::LowerLeft => ((0.0, 0.38), (0.0, h)),
        _ => ((0.62, 1.0), (1.0 - h, 1.0)),
    };
    p.series
        .iter()
        .flat_map(|s| &s.points)
        .filter(|pt| keep(log_x)(pt))
        .filter(|(x, y)| {
            let (u, v) = (fx(*x), fy(*y));
            (xs.0..=xs.1).contains(&u) && (ys.0..=ys.1).contains(&v)
        })
        .count()
}

/// For each series, the index of an earlier one it coincides with, if any: a legend entry
/// for a line the reader cannot see says so. Two series coincide where their y agree
/// within a thousandth of the panel's height at every point of one inside the other's x
/// range (the other interpolated linearly when its x increase, compared point by point
/// otherwise), that overlap covering at least half of each.
pub(super) fn coincident(series: &[Series], height: f64) -> Vec<Option<usize>> {
    let tol = 1e-3 * height.abs();
    (0..series.len())
        .map(|k| {
            let a = &series[k].points;
            series[..k]
                .iter()
                .position(|b| covers(a, &b.points, tol) && covers(&b.points, a, tol))
        })
        .collect()
}

/// Whether `b` passes within `tol` of the points of `a` inside its x range, and those are
/// at least half of `a`.
fn covers(a: &[(f64, f64)], b: &[(f64, f64)], tol: f64) -> bool {
    if a.is_empty() || b.is_empty() {
        return false;
    }
    let increasing = b.windows(2).all(|w| w[1].0 > w[0].0);
    if !increasing {
        return a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(p, q)| p.0 == q.0 && (p.1 - q.1).abs() <= tol);
    }
    let (lo, hi) = (b[0].0, b[b.len() - 1].0);
    let mut inside = 0;
    for &(x, y) in a.iter().filter(|p| p.0 >= lo && p.0 <= hi) {
        let j = b.partition_point(|q| q.0 < x).min(b.len() - 1);
        let v = if j == 0 || b[j].0 == x {
            b[j].1
        } else {
            let (p, q) = (b[j - 1], b[j]);
            p.1 + (q.1 - p.1) * (x - p.0) / (q.0 - p.0)
        };
        if (v - y).abs() > tol {
            return false;
        }
        inside += 1;
    }
    2 * inside >= a.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(label: &str, points: Vec<(f64, f64)>) -> Series {
        Series {
            markers: true,
            hollow: false,
            label: label.into(),
            points,
            errors: Vec::new(),
            color: None,
        }
    }

    #[test]
    fn an_outlier_is_clipped_not_squashing_the_rest() {
        let mut pts: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, 0.01 * i as f64)).collect();
        pts.push((20.0, -10.56));
        let p = Panel {
            y_label: String::new(),
            series: vec![series("a", pts)],
            band: None,
        };
        let ((y0, y1), clipped) = y_range(&p, false, f64::NEG_INFINITY);
        assert!(clipped && y0 > -1.0 && y1 < 1.0, "{y0} {y1}");
        // Without the outlier nothing is clipped.
        let p = Panel {
            series: vec![series("a", (0..20).map(|i| (i as f64, i as f64)).collect())],
            ..p
        };
        assert!(!y_range(&p, false, f64::NEG_INFINITY).1);
    }

    #[test]
    fn ticks_read_cleanly_and_categories_by_name() {
        assert_eq!(tick(-1e-17, 0.05), "0");
        assert_eq!(tick(140.0, 20.0), "140");
        assert_eq!(tick(0.30000000000000004, 0.1), "0.3");
        let names: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
        assert_eq!(category_tick(2.0, &names), "y");
        assert_eq!(category_tick(2.5, &names), "");
        assert_eq!(category_tick(4.0, &names), "");
    }

    #[test]
    fn coinciding_series_are_found() {
        let a = series("γ_x", vec![(1.0, 0.5), (2.0, 0.6)]);
        let b = series("γ_y", vec![(1.0, 0.5), (2.0, 0.6000001)]);
        let c = series("γ_z", vec![(1.0, 0.1), (2.0, 0.2)]);
        // A longer line on the same path, sampled elsewhere: it coincides where both run.
        let d = series("γ_φ", vec![(1.5, 0.55), (2.0, 0.6), (2.5, 0.65)]);
        // On a tenth of the other: the legend could not claim it is hidden.
        let e = series("γ_θ", vec![(3.0, 0.3), (4.0, 0.4)]);
        let f = series("γ_ψ", (0..20).map(|i| (i as f64, 0.1 * i as f64)).collect());
        assert_eq!(
            coincident(&[a, b, c, d, f, e], 1.0),
            vec![None, Some(0), None, Some(0), None, None]
        );
    }
}

/// A polyline cut to the band `y0 ≤ y ≤ y1`: the pieces inside, each ending where the line
/// crosses the band's edge (linear between the points).
pub(super) fn clip_line(xy: &[(f64, f64)], y0: f64, y1: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |y: f64| (y0..=y1).contains(&y);
    // Where the segment from a to b meets the edge y (a fraction of the way).
    let cross = |a: (f64, f64), b: (f64, f64), y: f64| {
        let f = (y - a.1) / (b.1 - a.1);
        (a.0 + f * (b.0 - a.0), y)
    };
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in xy.iter().enumerate() {
        let prev = i.checked_sub(1).map(|j| xy[j]);
        match (prev, inside(p.1)) {
            (None, true) => current.push(p),
            (None, false) => {}
            (Some(a), true) => {
                if !inside(a.1) {
                    // Entering: from the edge it came through.
                    let edge = if a.1 > y1 { y1 } else { y0 };
                    current.push(cross(a, p, edge));
                }
                current.push(p);
            }
            (Some(a), false) => {
                if inside(a.1) {
                    let edge = if p.1 > y1 { y1 } else { y0 };
                    current.push(cross(a, p, edge));
                    pieces.push(std::mem::take(&mut current));
                } else if (a.1 > y1) != (p.1 > y1) {
                    // Straight across the band between two points.
                    let (e1, e2) = if a.1 > y1 { (y1, y0) } else { (y0, y1) };
                    pieces.push(vec![cross(a, p, e1), cross(a, p, e2)]);
                }
            }
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces.retain(|p| !p.is_empty());
    pieces
}

#[cfg(test)]
mod clip_tests {
    use super::clip_line;

    #[test]
    fn item_13_a_line_leaving_the_scale_is_cut_at_its_edge() {
        // Down from 7 (off the top) to 0.1, out below and back.
        let xy = [(0.0, 7.0), (1.0, 0.4), (2.0, 0.2), (3.0, -1.0), (4.0, 0.1)];
        let p = clip_line(&xy, 0.0, 0.5);
        assert_eq!(p.len(), 2, "{p:?}");
        // Enters through the top at y = 0.5 between x = 0 and 1.
        assert!((p[0][0].1 - 0.5).abs() < 1e-12 && p[0][0].0 > 0.9 && p[0][0].0 < 1.0);
        assert_eq!(p[0].last().unwrap().1, 0.0);
        assert_eq!(*p[1].last().unwrap(), (4.0, 0.1));
        // Wholly inside: one piece, the line itself; wholly outside: none.
        assert_eq!(clip_line(&xy[1..3], 0.0, 0.5), vec![xy[1..3].to_vec()]);
        assert!(clip_line(&[(0.0, 5.0), (1.0, 6.0)], 0.0, 0.5).is_empty());
        // Straight across between two points.
        assert_eq!(clip_line(&[(0.0, 2.0), (1.0, -2.0)], -1.0, 1.0).len(), 1);
    }
}
