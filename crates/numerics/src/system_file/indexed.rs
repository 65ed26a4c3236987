//! Indexed equations: vector variables (`vars = ["x[40]", "y"]` or `vars = { x = 40 }`)
//! and one equation for all components (`"x[i]" = "(x[i+1] - x[i-2]) * x[i-1] - x[i] + F"`),
//! expanded at load time into one scalar equation per component, so that the interpreter
//! (and anything that compiles its programs) sees an ordinary system.
//!
//! Inside an equation of a vector, `i` is the component's index; `x[e]` names component
//! `e` of vector `x`, where `e` is an integer expression of `i` and whole numbers with
//! `+ - *` and parentheses. An index outside `0 … n−1` follows the vector's boundary
//! (`[boundary] x = "periodic" | "clamped" | "zero"`): periodic wraps it, clamped takes the
//! nearest end (the edge value repeated), zero reads 0. A key with a fixed index (`"x[0]"`)
//! replaces the general equation for that component.

/// Most components of all vector variables together (checked before anything is
/// allocated).
pub const MAX_COMPONENTS: usize = 100_000;

/// What lies beyond a vector's ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// `x[n]` is `x[0]`, `x[-1]` is `x[n-1]`.
    Periodic,
    /// `x[n]` is `x[n-1]`, `x[-1]` is `x[0]`.
    Clamped,
    /// Components beyond the ends are 0.
    Zero,
}

/// A declared variable: a scalar, or a vector of `n` components.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decl {
    /// Its name.
    pub name: String,
    /// Components (`None`: a scalar).
    pub size: Option<usize>,
    /// What lies beyond a vector's ends.
    pub boundary: Boundary,
}

/// The internal (scalar) name of component `k` of vector `name`.
pub fn mangled(name: &str, k: usize) -> String {
    format!("{name}__{k}")
}

/// The name shown for component `k` of vector `name` (CSV columns, labels).
pub fn shown(name: &str, k: usize) -> String {
    format!("{name}[{k}]")
}

/// `x[40]` as (`x`, 40); a plain name as (`name`, None); a message otherwise.
pub fn parse_decl(text: &str) -> Result<(String, Option<usize>), String> {
    let Some((name, rest)) = text.split_once('[') else {
        return Ok((text.to_string(), None));
    };
    let n = rest
        .strip_suffix(']')
        .and_then(|n| n.trim().parse::<usize>().ok())
        .ok_or_else(|| format!("`{text}`: a vector is declared as name[n], n a whole number"))?;
    if n == 0 {
        return Err(format!("`{text}`: a vector needs at least one component"));
    }
    Ok((name.to_string(), Some(n)))
}

/// The component an index names, after the boundary (`None`: beyond a zero boundary).
fn resolve(k: i64, n: usize, b: Boundary) -> Option<usize> {
    let n = n as i64;
    match b {
        Boundary::Periodic => Some(k.rem_euclid(n) as usize),
        Boundary::Clamped => Some(k.clamp(0, n - 1) as usize),
        Boundary::Zero => (0..n).contains(&k).then_some(k as usize),
    }
}

/// An integer expression of `i`: `+ - *`, parentheses, whole numbers.
struct Ints<'a> {
    s: &'a [u8],
    at: usize,
    i: i64,
}

impl Ints<'_> {
    fn skip(&mut self) {
        while self.at < self.s.len() && self.s[self.at].is_ascii_whitespace() {
            self.at += 1;
        }
    }
    fn sum(&mut self) -> Result<i64, String> {
        let mut v = self.product()?;
        loop {
            self.skip();
            match self.s.get(self.at) {
                Some(b'+') => {
                    self.at += 1;
                    v = v.checked_add(self.product()?).ok_or("index overflow")?;
                }
                Some(b'-') => {
                    self.at += 1;
                    v = v.checked_sub(self.product()?).ok_or("index overflow")?;
                }
                _ => return Ok(v),
            }
        }
    }
    fn product(&mut self) -> Result<i64, String> {
        let mut v = self.atom()?;
        loop {
            self.skip();
            if self.s.get(self.at) == Some(&b'*') {
                self.at += 1;
                v = v.checked_mul(self.atom()?).ok_or("index overflow")?;
            } else {
                return Ok(v);
            }
        }
    }
    fn atom(&mut self) -> Result<i64, String> {
        self.skip();
        match self.s.get(self.at) {
            Some(b'-') => {
                self.at += 1;
                Ok(-self.atom()?)
            }
            Some(b'(') => {
                self.at += 1;
                let v = self.sum()?;
                self.skip();
                if self.s.get(self.at) != Some(&b')') {
                    return Err("expected `)` in an index".into());
                }
                self.at += 1;
                Ok(v)
            }
            Some(b'i')
                if !self
                    .s
                    .get(self.at + 1)
                    .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_') =>
            {
                self.at += 1;
                Ok(self.i)
            }
            Some(c) if c.is_ascii_digit() => {
                let start = self.at;
                while self.at < self.s.len() && self.s[self.at].is_ascii_digit() {
                    self.at += 1;
                }
                std::str::from_utf8(&self.s[start..self.at])
                    .ok()
                    .and_then(|t| t.parse().ok())
                    .ok_or_else(|| "index number too large".into())
            }
            _ => Err("an index is an integer expression of i (`i+1`, `2*i-1`, `3`)".into()),
        }
    }
}

