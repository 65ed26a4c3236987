use super::*;
use crate::{compute_for, evaluate};

fn examples() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/envelopes")
}

fn run(env: &Envelope) -> Search {
    let compute = compute_for(&env.sweep).unwrap();
    search::<SweepError>(env, &compute.columns(), |b| {
        Ok(b.points
            .iter()
            .map(|&i| evaluate(&env.sweep, compute.as_ref(), i))
            .collect())
    })
    .unwrap()
}

fn number(v: &toml::Value) -> f64 {
    v.as_float().unwrap()
}

/// λ1 = a² + b² − 1: the boundary is the unit circle, known in closed form.
#[test]
fn the_rotating_flow_s_boundary_is_the_unit_circle_at_a_quarter_of_the_dense_cost() {
    let env = Envelope::read(&examples().join("circle.toml")).unwrap();
    assert_eq!(env.shape(), [64, 64]);
    let s = run(&env);
    let evaluations = s.points.len();
    assert!(
        evaluations * 4 <= 64 * 64,
        "{evaluations} evaluations of {} dense",
        64 * 64
    );
    let cell = 3.0 / 63.0;
    let b = s.boundary(&env);
    assert!(b.len() > 100, "{} boundary points", b.len());
    for p in &b {
        assert_eq!(p.kind, BoundaryKind::Level, "{p:?}");
        let r = number(&p.values[0]).hypot(number(&p.values[1]));
        assert!(
            (r - 1.0).abs() <= cell,
            "boundary point at radius {r}: {p:?}"
        );
        assert!((p.cell - cell).abs() < 1e-12);
    }
    // No point of the circle is more than two cells from a boundary point.
    for k in 0..720 {
        let t = k as f64 * std::f64::consts::PI / 360.0;
        let (x, y) = (t.cos(), t.sin());
        let nearest = b
            .iter()
            .map(|p| (number(&p.values[0]) - x).hypot(number(&p.values[1]) - y))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 2.0 * cell,
            "circle point at {t} rad: nearest {nearest}"
        );
    }
    // The classes are the closed form's, at every point computed off the circle.
    for (i, p) in &s.points {
        let c = s.refinement.coords(*i);
        let (a, bb) = (
            number(&env.sweep.axes[0].values[c[0]]),
            number(&env.sweep.axes[1].values[c[1]]),
        );
        let exact = a * a + bb * bb - 1.0;
        assert!(
            (p.value - exact).abs() < 1e-6,
            "λ1 {} at ({a}, {bb}), exact {exact}",
            p.value
        );
    }
    // The boundary's segments close around the circle: their lengths add to 2π.
    let length: f64 = s
        .segments(&env, 0, 1, &[0, 0])
        .iter()
        .map(|g| (g.a.0 - g.b.0).hypot(g.a.1 - g.b.1))
        .sum();
    assert!(
        (length - std::f64::consts::TAU).abs() < 0.02,
        "length {length}"
    );
    // The operator's table: at a = 0 the stable b are (−1, 1).
    let table = s.operator_table(&env);
    assert_eq!(table.len(), 9);
    let middle = table
        .iter()
        .find(|r| r.first.as_ref().is_some_and(|v| number(v).abs() < 0.03))
        .unwrap();
    assert_eq!(middle.stable.len(), 1);
    let (lo, hi) = middle.stable[0];
    let a0 = number(middle.first.as_ref().unwrap());
    let half = (1.0 - a0 * a0).sqrt();
    assert!(
        (lo + half).abs() < 0.01 && (hi - half).abs() < 0.01,
        "{lo} {hi}"
    );
    // Rows outside the circle have no stable range.
    assert!(table[0].stable.is_empty());
}

/// The same file asks for the same points in the same rounds: the search is a pure
/// function of the points' values.
#[test]
fn the_search_is_reproducible_and_resumable() {
    let env = Envelope::read(&examples().join("circle.toml")).unwrap();
    let a = run(&env);
    let b = run(&env);
    assert_eq!(a.rounds, b.rounds);
    assert_eq!(
        a.points.keys().collect::<Vec<_>>(),
        b.points.keys().collect::<Vec<_>>()
    );
    // An evaluator that fails midway keeps nothing of its own, but a second search that
    // reads the points already computed asks only for the rest.
    let compute = compute_for(&env.sweep).unwrap();
    let mut done: BTreeMap<usize, Row> = BTreeMap::new();
    let r = search::<SweepError>(&env, &compute.columns(), |b| {
        if b.round == 2 {
            return Err(SweepError::new("test", "stop", "killed"));
        }
        let rows: Vec<Row> = b
            .points
            .iter()
            .map(|&i| evaluate(&env.sweep, compute.as_ref(), i))
            .collect();
        for row in &rows {
            done.insert(row.index, row.clone());
        }
        Ok(rows)
    });
    assert!(r.is_err());
    let before = done.len();
    let mut computed = 0;
    let again = search::<SweepError>(&env, &compute.columns(), |b| {
        Ok(b.points
            .iter()
            .map(|&i| {
                done.get(&i).cloned().unwrap_or_else(|| {
                    computed += 1;
                    evaluate(&env.sweep, compute.as_ref(), i)
                })
            })
            .collect())
    })
    .unwrap();
    assert_eq!(again.points.len(), a.points.len());
    assert_eq!(computed + before, a.points.len());
}

