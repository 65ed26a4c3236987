//! Every `--json` output carries `schema_version` (issue 11): field names are an
//! interface, and readers can tell which layout they hold.

use crate::common;

fn write(name: &str, text: &str) -> String {
    let p = common::scratch("schema").join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn every_json_output_has_a_schema_version() {
    let mut series = String::from("t,x\n");
    let mut v = 0.3f64;
    for i in 0..2000 {
        v = 3.9 * v * (1.0 - v);
        series.push_str(&format!("{},{v}\n", i as f64 * 0.01));
    }
    let series = write("series.csv", &series);
    let mut log = String::from("t,x,y,z,phi,theta,psi\n");
    for i in 0..400 {
        let t = i as f64 * 0.05;
        log.push_str(&format!(
            "{t},{},{},{},0,0,0\n",
            t.sin(),
            (1.3 * t).cos(),
            (0.7 * t).sin()
        ));
    }
    let log = write("log.csv", &log);
    let bench = write(
        "bench.csv",
        "rpm,thrust,torque\n1000,1.0,0.01\n2000,4.1,0.04\n3000,8.9,0.09\n4000,16.2,0.16\n",
    );
    let sweep = write(
        "sweep.toml",
        "[base]\nsystem = \"logistic\"\ncompute = \"lyap\"\nset = { \"lyap.time\" = 1000 }\n[[axis]]\nkey = \"r\"\nvalues = [3.9, 4.0]\n",
    );
    let sweep_out = common::scratch("schema").join("sweep_out");
    let sweep_out = sweep_out.to_str().unwrap();
    let runs: [&[&str]; 11] = [
        &["sweep", &sweep, "--out", sweep_out, "--json"],
        &["sweep", "merge", sweep_out, "--json"],
        &["lyap", "lorenz", "--time", "10", "--json"],
        &["trim", "--altitude", "100", "--json"],
        &["simulate", "--set", "sim.duration=5", "--json"],
        &[
            "analyze",
            "--set",
            "sim.duration=30",
            "--set",
            "phase=[]",
            "--json",
            "--quiet",
        ],
        &[
            "lyap-series",
            &series,
            "--column",
            "x",
            "--time-column",
            "t",
            "--json",
        ],
        &[
            "lyap-series",
            &series,
            "--column",
            "x",
            "--time-column",
            "t",
            "--method",
            "eckmann",
            "--json",
        ],
        &["flightlog", &log, "--json"],
        &["identify", "inertia", "--paper-table1", "--json"],
        &["identify", "rotor", &bench, "--radius", "0.2", "--json"],
    ];
    for args in runs {
        let v = common::json(args);
        assert_eq!(v["schema_version"], 1, "{args:?}");
    }
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(std::path::Path::new(sweep_out).join("results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(results["schema_version"], 1);
}

/// The JSON outputs are the model's records (issue 11): every field of the library's
/// serialised analysis and simulation summary is in the CLI's output, with the same value.
#[test]
fn analyze_and_simulate_print_the_models_records() {
    use tetherlyap_model::analysis::{AnalysisSettings, analyze};
    use tetherlyap_model::scenario::ScenarioFile;
    use tetherlyap_model::simulate::simulate;
    let mut f = ScenarioFile::paper();
    f.sim.duration = 30.0;
    f.phase.clear();
    let s = f.build("typed").unwrap();
    // Both sides through JSON text (serde_json's float parsing can differ in the last bit
    // from the value that was printed).
    let same = |cli: &serde_json::Value, record: String| {
        let record: serde_json::Value = serde_json::from_str(&record).unwrap();
        let record = record.as_object().unwrap();
        assert!(record.len() > 5);
        for (k, v) in record {
            assert_eq!(&cli[k], v, "{k}");
        }
    };
    let cli = common::json(&[
        "analyze",
        "--set",
        "sim.duration=30",
        "--set",
        "phase=[]",
        "--json",
        "--quiet",
    ]);
    let an = analyze(&s, &AnalysisSettings::default(), &mut ()).unwrap();
    same(&cli, serde_json::to_string(&an).unwrap());
    let cli = common::json(&["simulate", "--set", "sim.duration=30", "--json"]);
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    same(
        &cli,
        serde_json::to_string(&traj.summary(&s.model)).unwrap(),
    );
}
