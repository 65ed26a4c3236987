//! Compiled systems against the interpreter, their reference: random expressions (values
//! and derivatives at random points, to the last bit), hostile arithmetic, parameters as
//! run-time values, and the exponents of the reference systems.

use tetherlyap_numerics::expr::{Backend, ExprSystem, SystemKind};
use tetherlyap_numerics::scalar::Jet;
use tetherlyap_numerics::system::Flow;
use tetherlyap_numerics::system_file;
use tetherlyap_numerics::{IntegratorConfig, SpectrumConfig};

/// SplitMix64: a small, seeded generator (no dependency).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub(crate) fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A test value: mostly moderate, sometimes 0, ±1, huge or tiny.
    pub(crate) fn value(&mut self) -> f64 {
        match self.below(12) {
            0 => 0.0,
            1 => 1.0,
            2 => -1.0,
            3 => 1e300,
            4 => -2.5e-310,
            _ => self.uniform(-3.0, 3.0),
        }
    }
}

const F1: [&str; 15] = [
    "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp", "ln", "log10",
    "sqrt", "cbrt", "abs",
];
const F2: [&str; 4] = ["atan2", "min", "max", "pow"];
const LEAVES: [&str; 7] = ["x", "y", "z", "k", "t", "pi", "2.5"];

/// A random expression over `x y z`, the parameter `k` and the time, `depth` levels deep.
pub(crate) fn expression(r: &mut Rng, depth: u32) -> String {
    if depth == 0 || r.below(5) == 0 {
        return match r.below(9) {
            7 => format!("{}", r.uniform(-4.0, 4.0)),
            8 => format!("{}", r.below(5)),
            i => LEAVES[i as usize].to_string(),
        };
    }
    let d = depth - 1;
    match r.below(10) {
        0..=3 => {
            let op = ["+", "-", "*", "/"][r.below(4) as usize];
            format!("({} {op} {})", expression(r, d), expression(r, d))
        }
        4 => format!("-({})", expression(r, d)),
        5 | 6 => format!("{}({})", F1[r.below(15) as usize], expression(r, d)),
        7 => format!(
            "{}({}, {})",
            F2[r.below(4) as usize],
            expression(r, d),
            expression(r, d)
        ),
        8 => {
            // Whole, negative, real and parameter exponents (compiled in).
            let e = ["2", "3", "-2", "0", "1", "0.5", "k", "(k + 1)", "7"][r.below(9) as usize];
            format!("({})^{e}", expression(r, d))
        }
        _ => expression(r, d),
    }
}

pub(crate) fn system(rhs: &[String; 3], k: f64, backend: Backend) -> Option<ExprSystem> {
    let eqs: Vec<(&str, &str)> = ["x", "y", "z"]
        .iter()
        .zip(rhs)
        .map(|(v, e)| (*v, e.as_str()))
        .collect();
    ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into(), "z".into()],
        vec![("k".into(), k)],
        &eqs,
    )
    .ok()
    .map(|s| s.with_backend(backend))
}

/// Bits equal (every NaN alike), or both zero.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()) || (a == 0.0 && b == 0.0)
}

/// The derivative lanes: as `same`, or the interpreter's NaN where the compiled code left
/// out a term known to be zero (`0 · ∞` in the interpreter). Returns whether exact.
fn same_lane(interpreted: f64, compiled: f64) -> Option<bool> {
    if same(interpreted, compiled) {
        Some(true)
    } else if interpreted.is_nan() {
        Some(false)
    } else {
        None
    }
}

fn compare_lanes<const L: usize>(
    a: &ExprSystem,
    b: &ExprSystem,
    r: &mut Rng,
    t: f64,
    what: &str,
) -> usize {
    let x: Vec<Jet<L>> = (0..3)
        .map(|_| Jet::new(r.value(), std::array::from_fn(|_| r.uniform(-2.0, 2.0))))
        .collect();
    let (mut fa, mut fb) = (vec![Jet::<L>::from(0.0); 3], vec![Jet::<L>::from(0.0); 3]);
    a.rhs(t, &x, &mut fa).unwrap();
    b.rhs(t, &x, &mut fb).unwrap();
    let mut inexact = 0;
    for i in 0..3 {
        assert!(
            same(fa[i].re, fb[i].re),
            "{what}: value of f{i} at {x:?}: interpreted {} compiled {}",
            fa[i].re,
            fb[i].re
        );
        for l in 0..L {
            match same_lane(fa[i].du[l], fb[i].du[l]) {
                Some(true) => {}
                Some(false) => inexact += 1,
                None => panic!(
                    "{what}: lane {l} of f{i} at {x:?}: interpreted {} compiled {}",
                    fa[i].du[l], fb[i].du[l]
                ),
            }
        }
    }
    inexact
}

