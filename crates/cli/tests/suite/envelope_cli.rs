//! `tetherlyap envelope`: the closed-form circle, the tethered hover against the dense grid,
//! resuming, shards, threads, Slurm, and bad input.

use crate::common;

use common::{json, ok, refused, scratch};
use std::collections::BTreeMap;
use std::path::Path;

/// A CSV file as rows of named cells.
fn csv_rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            h.iter()
                .cloned()
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &BTreeMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

#[test]
fn the_circle_s_envelope_matches_the_closed_form_at_a_quarter_of_the_grid() {
    let d = scratch("envelope-circle");
    let out = d.join("circle");
    let o = out.to_str().unwrap();
    let v = json(&[
        "envelope",
        "examples/envelopes/circle.toml",
        "--out",
        o,
        "--json",
    ]);
    assert_eq!(v["schema_version"], 1);
    assert_eq!(v["dense_points"], 4096);
    let n = v["evaluations"].as_u64().unwrap() as usize;
    assert!(n * 4 <= 4096, "{n} evaluations");
    assert!((v["ratio"].as_f64().unwrap() - n as f64 / 4096.0).abs() < 1e-12);
    let points = csv_rows(&out.join("points.csv"));
    assert_eq!(points.len(), n);
    let cell = 3.0 / 63.0;
    let boundary = csv_rows(&out.join("boundary.csv"));
    assert_eq!(
        boundary.len() as u64,
        v["boundary_points"]["level"].as_u64().unwrap()
    );
    for b in &boundary {
        let r = num(b, "a").hypot(num(b, "b"));
        assert!((r - 1.0).abs() <= cell, "{b:?}");
        assert_eq!(b["kind"], "level");
    }
    for t in 0..360 {
        let t = (t as f64).to_radians();
        let near = boundary
            .iter()
            .map(|b| (num(b, "a") - t.cos()).hypot(num(b, "b") - t.sin()))
            .fold(f64::INFINITY, f64::min);
        assert!(near <= 2.0 * cell, "{t}: {near}");
    }
    for f in ["envelope.svg", "envelope.png", "results.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The text ends with the operator's table.
    let text = ok(&["envelope", "examples/envelopes/circle.toml", "--out", o]);
    assert!(text.contains("0 computed now"), "{text}");
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("  a = 1.5: none"), "{text}");
    assert!(text.contains("a = 0.02381: -0.9994 to 0.9994"), "{text}");
}

#[test]
fn the_same_file_gives_the_same_points_on_one_thread_or_two_and_as_shards() {
    let d = scratch("envelope-threads");
    let (one, two, sh) = (d.join("one"), d.join("two"), d.join("shards"));
    let f = "examples/envelopes/circle.toml";
    ok(&[
        "envelope",
        f,
        "--out",
        one.to_str().unwrap(),
        "--threads",
        "1",
        "--quiet",
    ]);
    ok(&[
        "envelope",
        f,
        "--out",
        two.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
    ]);
    let read = |p: &Path| std::fs::read(p.join("points.csv")).unwrap();
    assert_eq!(read(&one), read(&two));
    assert_eq!(
        std::fs::read(one.join("boundary.csv")).unwrap(),
        std::fs::read(two.join("boundary.csv")).unwrap()
    );
    // Three shards, each run until the search ends: every shard stops at a round the
    // others still owe, and a last local run finds nothing to compute.
    let s = sh.to_str().unwrap();
    let mut complete = false;
    for _ in 0..20 {
        for k in 0..3 {
            let text = ok(&["envelope", f, "--out", s, "--shard", &format!("{k}/3")]);
            complete = text.contains("the search is complete");
        }
        if complete {
            break;
        }
    }
    assert!(complete);
    let text = ok(&["envelope", f, "--out", s]);
    assert!(text.contains("0 computed now"), "{text}");
    assert_eq!(read(&sh), read(&one));
}

