//! The expression language: values against Rust's own arithmetic, precedence, and the
//! specific error for each kind of bad input.

use tetherlyap_numerics::expr::{ExprErrorKind, ExprSystem, SystemError, SystemKind};
use tetherlyap_numerics::system::Flow;

fn one(src: &str, x: f64, y: f64) -> f64 {
    let sys = ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into()],
        vec![("p".into(), 2.5)],
        &[("x", src), ("y", "0")],
    )
    .unwrap_or_else(|e| panic!("{src}: {e}"));
    let mut out = [0.0; 2];
    sys.rhs(0.25, &[x, y], &mut out).unwrap();
    out[0]
}

fn err(src: &str) -> SystemError {
    ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into()],
        vec![("p".into(), 2.5)],
        &[("x", src), ("y", "0")],
    )
    .unwrap_err()
}

fn kind_col(src: &str) -> (ExprErrorKind, usize) {
    match err(src) {
        SystemError::Expression { error, variable } => {
            assert_eq!(variable, "x");
            (error.kind, error.column)
        }
        e => panic!("{src}: expected an expression error, got {e}"),
    }
}

#[test]
fn values_and_precedence() {
    let (x, y) = (1.3f64, -0.7f64);
    let cases: &[(&str, f64)] = &[
        ("1 + 2 * 3", 7.0),
        ("(1 + 2) * 3", 9.0),
        ("2 ^ 3 ^ 2", 512.0),
        ("-x^2", -(x * x)),
        ("2^-1", 0.5),
        ("x ** 2", x * x),
        ("1e-3 * 2E+2", 0.2),
        (".5 + 2.", 2.5),
        ("p * (y - x)", 2.5 * (y - x)),
        ("x - y - 1", x - y - 1.0),
        ("x / y / 2", x / y / 2.0),
        ("--x", x),
        ("+x", x),
        ("t * 4", 1.0),
        ("pi", std::f64::consts::PI),
        ("sin(x) + cos(y)", x.sin() + y.cos()),
        ("exp(ln(x))", x),
        ("log(x) + log10(100)", x.ln() + 2.0),
        ("sqrt(x) * abs(y)", x.sqrt() * 0.7),
        (
            "sinh(x) - cosh(y) + tanh(x)",
            x.sinh() - y.cosh() + x.tanh(),
        ),
        ("atan(x) + atan2(y, x)", x.atan() + y.atan2(x)),
        ("min(x, y) + max(x, y)", x + y),
        ("pow(x, 2.5)", x.powf(2.5)),
        ("pow(x, y)", x.powf(y)),
        ("y^3", y.powi(3)),
        ("x^y", x.powf(y)),
        (
            "tan(x) + asin(0.5) + acos(0.5) + cbrt(-8)",
            x.tan() + std::f64::consts::FRAC_PI_2 - 2.0,
        ),
    ];
    for (src, want) in cases {
        let got = one(src, x, y);
        assert!((got - want).abs() < 1e-12, "{src}: got {got}, want {want}");
    }
}

#[test]
fn syntax_errors_name_the_column() {
    assert_eq!(kind_col("x + $"), (ExprErrorKind::UnexpectedChar('$'), 5));
    assert_eq!(
        kind_col("x * (y + 1"),
        (ExprErrorKind::UnexpectedEnd("`)`"), 11)
    );
    assert_eq!(
        kind_col(""),
        (ExprErrorKind::UnexpectedEnd("an expression"), 1)
    );
    assert!(matches!(
        kind_col("x y"),
        (ExprErrorKind::Expected { .. }, 3)
    ));
    assert!(matches!(
        kind_col("x + * y"),
        (ExprErrorKind::Expected { .. }, 5)
    ));
    assert!(matches!(
        kind_col("1.2.3"),
        (ExprErrorKind::BadNumber(_), 1)
    ));
}