#[test]
fn random_expressions_agree_with_the_interpreter_bit_for_bit() {
    let mut r = Rng(20261224);
    let (mut systems, mut lanes, mut inexact) = (0, 0, 0);
    while systems < 400 {
        let rhs = [
            expression(&mut r, 5),
            expression(&mut r, 4),
            expression(&mut r, 3),
        ];
        let k = r.uniform(-2.0, 3.0);
        let Some(a) = system(&rhs, k, Backend::Interpreted) else {
            continue;
        };
        let b = system(&rhs, k, Backend::Compiled).unwrap();
        assert_eq!(b.backend(), Backend::Compiled, "{:?}", b.note());
        systems += 1;
        let what = format!("{rhs:?} with k = {k}");
        for _ in 0..4 {
            let (x, t) = ([r.value(), r.value(), r.value()], r.value());
            let (mut fa, mut fb) = ([0.0; 3], [0.0; 3]);
            a.rhs(t, &x, &mut fa).unwrap();
            b.rhs(t, &x, &mut fb).unwrap();
            for i in 0..3 {
                assert!(
                    same(fa[i], fb[i]),
                    "{what}: f{i} at {x:?}, t = {t}: interpreted {} compiled {}",
                    fa[i],
                    fb[i]
                );
            }
            inexact += compare_lanes::<8>(&a, &b, &mut r, t, &what);
            inexact += compare_lanes::<3>(&a, &b, &mut r, t, &what);
            lanes += 3 * (8 + 3);
        }
    }
    // NaN against a number only where a term `0 · ∞` was left out (the points include
    // 1e300 and subnormals, so infinities are common): a few per cent.
    assert!(inexact * 20 < lanes, "{inexact} of {lanes} lanes differ");
}

#[test]
fn hostile_arithmetic_gives_the_interpreters_ieee_results() {
    let rhs = [
        "x / 0 + ln(-y) + sqrt(-1)".to_string(),
        "exp(1000 * x) - exp(1000 * x) + 1e308 * 1e308 * y".to_string(),
        "acos(2 + z) + pow(-8, 1/3) + (0/0)^2 + min(0/0, x) + max(x, 0/0)".to_string(),
    ];
    let a = system(&rhs, 1.0, Backend::Interpreted).unwrap();
    let b = system(&rhs, 1.0, Backend::Compiled).unwrap();
    for x in [
        [1.0, 2.0, 3.0],
        [0.0, -0.0, -1.0],
        [f64::INFINITY, f64::NAN, -3.0],
    ] {
        let (mut fa, mut fb) = ([0.0; 3], [0.0; 3]);
        a.rhs(0.0, &x, &mut fa).unwrap();
        b.rhs(0.0, &x, &mut fb).unwrap();
        for i in 0..3 {
            assert!(same(fa[i], fb[i]), "f{i} at {x:?}: {} vs {}", fa[i], fb[i]);
        }
    }
}

#[test]
fn parameters_are_run_time_values_and_the_code_is_shared() {
    let rhs = [
        "k * (y - x)".to_string(),
        "x * (28 - z) - y".to_string(),
        "x * y - k / 3 * z".to_string(),
    ];
    let a = system(&rhs, 10.0, Backend::Compiled).unwrap();
    let b = system(&rhs, 7.5, Backend::Compiled).unwrap();
    assert!(
        a.shares_code_with(&b),
        "two parameter values, one compilation"
    );
    let (mut fa, mut fb) = ([0.0; 3], [0.0; 3]);
    a.rhs(0.0, &[1.0, 2.0, 3.0], &mut fa).unwrap();
    b.rhs(0.0, &[1.0, 2.0, 3.0], &mut fb).unwrap();
    assert_eq!(fa, [10.0, 23.0, 2.0 - 10.0 / 3.0 * 3.0]);
    assert_eq!(fb, [7.5, 23.0, 2.0 - 7.5 / 3.0 * 3.0]);
    // The same shape with other parameter-only sub-expressions (`k` against `k + 1`)
    // shares the code, and each gets its own values (a bug the fuzz target found).
    let other = [
        "(k + 1) * (y - x)".to_string(),
        rhs[1].clone(),
        "x * y - (k * 4) / 3 * z".to_string(),
    ];
    let c = system(&other, 10.0, Backend::Compiled).unwrap();
    assert!(a.shares_code_with(&c));
    let mut fc = [0.0; 3];
    c.rhs(0.0, &[1.0, 2.0, 3.0], &mut fc).unwrap();
    assert_eq!(fc, [11.0, 23.0, 2.0 - 40.0 / 3.0 * 3.0]);
    // An exponent is compiled in: another value is other code, and right.
    let p = |k| {
        let rhs = ["x^k".to_string(), "y".to_string(), "z".to_string()];
        system(&rhs, k, Backend::Compiled).unwrap()
    };
    let (p2, p3) = (p(2.0), p(3.0));
    assert!(!p2.shares_code_with(&p3));
    let mut f = [0.0; 3];
    p3.rhs(0.0, &[1.5, 0.0, 0.0], &mut f).unwrap();
    assert_eq!(f[0], 1.5f64.powi(3));
}

/// Relative agreement of two spectra.
fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() <= tol * x.abs().max(1e-300),
            "{what}: {a:?} vs {b:?}"
        );
    }
}

#[test]
fn reference_systems_give_the_interpreters_exponents() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (file, time) in [
        ("examples/lorenz.toml", 200.0),
        ("examples/rossler.toml", 400.0),
        ("examples/henon.toml", 2e4),
        ("examples/lorenz96.toml", 20.0),
    ] {
        let path = root.join(file);
        let compiled = system_file::load(path.to_str().unwrap(), &[]).unwrap();
        let interpreted = compiled.clone().with_backend(Backend::Interpreted);
        assert_eq!(compiled.backend(), Some(Backend::Compiled), "{file}");
        let c = SpectrumConfig {
            time,
            transient: time / 10.0,
            ..Default::default()
        };
        let integ = IntegratorConfig::Rk4 { dt: 0.01 };
        let a = interpreted
            .spectrum(&c, &integ, &interpreted.x0, &mut ())
            .unwrap();
        let b = compiled
            .spectrum(&c, &integ, &compiled.x0, &mut ())
            .unwrap();
        assert_close(&a.exponents, &b.exponents, 1e-12, file);
    }
}
