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

/// Lorenz-96 as one indexed equation (examples/lorenz96.toml) is the built-in, component
/// for component: the same start, the same right-hand side, the same exponents.
#[test]
fn the_indexed_lorenz96_file_is_the_built_in() {
    let built_in = load("lorenz96", &[]).unwrap();
    let path = examples().join("lorenz96.toml");
    let file = load(path.to_str().unwrap(), &[]).unwrap();
    assert_eq!(file.vars.len(), 40);
    assert_eq!(file.vars[3], "x[3]");
    assert_eq!(file.x0, built_in.x0);
    let cfg = SpectrumConfig {
        transient: 5.0,
        time: 20.0,
        tau: 0.1,
        ..Default::default()
    };
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let a = built_in
        .spectrum(&cfg, &integ, &built_in.x0, &mut ())
        .unwrap();
    let b = file.spectrum(&cfg, &integ, &file.x0, &mut ()).unwrap();
    assert_eq!(a.exponents.len(), 40);
    for (x, y) in a.exponents.iter().zip(&b.exponents) {
        assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {y}");
    }
    // The sum rule: trace J = −N exactly.
    assert!((b.mean_trace.unwrap() + 40.0).abs() < 1e-9);
    // A parameter set from outside reaches the indexed equation.
    let f6 = load(path.to_str().unwrap(), &[("F".into(), 6.0)]).unwrap();
    assert_eq!(f6.x0[1], 6.0);
}

/// Indexed equations: boundaries, an exact component's own equation, scalars beside
/// vectors, and errors that name the equation and the index.
#[test]
fn indexed_equations_expand_and_their_errors_name_the_index() {
    use tetherlyap_numerics::system_file::load_text;
    // A damped chain with fixed ends (zero boundary) and one scalar driving x[0].
    let text = r#"
kind = "flow"
vars = ["x[4]", "u"]
x0 = { x = [1.0, 2.0, 3.0, 4.0], u = 0.5 }
[boundary]
x = "zero"
[rhs]
"x[i]" = "x[i-1] - 2*x[i] + x[i+1]"
"x[0]" = "u - 2*x[0] + x[1]"
u = "-u"
"#;
    let s = load_text(text, "<chain>", &[]).unwrap();
    assert_eq!(s.vars, ["x[0]", "x[1]", "x[2]", "x[3]", "u"]);
    // The Jacobian's trace is −2 per component and −1 for u: the sum of the exponents.
    let cfg = SpectrumConfig {
        transient: 0.0,
        time: 400.0,
        tau: 1.0,
        ..Default::default()
    };
    let sp = s
        .spectrum(&cfg, &IntegratorConfig::Rk4 { dt: 0.01 }, &s.x0, &mut ())
        .unwrap();
    assert!((sp.mean_trace.unwrap() + 9.0).abs() < 1e-9);
    // A linear flow: its exponents are its eigenvalues' real parts. The chain's Laplacian
    // with zero ends has −2 + 2cos(kπ/5), k = 1 … 4; u's is −1.
    let mut exact: Vec<f64> = (1..=4)
        .map(|k| -2.0 + 2.0 * (k as f64 * std::f64::consts::PI / 5.0).cos())
        .chain([-1.0])
        .collect();
    exact.sort_by(|a, b| b.total_cmp(a));
    for (got, want) in sp.exponents.iter().zip(&exact) {
        assert!((got - want).abs() < 0.01, "{:?} vs {exact:?}", sp.exponents);
    }
    let err = |t: &str| load_text(t, "<e>", &[]).unwrap_err().to_string();
    let e = err(
        "kind = \"flow\"\nvars = [\"x[3]\"]\nx0 = [0.0, 0.0, 0.0]\n[rhs]\n\"x[i]\" = \"x[i+1] + y\"\n",
    );
    assert!(
        e.contains("rhs.\"x[i]\" at i = 0") && e.contains("unknown name `y`"),
        "{e}"
    );
    let e = err(
        "kind = \"flow\"\nvars = [\"x[3]\"]\nx0 = [0.0, 0.0, 0.0]\n[rhs]\n\"x[i]\" = \"x + 1\"\n",
    );
    assert!(e.contains("is a vector of 3"), "{e}");
    let e =
        err("kind = \"flow\"\nvars = [\"x[3]\"]\nx0 = [0.0, 0.0, 0.0]\n[rhs]\n\"x[5]\" = \"1\"\n");
    assert!(e.contains("rhs.\"x[5]\": not a variable's equation"), "{e}");
    let e = err(
        "kind = \"flow\"\nvars = [\"x[3]\", \"y\"]\nx0 = [0.0, 0.0, 0.0, 0.0]\n[rhs]\n\"x[i]\" = \"1\"\n",
    );
    assert!(e.contains("no equation for `y`"), "{e}");
    let e = err(
        "kind = \"flow\"\nvars = [\"x[2000000]\"]\nx0 = { x = 0.0 }\n[rhs]\n\"x[i]\" = \"1\"\n",
    );
    assert!(e.contains("past 100000 components"), "{e}");
    let e = err("kind = \"flow\"\nvars = [\"x[2]\"]\nx0 = [0.0]\n[rhs]\n\"x[i]\" = \"1\"\n");
    assert!(e.contains("expected 2 values"), "{e}");
    let e =
        err("kind = \"flow\"\nvars = [\"x[2]\"]\nx0 = { x = \"1/i\" }\n[rhs]\n\"x[i]\" = \"1\"\n");
    assert!(e.contains("x0.x at i = 0") && e.contains("inf"), "{e}");
    let e = err(
        "kind = \"flow\"\nvars = [\"x[2]\"]\nx0 = [0.0, 0.0]\n[boundary]\nx = \"mirror\"\n[rhs]\n\"x[i]\" = \"1\"\n",
    );
    assert!(e.contains("boundary.x") && e.contains("periodic"), "{e}");
    // The table form of vars (the issue's), and the names shown.
    let s = load_text(
        "kind = \"map\"\nvars = { x = 3 }\nx0 = { x = \"0.1*i\" }\n[rhs]\n\"x[i]\" = \"0.5*x[i+1]\"\n",
        "<t>",
        &[],
    )
    .unwrap();
    assert_eq!(s.x0, [0.0, 0.1, 0.2]);
}

