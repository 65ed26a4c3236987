//! What an envelope run writes: `points.csv` (every evaluation), `boundary.csv` (one row
//! per boundary point), `results.json` (counts, ratio, rounds, timing, the operator's
//! table), the figure (`envelope.svg`/`.png`), and the text ending with the operator's
//! table.

use super::{Loaded, Ran};
use crate::commands::sweep::store::{cell, shortest};
use crate::plot::{EnvelopeMap, MapPanel, Mark, write_envelope_map};
use anyhow::{Context, Result};
use serde_json::{Value, json};
use std::path::Path;
use tetherlyap_sweep::envelope::{BoundaryKind, Class, Scale, Search, lattice::breakpoints};

/// An axis value for people: numbers to four significant digits, others as written.
fn shown(v: &toml::Value) -> String {
    v.as_float()
        .map_or_else(|| cell(v), crate::human::four_digits)
}

/// What was written, for the text and `--json`.
pub(crate) struct Written {
    /// The `--json` summary (results.json without its point lists).
    pub summary: Value,
    /// The figure, or why there is none.
    pub figure: std::result::Result<String, String>,
}

/// An axis' label with its unit.
fn axis_label(l: &Loaded, k: usize) -> String {
    l.meta.axis_label(k)
}

/// The quantity's label, as the sweep's colour bar writes it (`λ1 (1/s)`).
fn quantity_label(l: &Loaded) -> String {
    crate::commands::sweep::plot_label(&l.env.quantity, &l.meta.compute)
}

