use super::*;
use std::path::Path;
use tetherlyap_model::scenario::Scenario;

fn sweep(text: &str) -> Result<Sweep, SweepError> {
    Sweep::from_toml(text, "test.toml", Path::new("."))
}

const GRID: &str = r#"
[base]
preset = "paper"
compute = "trim"
set = { "trim.altitude" = 50.0 }

[[axis]]
key = "tether.density"
values = [0.01, 0.02]

[[axis]]
key = "vehicle.mass"
linspace = { start = 1.0, stop = 2.0, n = 3 }
"#;

#[test]
fn points_are_row_major_with_the_last_axis_fastest() {
    let s = sweep(GRID).unwrap();
    assert_eq!(s.len(), 6);
    assert_eq!(s.coordinates(0), vec![0, 0]);
    assert_eq!(s.coordinates(1), vec![0, 1]);
    assert_eq!(s.coordinates(3), vec![1, 0]);
    assert_eq!(s.coordinates(5), vec![1, 2]);
    let v = s.values(4);
    assert_eq!((v[0].as_float(), v[1].as_float()), (Some(0.02), Some(1.5)));
    // linspace ends exactly on its stop.
    assert_eq!(s.axes[1].values[2].as_float(), Some(2.0));
    let o = s.overrides(4);
    assert_eq!(o[0].key, "trim.altitude");
    assert_eq!(o.last().unwrap().key, "vehicle.mass");
}

#[test]
fn zipped_axes_move_together_and_logspace_is_geometric() {
    let text = r#"
[base]
preset = "paper"
compute = "simulate"
[[axis]]
key = "wind.steady[0]"
logspace = { start = 0.1, stop = 10.0, n = 3 }
[[axis]]
key = "wind.steady[1]"
values = [1.0, 2.0, 3.0]
zip = true
[[axis]]
seeds = 2
"#;
    let s = sweep(text).unwrap();
    assert_eq!(s.len(), 6);
    assert_eq!(s.dims, vec![vec![0, 1], vec![2]]);
    let x: Vec<f64> = s.axes[0]
        .values
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect();
    assert!((x[1] - 1.0).abs() < 1e-12 && x[2] == 10.0, "{x:?}");
    assert_eq!(s.axes[2].key, "wind.seed");
    assert!(s.axes[2].replicates);
    let v = s.values(3);
    assert_eq!(v[1].as_float(), Some(2.0));
    assert_eq!(v[2].as_integer(), Some(2));
}

#[test]
fn bad_sweep_files_name_the_key() {
    let cases = [
        ("[base]\npreset = \"paper\"\n", "compute"),
        (
            "[base]\npreset = \"paper\"\ncompute = \"lyap\"\n",
            "base.compute",
        ),
        (
            "[base]\nsystem = \"lorenz\"\ncompute = \"analyze\"\n",
            "base.compute",
        ),
        (
            "[base]\npreset = \"paper\"\ncompute = \"trim\"\n[[axis]]\nkey = \"a\"\n",
            "axis[0]: give exactly one",
        ),
        (
            "[base]\npreset = \"paper\"\ncompute = \"trim\"\n[[axis]]\nkey = \"a\"\nvalues = [1]\n[[axis]]\nkey = \"b\"\nvalues = [1, 2]\nzip = true\n",
            "axis[1]: zipped with `a`",
        ),
        (
            "[base]\npreset = \"paper\"\ncompute = \"trim\"\nbogus = 1\n",
            "unknown field `bogus`",
        ),
        (
            "[base]\npreset = \"paper\"\ncompute = \"trim\"\n[[axis]]\nkey = \"a\"\nlogspace = { start = 0.0, stop = 1.0, n = 3 }\n",
            "positive",
        ),
        (
            "[base]\nscenario = \"no/such.toml\"\ncompute = \"trim\"\n",
            "base.scenario: cannot read",
        ),
        (
            "[base]\npreset = \"paper\"\ncompute = \"trim\"\n[[axis]]\nkey = \"a\"\nlinspace = { start = 0.0, stop = 1.0, n = 100000000000 }\n",
            "more than 1000000 values",
        ),
        (
            "[base]\npreset = \"paper\"\ncompute = \"trim\"\n[[axis]]\nkey = \"a\"\nseeds = 5000\n[[axis]]\nkey = \"b\"\nseeds = 5000\n",
            "more than 10000000 points",
        ),
    ];
    for (text, want) in cases {
        let e = sweep(text).unwrap_err().to_string();
        assert!(
            e.contains(want) && e.starts_with("test.toml"),
            "{want}: {e}"
        );
    }
}