#[test]
fn a_run_cut_short_resumes_and_a_changed_grid_is_refused() {
    let d = scratch("envelope-resume");
    let out = d.join("o");
    let o = out.to_str().unwrap();
    let f = "examples/envelopes/circle.toml";
    // Only the first shard of three: a third of the first round.
    ok(&["envelope", f, "--out", o, "--shard", "0/3"]);
    let v = json(&["envelope", f, "--out", o, "--json"]);
    let (computed, resumed) = (
        v["computed"].as_u64().unwrap(),
        v["resumed"].as_u64().unwrap(),
    );
    assert!(resumed > 20, "{v}");
    assert_eq!(computed + resumed, v["evaluations"].as_u64().unwrap());
    // A cut last line is dropped and its point computed again.
    let rows = out.join("rows.csv");
    let mut text = std::fs::read_to_string(&rows).unwrap();
    text.truncate(text.len() - 10);
    std::fs::write(&rows, text).unwrap();
    let v = json(&["envelope", f, "--out", o, "--json"]);
    assert_eq!(v["computed"], 1, "{v}");
    // Another resolution is another grid: refused unless --restart.
    let text = std::fs::read_to_string(common::root().join(f)).unwrap();
    let other = d.join("other.toml");
    let sys = common::root().join("examples/rotating.toml");
    std::fs::write(
        &other,
        text.replace("resolution = 64", "resolution = 32")
            .replace("../rotating.toml", sys.to_str().unwrap()),
    )
    .unwrap();
    let err = refused(&["envelope", other.to_str().unwrap(), "--out", o]);
    assert!(
        err.contains("another sweep") && err.contains("--restart"),
        "{err}"
    );
    let v = json(&[
        "envelope",
        other.to_str().unwrap(),
        "--out",
        o,
        "--restart",
        "--json",
    ]);
    assert_eq!(v["dense_points"], 1024);
    assert_eq!(v["resumed"], 0);
}

#[test]
fn bad_envelope_input_names_the_file_and_key() {
    let d = scratch("envelope-bad");
    let sys = common::root().join("examples/rotating.toml");
    let base = format!(
        "[base]\nsystem = {:?}\ncompute = \"lyap\"\n[[axis]]\nkey = \"a\"\nrange = [-1.0, 1.0]\n",
        sys.to_str().unwrap()
    );
    let case = |name: &str, extra: &str| {
        let p = d.join(name);
        std::fs::write(&p, format!("{base}{extra}")).unwrap();
        refused(&[
            "envelope",
            p.to_str().unwrap(),
            "--out",
            d.join("o").to_str().unwrap(),
        ])
    };
    let e = case("q.toml", "[envelope]\nquantity = \"lambda7\"\n");
    assert!(
        e.contains("q.toml") && e.contains("envelope.quantity") && e.contains("lambda1"),
        "{e}"
    );
    let e = case("r.toml", "[envelope]\nresolution = 1\n");
    assert!(e.contains("envelope.resolution"), "{e}");
    let e = case("k.toml", "[envelope]\nnoise_sigmas = -2.0\n");
    assert!(e.contains("envelope.noise_sigmas"), "{e}");
    let e = case("x.toml", "[[axis]]\nkey = \"b\"\nrange = [1.0]\n");
    assert!(e.contains("axis"), "{e}");
    let e = refused(&["envelope", "no/such.toml"]);
    assert!(
        e.contains("no/such.toml") && e.contains("cannot read"),
        "{e}"
    );
    let e = refused(&[
        "envelope",
        "examples/envelopes/circle.toml",
        "--shard",
        "3/3",
    ]);
    assert!(e.contains("expected K/N"), "{e}");
    let e = refused(&[
        "envelope",
        "examples/envelopes/circle.toml",
        "--threads",
        "0",
    ]);
    assert!(e.contains("--threads 0"), "{e}");
}