/// A quantity flat at the level within its noise makes no boundary: all inconclusive.
#[test]
fn noise_at_the_level_makes_no_false_boundary() {
    let env = Envelope::read(&examples().join("circle.toml")).unwrap();
    let (q, se) = (0, Some(1));
    // Values scattered around 0 within one standard error of 0.1.
    let fake = |i: usize| Row {
        index: i,
        values: vec![],
        status: Status::Ok,
        error: String::new(),
        quantities: vec![0.1 * (((i * 7919) % 200) as f64 / 100.0 - 1.0), 0.1],
        wall_s: 0.0,
    };
    let cols = ["lambda1".to_string(), "lambda1_stderr".to_string()];
    let s = search::<SweepError>(&env, &cols, |b| {
        Ok(b.points.iter().map(|&i| fake(i)).collect())
    })
    .unwrap();
    assert!(s.points.values().all(|p| p.class == Class::Inconclusive));
    assert!(s.boundary(&env).is_empty());
    // Only the coarse grid was computed: nothing to refine.
    assert_eq!(s.rounds.len(), 1);
    assert_eq!(s.points.len(), 81);
    let _ = (q, se);
}

/// Failed points are their own class, and the boundary says where they border the rest.
#[test]
fn failures_are_a_class_and_their_border_is_reported() {
    let env = Envelope::read(&examples().join("circle.toml")).unwrap();
    let cols = ["lambda1".to_string(), "lambda1_stderr".to_string()];
    // a > 0.75 fails; elsewhere stable.
    let row = |i: usize| {
        let c = env.refinement().coords(i);
        let a = number(&env.sweep.axes[0].values[c[0]]);
        Row {
            index: i,
            values: vec![],
            status: if a > 0.75 { Status::Failed } else { Status::Ok },
            error: if a > 0.75 {
                "blow-up".into()
            } else {
                String::new()
            },
            quantities: if a > 0.75 {
                vec![f64::NAN; 2]
            } else {
                vec![-1.0, 0.01]
            },
            wall_s: 0.0,
        }
    };
    let s = search::<SweepError>(&env, &cols, |b| {
        Ok(b.points.iter().map(|&i| row(i)).collect())
    })
    .unwrap();
    let b = s.boundary(&env);
    assert!(!b.is_empty());
    for p in &b {
        assert_eq!(p.kind, BoundaryKind::Failure);
        let a = number(&p.values[0]);
        assert!((a - 0.75).abs() <= 3.0 / 63.0, "{a}");
    }
    assert!(
        s.points
            .values()
            .any(|p| p.class == Class::Failed && p.error == "blow-up")
    );
}

#[test]
fn bad_envelope_files_name_the_key() {
    let dir = examples();
    let base = "[base]\nsystem = \"../rotating.toml\"\ncompute = \"lyap\"\n";
    let key = |text: &str| Envelope::from_toml(text, "e.toml", &dir).unwrap_err().key;
    assert_eq!(key(base), "axis");
    assert_eq!(key(&format!("{base}[[axis]]\nkey = \"a\"\n")), "axis[0]");
    assert_eq!(
        key(&format!(
            "{base}[[axis]]\nkey = \"a\"\nrange = [1.0, -1.0]\n"
        )),
        "axis[0]"
    );
    assert_eq!(
        key(&format!(
            "{base}[[axis]]\nkey = \"a\"\nrange = [-1.0, 1.0]\nscale = \"log\"\n"
        )),
        "axis[0]"
    );
    let ok = format!("{base}[[axis]]\nkey = \"a\"\nrange = [-1.0, 1.0]\n");
    assert_eq!(
        key(&format!("{ok}[envelope]\nresolution = 1\n")),
        "envelope.resolution"
    );
    assert_eq!(
        key(&format!("{ok}[envelope]\ncoarse = 64\n")),
        "envelope.coarse"
    );
    assert_eq!(
        key(&format!("{ok}[envelope]\nnoise_sigmas = -1.0\n")),
        "envelope.noise_sigmas"
    );
    assert_eq!(key(&format!("{ok}[envelope]\nlevle = 1.0\n")), "envelope");
    let env = Envelope::from_toml(
        &format!("{ok}[envelope]\nquantity = \"lambda9\"\n"),
        "e.toml",
        &dir,
    )
    .unwrap();
    let cols = compute_for(&env.sweep).unwrap().columns();
    assert_eq!(env.columns_of(&cols).unwrap_err().key, "envelope.quantity");
    // A one-axis envelope: its table is the stable range of a (|a| < 1 at b = 0.5: |a| < √0.75).
    let env = Envelope::from_toml(&ok, "e.toml", &dir).unwrap();
    let s = run(&env);
    let t = s.operator_table(&env);
    assert_eq!(t.len(), 1);
    let (lo, hi) = t[0].stable[0];
    assert!(
        (lo + 0.75f64.sqrt()).abs() < 0.01 && (hi - 0.75f64.sqrt()).abs() < 0.01,
        "{lo} {hi}"
    );
}