#[test]
fn item_5_the_hash_is_of_the_parsed_sweep_not_its_text() {
    let a = sweep(GRID).unwrap().hash;
    let commented = format!(
        "# a comment\n\n{}\n# another\n",
        GRID.replace("\n", "   \n")
    );
    assert_eq!(a, sweep(&commented).unwrap().hash);
}

#[test]
fn item_5_logspace_ends_exactly_on_its_ends() {
    let s = sweep(
        "[base]\npreset = \"paper\"\ncompute = \"trim\"\nset = { \"trim.altitude\" = 60.0 }\n[[axis]]\nkey = \"vehicle.mass\"\nlogspace = { start = 1e-7, stop = 3.0, n = 30 }\n",
    )
    .unwrap();
    let v: Vec<f64> = s.axes[0]
        .values
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect();
    assert_eq!((v[0], v[29]), (1e-7, 3.0));
    for w in v.windows(3) {
        // Geometric: equal ratios.
        assert!((w[1] / w[0] - w[2] / w[1]).abs() < 1e-12 * (w[1] / w[0]));
    }
}

#[test]
fn the_hash_follows_the_file() {
    let a = sweep(GRID).unwrap().hash;
    assert_eq!(a, sweep(GRID).unwrap().hash);
    assert_ne!(a, sweep(&GRID.replace("0.02", "0.03")).unwrap().hash);
    assert_eq!(a.len(), 16);
}

#[test]
fn a_trim_point_equals_the_direct_call_and_failures_are_rows() {
    let s = sweep(GRID).unwrap();
    let c = ScenarioCompute::new(&s).unwrap();
    assert_eq!(c.columns()[1], "rpm");
    let row = evaluate(&s, &c, 4);
    assert_eq!(row.status, Status::Ok, "{}", row.error);
    let direct = Scenario::preset_with(
        "paper",
        &[
            Override::new("tether.density", 0.02),
            Override::new("vehicle.mass", 1.5),
        ],
        "test",
    )
    .unwrap();
    let t = tetherlyap_model::trim::hover_rpm(&direct.model, 50.0).unwrap();
    assert_eq!(row.quantities[1], t.rpm);
    // The same point again, bit for bit.
    assert_eq!(evaluate(&s, &c, 4).quantities, row.quantities);
    // A point that cannot hover is a failed row with the trim's message.
    let heavy = sweep(&GRID.replace("stop = 2.0", "stop = 200.0")).unwrap();
    let c = ScenarioCompute::new(&heavy).unwrap();
    let row = evaluate(&heavy, &c, 2);
    assert_eq!(row.status, Status::Failed);
    assert!(!row.error.is_empty() && row.quantities.iter().all(|q| q.is_nan()));
    assert_eq!(evaluate(&heavy, &c, 99).status, Status::Failed);
}

#[test]
fn a_bad_override_fails_before_any_point() {
    let e = ScenarioCompute::new(&sweep(&GRID.replace("vehicle.mass", "vehicle.nope")).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("vehicle.nope"), "{e}");
    let no_trim = GRID.replace("set = { \"trim.altitude\" = 50.0 }", "");
    let e = ScenarioCompute::new(&sweep(&no_trim).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("trim.altitude"), "{e}");
}