#[test]
fn unknown_names_and_functions() {
    match kind_col("p * (yy - x)") {
        (ExprErrorKind::UnknownName { name, hint }, 6) => {
            assert_eq!(name, "yy");
            assert!(hint.contains("did you mean `y`"), "{hint}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        kind_col("2 * foo(x)"),
        (ExprErrorKind::UnknownFunction("foo".into()), 5)
    );
    assert!(matches!(
        kind_col("atan2(x)"),
        (
            ExprErrorKind::Arity {
                expected: 2,
                got: 1,
                ..
            },
            1
        )
    ));
    assert_eq!(
        kind_col("x + sin"),
        (ExprErrorKind::FunctionAsValue("sin".into()), 5)
    );
}

#[test]
fn system_level_errors() {
    let vars = || vec!["x".to_string(), "y".to_string()];
    let e = ExprSystem::new(SystemKind::Flow, vars(), vec![], &[("x", "y")]).unwrap_err();
    assert_eq!(e, SystemError::MissingEquation("y".into()));
    let e = ExprSystem::new(
        SystemKind::Flow,
        vars(),
        vec![],
        &[("x", "y"), ("y", "x"), ("z", "1")],
    )
    .unwrap_err();
    assert!(matches!(e, SystemError::ExtraEquation { ref name, .. } if name == "z"));
    let e = ExprSystem::new(SystemKind::Flow, vars(), vec![("x".into(), 1.0)], &[]).unwrap_err();
    assert_eq!(e, SystemError::Duplicate("x".into()));
    let e = ExprSystem::new(SystemKind::Flow, vec!["t".into()], vec![], &[("t", "1")]).unwrap_err();
    assert_eq!(e, SystemError::Reserved("t".into()));
    let e = ExprSystem::new(SystemKind::Flow, vec![], vec![], &[]).unwrap_err();
    assert_eq!(e, SystemError::NoVariables);
    let deep = format!("{}x{}", "(sin(x)+".repeat(40), ")".repeat(40));
    assert!(matches!(
        err(&deep),
        SystemError::Expression { error, .. } if matches!(error.kind, ExprErrorKind::TooDeep(_))
    ));
}

/// Hostile sizes (issue 10): each shape at 10× its limit (and the sizes that once
/// overflowed the stack) is refused with an error, on a test thread's 2 MB stack.
#[test]
fn deep_and_long_expressions_are_refused_not_overflowed() {
    use tetherlyap_numerics::expr::parse::{MAX_LENGTH, MAX_NESTING, MAX_TREE_DEPTH};
    let too_deep = |src: &str| match kind_col(src).0 {
        ExprErrorKind::TooNested { .. } | ExprErrorKind::TooLong { .. } => {}
        k => panic!("{}…: {k:?}", &src[..40.min(src.len())]),
    };
    // A sum of many terms (40,000 once overflowed), 10× the tree-depth limit.
    for n in [40_000, 10 * MAX_TREE_DEPTH] {
        too_deep(&vec!["x"; n].join(" + "));
        too_deep(&vec!["x"; n].join(" * "));
    }
    assert!(matches!(
        kind_col(&vec!["x"; 10 * MAX_TREE_DEPTH].join("+")).0,
        ExprErrorKind::TooNested { .. }
    ));
    // Nested parentheses, calls, unary minus and powers, 10× the nesting limit.
    let n = 10 * MAX_NESTING;
    too_deep(&format!("{}x{}", "(".repeat(n), ")".repeat(n)));
    too_deep(&format!("{}x{}", "sin(".repeat(n), ")".repeat(n)));
    too_deep(&format!("{}x", "-".repeat(15_000)));
    too_deep(&format!("x{}", "^x".repeat(15_000)));
    // Over-long text.
    let long = format!("x{}", " + 0".repeat(MAX_LENGTH));
    assert!(matches!(kind_col(&long).0, ExprErrorKind::TooLong { .. }));
    // Inside the limits: a sum of 1,000 terms and 100 nested parentheses evaluate.
    let sum = vec!["x"; 1000].join(" + ");
    assert_eq!(one(&sum, 0.5, 0.0), 500.0);
    let nested = format!("{}x + 1{}", "(".repeat(100), ")".repeat(100));
    assert_eq!(one(&nested, 2.0, 0.0), 3.0);
}

/// Found by `cargo fuzz run expression`: a first equation needing a deeper evaluation stack
/// than the last one was evaluated on the last one's small stack (index out of bounds).
#[test]
fn fuzz_regression_stack_sized_for_the_deepest_equation() {
    let deep = "x - (x - (x - (x - (x - (x - (x - (x - (x - (x - y)))))))))";
    let sys = ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into()],
        vec![],
        &[("x", deep), ("y", "x")],
    )
    .unwrap();
    let mut out = [0.0; 2];
    sys.rhs(0.0, &[2.0, 3.0], &mut out).unwrap();
    assert_eq!(out, [3.0, 2.0]);
    // The fuzzer's own input, replayed.
    let crash = include_str!("../../../../fuzz/artifacts-kept/expression/crash-6230fb42");
    let mut lines = crash.splitn(2, '\n');
    let (fx, fy) = (lines.next().unwrap_or(""), lines.next().unwrap_or("0"));
    if let Ok(sys) = ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into()],
        vec![("k".into(), 1.5)],
        &[("x", fx), ("y", fy)],
    ) {
        sys.rhs(0.5, &[0.25, -2.0], &mut out).unwrap();
    }
}
