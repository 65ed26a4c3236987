//! The expression language: the first line is the right-hand side of `x`, the second that
//! of `y`, over variables `x, y` and a parameter `k`; a system that compiles is evaluated
//! once in `f64`. Errors are fine; a panic or a stack overflow is a bug.
#![no_main]

use tetherlyap_numerics::expr::{ExprSystem, SystemKind};
use tetherlyap_numerics::system::Flow;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut lines = text.splitn(2, '\n');
    let (fx, fy) = (lines.next().unwrap_or(""), lines.next().unwrap_or("0"));
    if let Ok(sys) = ExprSystem::new(
        SystemKind::Flow,
        vec!["x".into(), "y".into()],
        vec![("k".into(), 1.5)],
        &[("x", fx), ("y", fy)],
    ) {
        let mut out = [0.0; 2];
        sys.rhs(0.5, &[0.25, -2.0], &mut out).unwrap();
    }
});