#[test]
fn shards_partition_the_points() {
    for n in [1, 2, 3, 7] {
        let mut seen = [0; 20];
        for k in 0..n {
            for (i, s) in seen.iter_mut().enumerate() {
                if shard_of(i, n) == k {
                    *s += 1;
                }
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{n}");
    }
}

#[test]
fn a_hover_sweep_point_is_re_trimmed_for_its_own_model() {
    let s = sweep(
        r#"
[base]
preset = "paper"
compute = "analyze"
set = { "tether.model" = "constant-tension", "sim.duration" = 20.0, "analyze.hover_altitude" = 80.0 }
[[axis]]
key = "tether.tension"
values = [15.0, 20.0]
"#,
    )
    .unwrap();
    let c = ScenarioCompute::new(&s).unwrap();
    let rpm = |i: usize| {
        let (sc, _) = c.scenario_at(&s.overrides(i)).unwrap();
        assert_eq!(sc.x0[2], 80.0);
        assert_eq!(sc.phases.len(), 1);
        assert_eq!(
            (sc.phases[0].name.as_str(), sc.phases[0].end),
            ("hover", 20.0)
        );
        let direct = tetherlyap_model::trim::hover_rpm(&sc.model, 80.0)
            .unwrap()
            .rpm;
        (sc.model.outputs(0.0, &sc.x0).unwrap().rpm, direct)
    };
    let (a, da) = rpm(0);
    let (b, db) = rpm(1);
    assert!(a.iter().all(|w| (w - da).abs() < 1e-9) && b.iter().all(|w| (w - db).abs() < 1e-9));
    assert!(db > da, "more pull needs more thrust: {da} {db}");
}

#[test]
fn a_panicking_point_fails_alone() {
    struct Boom;
    impl Compute for Boom {
        fn columns(&self) -> Vec<String> {
            vec!["q".into()]
        }
        fn run(&self, o: &[Override]) -> Result<Vec<f64>, String> {
            if o.last().is_some_and(|o| o.value.as_float() == Some(2.0)) {
                panic!("boom");
            }
            Ok(vec![1.0])
        }
    }
    let s = sweep(GRID).unwrap();
    let rows: Vec<Row> = (0..6).map(|i| evaluate(&s, &Boom, i)).collect();
    assert_eq!(rows[2].status, Status::Failed);
    assert!(rows[2].error.contains("boom"), "{}", rows[2].error);
    assert_eq!(rows[1].status, Status::Ok);
}

#[test]
fn the_window_is_a_named_phase_of_the_flight() {
    let text = r#"
[base]
preset = "paper-flight"
compute = "analyze"
window = "hover"
set = { "sim.duration" = 30.0, "phase" = [{ name = "hover", start = 22.0, end = 30.0 }] }
[[axis]]
key = "tether.density"
values = [2000.0]
"#;
    let s = sweep(text).unwrap();
    let c = ScenarioCompute::new(&s).unwrap();
    let row = evaluate(&s, &c, 0);
    assert_eq!(row.status, Status::Ok, "{}", row.error);
    let (sc, _) = c.scenario_at(&s.overrides(0)).unwrap();
    let an = tetherlyap_model::analysis::analyze(&sc, &Default::default(), &mut ()).unwrap();
    let hover = an.phases[0].spectrum.as_ref().unwrap();
    assert_eq!(row.quantities[0], hover.exponents[0]);
    assert_ne!(
        row.quantities[0],
        an.flight.spectrum.as_ref().unwrap().exponents[0]
    );
    // A window that names no phase fails before any point (issue 29, item 5).
    let s = sweep(&text.replace("window = \"hover\"", "window = \"cruise\"")).unwrap();
    let e = ScenarioCompute::new(&s).unwrap_err().to_string();
    assert!(
        e.contains("base.window: no phase `cruise` in the scenario (its phases: hover)"),
        "{e}"
    );
    let e = sweep(&text.replace("compute = \"analyze\"", "compute = \"trim\""))
        .unwrap_err()
        .to_string();
    assert!(e.contains("base.window"), "{e}");
}