/// The tethered hover over tension × wind at the resolution of a 9 × 9 grid, one exponent
/// and a 10 ms step (cheap points): the envelope's boundary is the dense grid's, within
/// one cell, and its points are the dense grid's own numbers.
#[test]
fn the_hover_s_envelope_is_the_dense_grid_s_boundary() {
    let d = scratch("envelope-hover");
    let body = r#"
[base]
preset = "paper-flight"
compute = "analyze"
window = "hover"
set = { "controller.setpoints" = [[0.0, 0.0, 0.0, 0.0, 0.0], [20.0, 0.0, 0.0, 100.0, 0.0]], "tether.model" = "constant-tension", "sim.duration" = 60.0, "sim.dt" = 0.01, "analyze.exponents" = 1, "phase" = [{ name = "hover", start = 30.0, end = 60.0 }] }
"#;
    let env_file = d.join("hover.toml");
    std::fs::write(
        &env_file,
        format!(
            "{body}[[axis]]\nkey = \"tether.tension\"\nrange = [17.0, 23.0]\n[[axis]]\nkey = \"wind.steady[0]\"\nrange = [0.0, 8.0]\n[envelope]\nresolution = 9\ncoarse = 2\nnoise_sigmas = 1.0\n"
        ),
    )
    .unwrap();
    let sweep_file = d.join("dense.toml");
    std::fs::write(
        &sweep_file,
        format!(
            "{body}[[axis]]\nkey = \"tether.tension\"\nlinspace = {{ start = 17.0, stop = 23.0, n = 9 }}\n[[axis]]\nkey = \"wind.steady[0]\"\nlinspace = {{ start = 0.0, stop = 8.0, n = 9 }}\n"
        ),
    )
    .unwrap();
    let (eo, so) = (d.join("env"), d.join("dense"));
    let v = json(&[
        "envelope",
        env_file.to_str().unwrap(),
        "--out",
        eo.to_str().unwrap(),
        "--json",
    ]);
    ok(&[
        "sweep",
        sweep_file.to_str().unwrap(),
        "--out",
        so.to_str().unwrap(),
        "--quiet",
    ]);
    let dense = csv_rows(&so.join("results.csv"));
    assert_eq!(dense.len(), 81);
    let points = csv_rows(&eo.join("points.csv"));
    // The same numbers, bit for bit, where both computed a point.
    let by_index: BTreeMap<&str, &BTreeMap<String, String>> =
        dense.iter().map(|r| (r["index"].as_str(), r)).collect();
    for p in &points {
        let q = by_index[p["index"].as_str()];
        assert_eq!(p["lambda1"], q["lambda1"], "point {}", p["index"]);
    }
    // The dense grid's classes (k = 1) and its boundary edges.
    let class = |r: &BTreeMap<String, String>| -> &'static str {
        if r["status"] != "ok" {
            return "failed";
        }
        let (v, s) = (num(r, "lambda1"), num(r, "lambda1_stderr"));
        if v < -s {
            "stable"
        } else if v > s {
            "unstable"
        } else {
            "inconclusive"
        }
    };
    let grid: Vec<&'static str> = dense.iter().map(class).collect();
    let (dt, dw) = (6.0 / 8.0, 1.0);
    let mut dense_edges = Vec::new();
    for i in 0..9 {
        for j in 0..9 {
            let a = grid[i * 9 + j];
            for (ni, nj) in [(i + 1, j), (i, j + 1)] {
                if ni < 9 && nj < 9 {
                    let b = grid[ni * 9 + nj];
                    if (a == "stable" && b == "unstable") || (a == "unstable" && b == "stable") {
                        dense_edges.push((
                            17.0 + dt * (i + ni) as f64 / 2.0,
                            dw * (j + nj) as f64 / 2.0,
                        ));
                    }
                }
            }
        }
    }
    let boundary: Vec<(f64, f64)> = csv_rows(&eo.join("boundary.csv"))
        .iter()
        .filter(|b| b["kind"] == "level")
        .map(|b| (num(b, "tether.tension"), num(b, "wind.steady[0]")))
        .collect();
    assert_eq!(
        boundary.len(),
        dense_edges.len(),
        "{boundary:?} vs {dense_edges:?}"
    );
    assert!(
        !boundary.is_empty(),
        "no boundary in the hover's range: {v}"
    );
    for e in &dense_edges {
        let near = boundary
            .iter()
            .map(|b| ((b.0 - e.0) / dt).abs().max(((b.1 - e.1) / dw).abs()))
            .fold(f64::INFINITY, f64::min);
        assert!(
            near <= 1.0,
            "dense boundary edge {e:?}: nearest envelope point {near} cells"
        );
    }
    assert!(v["ratio"].as_f64().unwrap() < 1.0, "{v}");
}

/// The hover over tension × wind × altitude (a third axis of the same flight: the held
/// setpoint's height) at the resolution of a 7 × 7 × 7 grid: every conclusive boundary
/// edge of the dense grid is an envelope boundary point, and the envelope computes fewer
/// points than the grid.
#[test]
fn the_hover_s_envelope_in_three_axes_is_the_dense_grid_s_boundary() {
    let d = scratch("envelope-hover3");
    let body = r#"
[base]
preset = "paper-flight"
compute = "analyze"
window = "hover"
set = { "controller.setpoints" = [[0.0, 0.0, 0.0, 0.0, 0.0], [20.0, 0.0, 0.0, 100.0, 0.0]], "tether.model" = "constant-tension", "sim.duration" = 40.0, "sim.dt" = 0.01, "analyze.exponents" = 1, "phase" = [{ name = "hover", start = 30.0, end = 40.0 }] }
"#;
    let axes = [
        ("tether.tension", 17.0, 23.0),
        ("wind.steady[0]", 0.0, 6.0),
        ("controller.setpoints[1][3]", 40.0, 160.0),
    ];
    let mut env_text = body.to_string();
    let mut sweep_text = body.to_string();
    for (k, lo, hi) in axes {
        env_text += &format!("[[axis]]\nkey = \"{k}\"\nrange = [{lo:?}, {hi:?}]\n");
        sweep_text += &format!(
            "[[axis]]\nkey = \"{k}\"\nlinspace = {{ start = {lo:?}, stop = {hi:?}, n = 7 }}\n"
        );
    }
    env_text += "[envelope]\nresolution = 7\ncoarse = 3\nnoise_sigmas = 1.0\n";
    let (ef, sf) = (d.join("e.toml"), d.join("s.toml"));
    std::fs::write(&ef, env_text).unwrap();
    std::fs::write(&sf, sweep_text).unwrap();
    let (eo, so) = (d.join("env"), d.join("dense"));
    let v = json(&[
        "envelope",
        ef.to_str().unwrap(),
        "--out",
        eo.to_str().unwrap(),
        "--json",
    ]);
    ok(&[
        "sweep",
        sf.to_str().unwrap(),
        "--out",
        so.to_str().unwrap(),
        "--quiet",
    ]);
    let dense = csv_rows(&so.join("results.csv"));
    assert_eq!(dense.len(), 343);
    let side = |r: &BTreeMap<String, String>| -> i32 {
        if r["status"] != "ok" {
            return 9;
        }
        let (v, s) = (num(r, "lambda1"), num(r, "lambda1_stderr"));
        if v < -s {
            -1
        } else if v > s {
            1
        } else {
            0
        }
    };
    let g: Vec<i32> = dense.iter().map(side).collect();
    let boundary: std::collections::BTreeSet<(String, String)> = csv_rows(&eo.join("boundary.csv"))
        .iter()
        .filter(|b| b["kind"] == "level")
        .map(|b| (b["from"].clone(), b["to"].clone()))
        .collect();
    let mut edges = 0;
    for i in 0..343usize {
        let c = [i / 49, (i / 7) % 7, i % 7];
        for (k, stride) in [(0, 49), (1, 7), (2, 1)] {
            if c[k] + 1 < 7 && g[i] * g[i + stride] == -1 {
                edges += 1;
                assert!(
                    boundary.contains(&(i.to_string(), (i + stride).to_string())),
                    "dense boundary edge {i}–{} not found by the envelope",
                    i + stride
                );
            }
        }
    }
    assert!(edges > 0, "no boundary in the range");
    assert_eq!(boundary.len(), edges);
    assert!(v["evaluations"].as_u64().unwrap() < 343, "{v}");
}