/// The Jacobian pattern read off the equations: Lorenz-96's row `i` is `{i−2, i−1, i, i+1}`
/// (periodic), and every non-zero of the AD Jacobian at random states lies in it.
#[test]
fn the_pattern_of_a_system_file_is_what_its_equations_read() {
    use tetherlyap_numerics::jacobian::JacobianWorkspace;
    use tetherlyap_numerics::system::Flow;
    use tetherlyap_numerics::system_file::Dynamics;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sys = tetherlyap_numerics::system_file::load(
        root.join("examples/lorenz96.toml").to_str().unwrap(),
        &[],
    )
    .unwrap();
    let Dynamics::User(s) = &sys.dynamics else {
        panic!("a file is user equations")
    };
    let n = s.vars.len();
    let reads = s.reads();
    for (i, row) in reads.iter().enumerate() {
        let mut want: Vec<usize> = [n + i - 2, n + i - 1, i, i + 1]
            .iter()
            .map(|j| j % n)
            .collect();
        want.sort_unstable();
        assert_eq!(row, &want, "row {i}");
    }
    let pattern = s.sparsity().expect("a pattern").pattern;
    let mut ws = JacobianWorkspace::new(n);
    let (mut f, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
    for trial in 0..5 {
        let x: Vec<f64> = (0..n)
            .map(|j| ((j * 7 + trial * 13) % 11) as f64 - 4.5)
            .collect();
        ws.eval(s, 0.0, &x, &mut f, &mut jac).unwrap();
        for i in 0..n {
            for j in 0..n {
                if jac[i * n + j] != 0.0 {
                    assert!(pattern.contains(i, j), "∂f{i}/∂x{j} outside the pattern");
                }
            }
        }
    }
}