/// An inconclusive point is computed again with the recheck settings, and its class is
/// the recheck's: a noisy quantity whose error shrinks with a longer window gets a
/// boundary where one run alone leaves the side unknown.
#[test]
fn inconclusive_points_are_rechecked_with_a_longer_window() {
    let text = std::fs::read_to_string(examples().join("circle.toml")).unwrap();
    let text = text.replace(
        "noise_sigmas = 2.0",
        "noise_sigmas = 2.0\nrecheck = [{ \"lyap.time\" = 20.0 }]",
    );
    let env = Envelope::from_toml(&text, "circle.toml", &examples()).unwrap();
    assert_eq!(env.rechecks.len(), 1);
    assert_eq!(env.grid(1).fixed.last().unwrap().key, "lyap.time");
    let cols = ["lambda1".to_string(), "lambda1_stderr".to_string()];
    // The truth: a² + b² − 1; the error 0.2 at level 0 and 0.001 at level 1.
    let mut asked = [0usize; 2];
    let s = search::<SweepError>(&env, &cols, |b| {
        asked[b.level] += b.points.len();
        Ok(b.points
            .iter()
            .map(|&i| {
                let c = env.refinement().coords(i);
                let v = |k: usize| number(&env.sweep.axes[k].values[c[k]]);
                Row {
                    index: i,
                    values: vec![],
                    status: Status::Ok,
                    error: String::new(),
                    quantities: vec![v(0).powi(2) + v(1).powi(2) - 1.0, [0.2, 0.001][b.level]],
                    wall_s: 0.0,
                }
            })
            .collect())
    })
    .unwrap();
    assert!(asked[1] > 0 && asked[1] < asked[0], "{asked:?}");
    let rechecked: Vec<&Point> = s.points.values().filter(|p| p.recheck == 1).collect();
    assert_eq!(rechecked.len(), asked[1]);
    // Rechecked points were within 0.4 of the level; most now have a side.
    assert!(rechecked.iter().all(|p| p.value.abs() <= 0.4));
    let b = s.boundary(&env);
    let level = b.iter().filter(|p| p.kind == BoundaryKind::Level).count();
    assert!(level > 100, "{level} conclusive boundary points");
    // Without the recheck, every point near the circle is inconclusive: no conclusive
    // boundary at all.
    let env0 = Envelope::read(&examples().join("circle.toml")).unwrap();
    let s0 = search::<SweepError>(&env0, &cols, |b| {
        Ok(b.points
            .iter()
            .map(|&i| {
                let c = env0.refinement().coords(i);
                let v = |k: usize| number(&env0.sweep.axes[k].values[c[k]]);
                Row {
                    index: i,
                    values: vec![],
                    status: Status::Ok,
                    error: String::new(),
                    quantities: vec![v(0).powi(2) + v(1).powi(2) - 1.0, 0.2],
                    wall_s: 0.0,
                }
            })
            .collect())
    })
    .unwrap();
    assert!(
        s0.boundary(&env0)
            .iter()
            .all(|p| p.kind != BoundaryKind::Level)
    );
}

/// An envelope of λ1 on `analyze` computes one exponent unless the file says how many.
#[test]
fn an_analyze_envelope_of_lambda1_asks_for_one_exponent() {
    let base = "[base]\npreset = \"paper-flight\"\ncompute = \"analyze\"\n";
    let axis = "[[axis]]\nkey = \"tether.tension\"\nrange = [15.0, 20.0]\n";
    let exps = |text: &str| {
        let e = Envelope::from_toml(text, "e.toml", &examples()).unwrap();
        e.sweep
            .fixed
            .iter()
            .find(|o| o.key == "analyze.exponents")
            .map(|o| o.value.as_integer().unwrap())
    };
    assert_eq!(exps(&format!("{base}{axis}")), Some(1));
    assert_eq!(
        exps(&format!("{base}{axis}[envelope]\nquantity = \"lambda3\"\n")),
        Some(3)
    );
    assert_eq!(
        exps(&format!("{base}{axis}[envelope]\nquantity = \"sum\"\n")),
        None
    );
    let set = "[base.set]\n\"analyze.exponents\" = 12\n";
    assert_eq!(exps(&format!("{base}{set}{axis}")), Some(12));
    let nested = "[base.set.analyze]\nexponents = 6\n";
    let e = Envelope::from_toml(&format!("{base}{nested}{axis}"), "e.toml", &examples()).unwrap();
    let found: Vec<_> = e
        .sweep
        .fixed
        .iter()
        .filter(|o| o.key == "analyze.exponents")
        .collect();
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].value.as_integer(), Some(6));
}
