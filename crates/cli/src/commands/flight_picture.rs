//! A picture of the flight: the vehicle's path with the cable drawn at a few instants, from
//! the side (horizontal distance from the winch against height) and from above, so that a
//! reader sees the catenary's sag and the wind's drift.

use crate::plot::{Figure, Panel, Series, write_figure};
use anyhow::Result;
use std::path::{Path, PathBuf};
use tetherlyap_model::quadrotor::Quadrotor;
use tetherlyap_model::simulate::Trajectory;

/// Instants at which the cable is drawn.
const SNAPSHOTS: usize = 6;

/// `DIR/STEM_side.EXT` and `DIR/STEM_top.EXT` beside `path` (`DIR/STEM.EXT`).
pub fn picture_paths(path: &Path) -> (PathBuf, PathBuf) {
    let stem = path
        .file_stem()
        .map_or("flight".into(), |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or("svg".into(), |e| e.to_string_lossy().into_owned());
    let dir = path.parent().unwrap_or(Path::new(""));
    (
        dir.join(format!("{stem}_side.{ext}")),
        dir.join(format!("{stem}_top.{ext}")),
    )
}

/// Writes the side and top views of `traj` flown by `model` beside `path`; returns their
/// paths, the top view's `None` for a flight with no horizontal motion (it would be an
/// empty plot: the side view's title says so instead).
pub fn write_flight_picture(
    path: &Path,
    title: &str,
    model: &Quadrotor,
    traj: &Trajectory,
) -> Result<(PathBuf, Option<PathBuf>)> {
    let (side, top) = picture_paths(path);
    let n = traj.t.len();
    let horizontal = |x: &[f64]| x[0].hypot(x[1]);
    let path_series = |f: &dyn Fn(&[f64]) -> (f64, f64)| Series {
        markers: false,
        hollow: false,
        errors: Vec::new(),
        color: Some(0),
        label: "vehicle path".into(),
        points: traj.states.iter().map(|x| f(x)).collect(),
    };
    // Snapshots spread over the airborne rows (or all rows if it never flew), leaving out
    // the lowest tenth of the climb, where the cable is too short to show a shape.
    let highest = traj.states.iter().map(|x| x[2]).fold(0.0, f64::max);
    let low = 0.1 * highest;
    let airborne: Vec<usize> = (0..n)
        .filter(|&i| !traj.on_ground[i] && traj.states[i][2] > low)
        .collect();
    let rows = if airborne.is_empty() {
        (0..n).collect()
    } else {
        airborne
    };
    let picks: Vec<usize> = (0..SNAPSHOTS.min(rows.len()))
        .map(|k| rows[(k * (rows.len() - 1)) / (SNAPSHOTS - 1).max(1)])
        .collect();
    let off = model.tether_offset();
    let cables: Vec<(f64, Vec<[f64; 3]>)> = picks
        .iter()
        .map(|&i| {
            let x = &traj.states[i];
            let pts =
                model
                    .tether
                    .shape([x[0], x[1], x[2]], &traj.outputs[i].tether, &x[off..], 60);
            (traj.t[i], pts)
        })
        .filter(|(_, p)| !p.is_empty())
        .collect();
    let cable_series = |f: &dyn Fn(&[f64; 3]) -> (f64, f64)| -> Vec<Series> {
        cables
            .iter()
            .enumerate()
            .map(|(k, (t, pts))| Series {
                markers: false,
                hollow: false,
                errors: Vec::new(),
                color: Some(k + 1),
                label: format!(
                    "cable at t = {} s",
                    crate::human::num((t * 10.0).round() / 10.0)
                ),
                points: pts.iter().map(f).collect(),
            })
            .collect()
    };
    let mut side_series = vec![path_series(&|x| (horizontal(x), x[2]))];
    side_series.extend(cable_series(&|p| (p[0].hypot(p[1]), p[2])));
    let mut top_series = vec![path_series(&|x| (x[0], x[1]))];
    top_series.extend(cable_series(&|p| (p[0], p[1])));
    let mut cable_note = if cables.is_empty() { " (no cable)" } else { "" }.to_string();
    // A flight straight up and down draws a vertical line and a dot: say so.
    let reach = traj
        .states
        .iter()
        .map(|x| horizontal(x))
        .chain(
            cables
                .iter()
                .flat_map(|(_, p)| p.iter().map(|q| q[0].hypot(q[1]))),
        )
        .fold(0.0, f64::max);
    let still = reach < 1e-3;
    if still {
        cable_note.push_str(" (straight above the winch: no horizontal motion)");
    }
    write_figure(
        &side,
        &Figure {
            title: &format!("{title}: side view, winch at 0{cable_note}"),
            x_label: "horizontal distance from the winch (m)",
            log_x: false,
            y_from: None,
            categories: Vec::new(),
            panels: vec![Panel {
                y_label: "height (m)".into(),
                series: side_series,
                band: None,
            }],
        },
    )?;
    if still {
        // No top view of a point; an earlier run's one would mislead.
        let _ = std::fs::remove_file(&top);
        return Ok((side, None));
    }
    // Our frame is east-north-up: x east, y north (a right-handed top view from above).
    write_figure(
        &top,
        &Figure {
            title: &format!("{title}: from above, winch at (0, 0){cable_note}"),
            x_label: "x, east (m)",
            log_x: false,
            y_from: None,
            categories: Vec::new(),
            panels: vec![Panel {
                y_label: "y, north (m)".into(),
                series: top_series,
                band: None,
            }],
        },
    )?;
    Ok((side, Some(top)))
}