/// Evaluates the index expression `text` at `i`.
pub fn index(text: &str, i: i64) -> Result<i64, String> {
    let mut p = Ints {
        s: text.as_bytes(),
        at: 0,
        i,
    };
    let v = p.sum()?;
    p.skip();
    if p.at != text.len() {
        return Err(format!(
            "`{text}`: unexpected `{}` in an index",
            &text[p.at..]
        ));
    }
    Ok(v)
}

/// `equation` for component `i` (`None` for a scalar's equation): every `x[e]` of a
/// vector replaced by its component's internal name (or `0` beyond a zero boundary),
/// every `i` by its value; a vector named without an index is an error.
pub fn expand(equation: &str, i: Option<usize>, decls: &[Decl]) -> Result<String, String> {
    let c: Vec<char> = equation.chars().collect();
    let mut out = String::with_capacity(equation.len() + 16);
    let mut k = 0;
    while k < c.len() {
        let ch = c[k];
        if !(ch.is_alphabetic() || ch == '_')
            || (k > 0 && (c[k - 1].is_alphanumeric() || c[k - 1] == '_' || c[k - 1] == '.'))
        {
            out.push(ch);
            k += 1;
            continue;
        }
        let start = k;
        while k < c.len() && (c[k].is_alphanumeric() || c[k] == '_') {
            k += 1;
        }
        let name: String = c[start..k].iter().collect();
        let vector = decls.iter().find(|d| d.name == name && d.size.is_some());
        if let Some(d) = vector {
            if c.get(k) != Some(&'[') {
                return Err(format!(
                    "`{name}` is a vector of {}: name a component, `{name}[i]`",
                    d.size.unwrap_or(0)
                ));
            }
            let close = c[k..]
                .iter()
                .position(|&x| x == ']')
                .map(|p| k + p)
                .ok_or_else(|| format!("`{name}[` without its `]`"))?;
            let inner: String = c[k + 1..close].iter().collect();
            if i.is_none() && inner.contains('i') {
                return Err(format!(
                    "`{name}[{inner}]`: `i` is only defined in a vector's equation"
                ));
            }
            let at = index(&inner, i.unwrap_or(0) as i64)
                .map_err(|e| format!("`{name}[{inner}]`: {e}"))?;
            let n = d.size.unwrap_or(1);
            match resolve(at, n, d.boundary) {
                Some(m) => out.push_str(&mangled(&name, m)),
                None => out.push('0'),
            }
            k = close + 1;
        } else if name == "i" && c.get(k) != Some(&'(') {
            match i {
                Some(v) => out.push_str(&format!("{v}")),
                None => return Err("`i` is only defined in a vector's equation".into()),
            }
        } else {
            out.push_str(&name);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x(n: usize, b: Boundary) -> Vec<Decl> {
        vec![
            Decl {
                name: "x".into(),
                size: Some(n),
                boundary: b,
            },
            Decl {
                name: "y".into(),
                size: None,
                boundary: Boundary::Periodic,
            },
        ]
    }

    #[test]
    fn lorenz96_s_equation_expands_with_periodic_indices() {
        let d = x(40, Boundary::Periodic);
        let e = "(x[i+1] - x[i-2]) * x[i-1] - x[i] + F";
        assert_eq!(
            expand(e, Some(0), &d).unwrap(),
            "(x__1 - x__38) * x__39 - x__0 + F"
        );
        assert_eq!(
            expand(e, Some(39), &d).unwrap(),
            "(x__0 - x__37) * x__38 - x__39 + F"
        );
        // `i` alone is the index; names that contain an i are left alone.
        assert_eq!(
            expand("sin(i*x[2*i]) + y", Some(3), &d).unwrap(),
            "sin(3*x__6) + y"
        );
    }

    #[test]
    fn clamped_and_zero_boundaries() {
        let c = x(5, Boundary::Clamped);
        assert_eq!(
            expand("x[i-1] + x[i+1]", Some(0), &c).unwrap(),
            "x__0 + x__1"
        );
        assert_eq!(
            expand("x[i-1] + x[i+1]", Some(4), &c).unwrap(),
            "x__3 + x__4"
        );
        let z = x(5, Boundary::Zero);
        assert_eq!(expand("x[i-1] + x[i+1]", Some(4), &z).unwrap(), "x__3 + 0");
    }

    #[test]
    fn bad_indices_say_what_is_wrong() {
        let d = x(4, Boundary::Periodic);
        assert!(
            expand("x + 1", Some(0), &d)
                .unwrap_err()
                .contains("is a vector of 4")
        );
        assert!(
            expand("x[i", Some(0), &d)
                .unwrap_err()
                .contains("without its `]`")
        );
        assert!(
            expand("x[j]", Some(0), &d)
                .unwrap_err()
                .contains("integer expression of i")
        );
        assert!(
            expand("x[i/2]", Some(0), &d)
                .unwrap_err()
                .contains("unexpected `/2`")
        );
        assert!(
            expand("y + i", None, &d)
                .unwrap_err()
                .contains("only defined")
        );
        assert!(
            expand("x[99999999999999999999]", Some(0), &d)
                .unwrap_err()
                .contains("too large")
        );
        assert_eq!(parse_decl("x[40]").unwrap(), ("x".into(), Some(40)));
        assert!(parse_decl("x[0]").is_err());
        assert!(parse_decl("x[a]").is_err());
    }
}
