//! Numbers for people: a value rounded to the precision it carries, so that an evenly
//! sampled step of 0.01 s reads `0.01`, not `0.010000000000000009` (the JSON keeps every
//! digit).

/// `v` rounded to 12 significant digits and printed in its shortest form.
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    let text = format!("{rounded}");
    if text.len() > 16 {
        format!("{rounded:e}")
    } else {
        text
    }
}

/// `v` to four significant digits, trailing zeros dropped (`54.4`, `-0.6743`).
pub fn four_digits(v: f64) -> String {
    let d = if v == 0.0 {
        0
    } else {
        (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize
    };
    let t = format!("{v:.d$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" { "0".to_string() } else { t }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn rounding_error_is_not_shown() {
        assert_eq!(num(0.010000000000000009), "0.01");
        assert_eq!(num(14.950000000000001), "14.95");
        assert_eq!(num(19.900000000000002), "19.9");
        assert_eq!(num(140.0), "140");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-2.5e-9), "-0.0000000025");
        assert_eq!(num(1.234567891234567e-12), "1.23456789123e-12");
        assert_eq!(num(f64::NAN), "NaN");
    }
}
