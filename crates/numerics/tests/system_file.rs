//! Systems by name or file: the built-ins with parameters, a TOML file equal to the
//! built-in it writes out, and every error typed and placed.

use tetherlyap_numerics::system_file::{SystemLoadError, load};
use tetherlyap_numerics::{IntegratorConfig, SpectrumConfig};

fn examples() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn the_lorenz_file_runs_the_built_in_lorenz() {
    let cfg = SpectrumConfig {
        transient: 10.0,
        time: 50.0,
        ..Default::default()
    };
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let built_in = load("lorenz", &[("rho".into(), 28.0)]).unwrap();
    let path = examples().join("lorenz.toml");
    let file = load(path.to_str().unwrap(), &[]).unwrap();
    assert_eq!(file.vars, built_in.vars);
    let a = built_in
        .spectrum(&cfg, &integ, &built_in.x0, &mut ())
        .unwrap();
    let b = file.spectrum(&cfg, &integ, &built_in.x0, &mut ()).unwrap();
    for (x, y) in a.exponents.iter().zip(&b.exponents) {
        assert!((x - y).abs() < 1e-9, "{x} vs {y}");
    }
    // The sum rule holds whatever loaded it: −(σ + 1 + β).
    assert!((a.mean_trace.unwrap() + 10.0 + 1.0 + 8.0 / 3.0).abs() < 1e-9);
}

#[test]
fn load_errors_are_typed_and_placed() {
    assert!(matches!(
        load("lorenz", &[("nope".into(), 1.0)]),
        Err(SystemLoadError::UnknownParameter { ref name, .. }) if name == "nope"
    ));
    assert!(matches!(
        load("no-such-system", &[]),
        Err(SystemLoadError::Unknown { .. })
    ));
    let dir = std::env::temp_dir().join(format!("tetherlyap-sysfile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "kind = \"flow\"\nvars = [\"x\", \"y\"]\nx0 = [1.0]\n[rhs]\nx = \"y\"\ny = \"-x\"\n",
    )
    .unwrap();
    let e = load(bad.to_str().unwrap(), &[]).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, SystemLoadError::Invalid { .. }), "{e:?}");
    assert!(
        text.contains("bad.toml:3:") && text.contains("x0: expected 2 values"),
        "{text}"
    );
}