fn csv_write(path: &Path, rows: Vec<Vec<String>>) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    for r in rows {
        w.write_record(&r)?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Writes the outputs of a finished search.
pub(crate) fn write(l: &Loaded, s: &Search, ran: &Ran, wall_s: f64) -> Result<Written> {
    let env = &l.env;
    std::fs::create_dir_all(&l.dir)?;
    let q = &env.quantity;
    // points.csv
    let mut rows = vec![{
        let mut h = vec!["index".to_string()];
        h.extend(l.meta.axes.iter().cloned());
        h.extend([
            q.clone(),
            format!("{q}_stderr"),
            "class".into(),
            "error".into(),
            "round".into(),
            "recheck".into(),
        ]);
        h
    }];
    for p in s.points.values() {
        let mut r = vec![p.index.to_string()];
        r.extend(env.sweep.values(p.index).iter().map(cell));
        // No value (a failed point): an empty cell, as in a sweep's results.csv.
        let cell_of = |v: f64| {
            if v.is_nan() {
                String::new()
            } else {
                shortest(v)
            }
        };
        r.extend([
            cell_of(p.value),
            cell_of(p.stderr),
            p.class.as_str().into(),
            p.error.clone(),
            p.round.to_string(),
            p.recheck.to_string(),
        ]);
        rows.push(r);
    }
    csv_write(&l.dir.join("points.csv"), rows)?;
    // boundary.csv
    let boundary = s.boundary(env);
    let mut rows = vec![{
        let mut h: Vec<String> = l.meta.axes.clone();
        h.extend([
            "along".into(),
            "cell".into(),
            "kind".into(),
            "from".into(),
            "to".into(),
        ]);
        h
    }];
    for b in &boundary {
        let mut r: Vec<String> = b.values.iter().map(cell).collect();
        r.extend([
            l.meta.axes[b.axis].clone(),
            shortest(b.cell),
            b.kind.as_str().into(),
            b.between[0].to_string(),
            b.between[1].to_string(),
        ]);
        rows.push(r);
    }
    csv_write(&l.dir.join("boundary.csv"), rows)?;
    // results.json: the library's record of the search, with this run's file and timing.
    let rate = if ran.compute_s > 0.0 {
        ran.computed as f64 / ran.compute_s
    } else {
        0.0
    };
    let mut summary = serde_json::to_value(s.summary(env))?;
    let run = json!({
        "schema_version": tetherlyap_numerics::SCHEMA_VERSION,
        "file": l.file.display().to_string(),
        "out": l.dir.display().to_string(),
        "hash": l.meta.hash,
        "computed": ran.computed,
        "resumed": ran.resumed,
        "threads": ran.threads,
        "compute_s": ran.compute_s,
        "points_per_s": rate,
        "wall_s": wall_s,
    });
    if let (Value::Object(m), Value::Object(r)) = (&mut summary, run) {
        m.extend(r);
    }
    std::fs::write(
        l.dir.join("results.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    let figure = figure(l, s)?;
    Ok(Written { summary, figure })
}

/// The figure: two continuous axes — one panel; three — a slice of the first two per
/// coarse value of the third (at most nine); four or more — every boundary point projected
/// onto each pair of continuous axes (at most fifteen pairs). A categorical axis beyond
/// the first two continuous ones is sliced like the third; fewer than two continuous axes
/// give no figure.
fn figure(l: &Loaded, s: &Search) -> Result<std::result::Result<String, String>> {
    let env = &l.env;
    let d = env.scales.len();
    let cont: Vec<usize> = (0..d)
        .filter(|&k| env.scales[k] != Scale::Categorical)
        .collect();
    if cont.len() < 2 {
        return Ok(Err(
            "the figure needs two continuous axes (range = […])".into()
        ));
    }
    let ends = |k: usize| {
        let v = &env.sweep.axes[k].values;
        (
            (
                v[0].as_float().unwrap_or(0.0),
                v[v.len() - 1].as_float().unwrap_or(1.0),
            ),
            env.scales[k] == Scale::Log,
        )
    };
    let panels = if d >= 4 {
        projections(l, s, &cont, &ends)
    } else {
        slices(l, s, cont[0], cont[1], &ends)
    };
    let title = format!(
        "Envelope: {} = {} ({} evaluations of a {}-point grid, {:.0} %){}",
        env.quantity,
        shortest(env.level),
        s.points.len(),
        env.sweep.len(),
        100.0 * s.points.len() as f64 / env.sweep.len() as f64,
        if d >= 4 {
            ": boundary points projected on each pair of axes"
        } else {
            ""
        }
    );
    let ql = quantity_label(l);
    let map = EnvelopeMap {
        title: &title,
        value_label: &ql,
        level: env.level,
        panels,
    };
    for ext in ["svg", "png"] {
        write_envelope_map(&l.dir.join(format!("envelope.{ext}")), &map)?;
    }
    Ok(Ok("envelope.svg/.png".into()))
}

type Ends<'a> = dyn Fn(usize) -> ((f64, f64), bool) + 'a;

/// Panels of axes `(x, y)`: one per coarse value of the third axis (every value of a
/// categorical one), the others at their first values.
fn slices(l: &Loaded, s: &Search, x: usize, y: usize, ends: &Ends<'_>) -> Vec<MapPanel> {
    let env = &l.env;
    let d = env.scales.len();
    let others: Vec<usize> = (0..d).filter(|&k| k != x && k != y).collect();
    let r = &s.refinement;
    let slices: Vec<Vec<usize>> = match others.first() {
        None => vec![vec![0; d]],
        Some(&z) => {
            let vals = if r.continuous[z] {
                breakpoints(r.n[z], r.stride[z])
            } else {
                (0..r.n[z]).collect()
            };
            let step = vals.len().div_ceil(9);
            vals.into_iter()
                .step_by(step.max(1))
                .map(|cz| {
                    let mut at = vec![0; d];
                    at[z] = cz;
                    at
                })
                .collect()
        }
    };
    slices
        .iter()
        .map(|at| {
            let title = others
                .iter()
                .map(|&k| {
                    format!(
                        "{} = {}",
                        l.meta.axes[k],
                        shown(&env.sweep.axes[k].values[at[k]])
                    )
                })
                .collect::<Vec<_>>()
                .join(", ");
            let points = s
                .points
                .values()
                .filter_map(|p| {
                    let c = r.coords(p.index);
                    if others.iter().any(|&k| c[k] != at[k]) {
                        return None;
                    }
                    let v = |k: usize| {
                        env.sweep.axes[k].values[c[k]]
                            .as_float()
                            .unwrap_or(f64::NAN)
                    };
                    let mark = match p.class {
                        Class::Failed => Mark::Failed,
                        Class::Inconclusive => Mark::Inconclusive,
                        _ => Mark::Conclusive,
                    };
                    Some((v(x), v(y), p.value, mark))
                })
                .collect();
            let segments = s
                .segments(env, x, y, at)
                .into_iter()
                .map(|g| (g.a, g.b, g.kind == BoundaryKind::Level))
                .collect();
            MapPanel {
                title: if title.is_empty() {
                    format!("{} evaluations", s.points.len())
                } else {
                    title
                },
                x_label: axis_label(l, x),
                y_label: axis_label(l, y),
                x: ends(x),
                y: ends(y),
                points,
                segments,
            }
        })
        .collect()
}

/// One panel per pair of continuous axes: every boundary point (a crossing of the level,
/// conclusive or within the noise) projected onto the pair.
fn projections(l: &Loaded, s: &Search, cont: &[usize], ends: &Ends<'_>) -> Vec<MapPanel> {
    let env = &l.env;
    let boundary = s.boundary(env);
    let mut panels = Vec::new();
    for (n, &i) in cont.iter().enumerate() {
        for &j in &cont[n + 1..] {
            let points = boundary
                .iter()
                .filter(|b| b.kind != BoundaryKind::Failure)
                .map(|b| {
                    let v = |k: usize| b.values[k].as_float().unwrap_or(f64::NAN);
                    let mark = if b.kind == BoundaryKind::Level {
                        Mark::Boundary
                    } else {
                        Mark::Inconclusive
                    };
                    (v(i), v(j), env.level, mark)
                })
                .collect();
            panels.push(MapPanel {
                title: format!("{} × {}", l.meta.axes[i], l.meta.axes[j]),
                x_label: axis_label(l, i),
                y_label: axis_label(l, j),
                x: ends(i),
                y: ends(j),
                points,
                segments: Vec::new(),
            });
        }
    }
    panels.truncate(15);
    panels
}

/// The text: what was computed and written, then the operator's table.
pub(crate) fn print(l: &Loaded, s: &Search, ran: &Ran, w: &Written) {
    let env = &l.env;
    let sum = &w.summary;
    println!(
        "{} evaluations ({} computed now, {} read) of the {}-point dense grid ({:.1} %), {} rounds, on {} thread(s) in {:.3} s",
        s.points.len(),
        ran.computed,
        ran.resumed,
        env.sweep.len(),
        100.0 * s.points.len() as f64 / env.sweep.len() as f64,
        s.rounds.len(),
        ran.threads,
        ran.compute_s
    );
    if !env.rechecks.is_empty() {
        println!(
            "rechecked with a longer window (envelope.recheck): {} point(s) per level",
            sum["rechecked"]
        );
    }
    let c = &sum["classes"];
    println!(
        "points: {} stable, {} unstable, {} inconclusive (within {} standard errors of {}), {} failed",
        c["stable"],
        c["unstable"],
        c["inconclusive"],
        shortest(env.noise_sigmas),
        shortest(env.level),
        c["failed"]
    );
    let b = &sum["boundary_points"];
    println!(
        "boundary: {} points where {} crosses {}, {} within the noise, {} where failures border the rest",
        b["level"],
        env.quantity,
        shortest(env.level),
        b["inconclusive"],
        b["failure"]
    );
    let figure = match &w.figure {
        Ok(f) => format!(", {f}"),
        Err(why) => format!(" (no figure: {why})"),
    };
    println!(
        "wrote {}/points.csv, boundary.csv, results.json{figure}",
        l.dir.display()
    );
    let table = s.operator_table(env);
    if table.is_empty() {
        return;
    }
    let second = if env.scales.len() == 1 { 0 } else { 1 };
    let unit = l.meta.units.get(second).cloned().unwrap_or_default();
    let fmt = crate::human::four_digits;
    println!();
    let rest = if env.scales.len() > 2 {
        " (the other axes at their first values)".to_string()
    } else {
        String::new()
    };
    println!(
        "stable side ({} < {}): {} for each {}{rest}",
        env.quantity,
        shortest(env.level),
        axis_label(l, second),
        if second == 0 {
            "run".to_string()
        } else {
            axis_label(l, 0)
        }
    );
    for row in &table {
        let mut notes = Vec::new();
        if row.inconclusive > 0 {
            notes.push(format!("{} inconclusive", row.inconclusive));
        }
        if row.failed > 0 {
            notes.push(format!("{} failed", row.failed));
        }
        let notes = if notes.is_empty() {
            String::new()
        } else {
            format!(" ({} point(s) on the line)", notes.join(", "))
        };
        let ranges = if row.stable.is_empty() {
            "none".to_string()
        } else {
            row.stable
                .iter()
                .map(|(a, b)| format!("{} to {}", fmt(*a), fmt(*b)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let unit = if unit.is_empty() || row.stable.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        match &row.first {
            Some(v) => {
                let first = shown(v);
                let u0 = l.meta.units.first().filter(|u| !u.is_empty());
                let u0 = u0.map(|u| format!(" {u}")).unwrap_or_default();
                println!("  {} = {first}{u0}: {ranges}{unit}{notes}", l.meta.axes[0])
            }
            None => println!("  {ranges}{unit}{notes}"),
        }
    }
}