/// Four axes: λ1 = a² + b² + c² + d² − 1, the boundary the unit 3-sphere; the figure is
/// the boundary projected on each pair of axes, and every boundary point is within a cell
/// of the sphere.
#[test]
fn a_four_axis_envelope_finds_the_sphere_and_draws_projections() {
    let d = scratch("envelope-4d");
    std::fs::write(
        d.join("sys.toml"),
        "name = \"rot4\"\nkind = \"flow\"\nvars = [\"x\", \"y\"]\nx0 = [1.0, 0.0]\n[params]\na = 0.0\nb = 0.0\nc = 0.0\nd = 0.0\n[rhs]\nx = \"(a*a + b*b + c*c + d*d - 1) * x + y\"\ny = \"-x + (a*a + b*b + c*c + d*d - 1) * y\"\n[defaults]\ntransient = 0.0\ntime = 2.0\ndt = 0.01\ntau = 0.5\n",
    )
    .unwrap();
    let mut text = "[base]\nsystem = \"sys.toml\"\ncompute = \"lyap\"\n".to_string();
    for k in ["a", "b", "c", "d"] {
        text += &format!("[[axis]]\nkey = \"{k}\"\nrange = [-1.2, 1.2]\n");
    }
    text += "[envelope]\nresolution = 9\ncoarse = 2\n";
    let f = d.join("e.toml");
    std::fs::write(&f, text).unwrap();
    let out = d.join("o");
    let v = json(&[
        "envelope",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["dense_points"], 6561);
    let cell = 2.4 / 8.0;
    let b = csv_rows(&out.join("boundary.csv"));
    assert!(b.len() > 50);
    for p in &b {
        let r = ["a", "b", "c", "d"]
            .iter()
            .map(|k| num(p, k).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((r - 1.0).abs() <= cell, "{p:?}");
    }
    let svg = std::fs::read_to_string(out.join("envelope.svg")).unwrap();
    for pair in ["a × b", "a × d", "c × d"] {
        assert!(svg.contains(pair), "no panel {pair}");
    }
}

#[test]
fn an_envelope_on_slurm_equals_the_local_run() {
    if !common::slurm_or_skip() {
        return;
    }
    let d = scratch("envelope-slurm");
    let f = "examples/envelopes/circle.toml";
    let (local, cluster) = (d.join("local"), d.join("slurm"));
    ok(&["envelope", f, "--out", local.to_str().unwrap(), "--quiet"]);
    let text = ok(&[
        "envelope",
        "slurm",
        f,
        "--out",
        cluster.to_str().unwrap(),
        "--array-size",
        "3",
        "--submit",
        "--wait",
    ]);
    assert!(text.contains("submitted job"), "{text}");
    let script = std::fs::read_to_string(cluster.join("slurm/job.sh")).unwrap();
    assert!(
        script.contains("#SBATCH --array=0-2") && script.contains("envelope"),
        "{script}"
    );
    for file in ["points.csv", "boundary.csv"] {
        assert_eq!(
            std::fs::read(local.join(file)).unwrap(),
            std::fs::read(cluster.join(file)).unwrap(),
            "{file}"
        );
    }
}
