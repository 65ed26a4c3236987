//! Tokeniser and recursive-descent parser, resolving names as it goes.

use super::ast::{Fn1, Fn2, Node};
use super::{ExprError, ExprErrorKind};

/// The names an expression may use.
pub(crate) struct Scope<'a> {
    /// State variables, in order.
    pub vars: &'a [String],
    /// Parameters with their values (inlined as constants).
    pub params: &'a [(String, f64)],
}

impl Scope<'_> {
    fn resolve(&self, name: &str) -> Option<Node> {
        if let Some(i) = self.vars.iter().position(|v| v == name) {
            return Some(Node::Var(i as u32));
        }
        if let Some((_, v)) = self.params.iter().find(|(p, _)| p == name) {
            return Some(Node::Const(*v));
        }
        match name {
            "t" => Some(Node::Time),
            "pi" => Some(Node::Const(std::f64::consts::PI)),
            _ => None,
        }
    }

    fn hint(&self, name: &str) -> String {
        let mut known: Vec<&str> = self.vars.iter().map(String::as_str).collect();
        known.extend(self.params.iter().map(|(p, _)| p.as_str()));
        known.extend(["t", "pi"]);
        let close = known
            .iter()
            .filter(|k| edit_distance(k, name) <= 2.min(name.len().saturating_sub(1)).max(1))
            .min_by_key(|k| edit_distance(k, name));
        let list = known.join(", ");
        match close {
            Some(c) => format!(" (did you mean `{c}`? known names: {list})"),
            None => format!(" (known names: {list})"),
        }
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
    LParen,
    RParen,
    Comma,
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => v.to_string(),
        Tok::Name(n) => n.clone(),
        Tok::Op(c) => c.to_string(),
        Tok::LParen => "(".into(),
        Tok::RParen => ")".into(),
        Tok::Comma => ",".into(),
    }
}

/// Splits into tokens with their 1-based character columns.
fn tokenize(src: &str) -> Result<Vec<(Tok, usize)>, ExprError> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let save = i;
                i += 1;
                if i < chars.len() && (chars[i] == '+' || chars[i] == '-') {
                    i += 1;
                }
                if i < chars.len() && chars[i].is_ascii_digit() {
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                } else {
                    i = save; // `2e` is a number followed by a name: reported by the parser
                }
            }
            let text: String = chars[start..i].iter().collect();
            let v: f64 = text.parse().map_err(|_| ExprError {
                column: col,
                kind: ExprErrorKind::BadNumber(text.clone()),
            })?;
            out.push((Tok::Num(v), col));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Tok::Name(chars[start..i].iter().collect()), col));
        } else {
            let tok = match c {
                '+' | '-' | '/' | '^' => Tok::Op(c),
                '*' if chars.get(i + 1) == Some(&'*') => {
                    i += 1;
                    Tok::Op('^')
                }
                '*' => Tok::Op('*'),
                '(' => Tok::LParen,
                ')' => Tok::RParen,
                ',' => Tok::Comma,
                _ => {
                    return Err(ExprError {
                        column: col,
                        kind: ExprErrorKind::UnexpectedChar(c),
                    });
                }
            };
            i += 1;
            out.push((tok, col));
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    end_col: usize,
    scope: &'a Scope<'a>,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|(t, _)| t)
    }
    fn col(&self) -> usize {
        self.toks.get(self.pos).map_or(self.end_col, |(_, c)| *c)
    }
    fn err(&self, kind: ExprErrorKind) -> ExprError {
        ExprError {
            column: self.col(),
            kind,
        }
    }
    fn expected(&self, what: &'static str) -> ExprError {
        match self.peek() {
            None => self.err(ExprErrorKind::UnexpectedEnd(what)),
            Some(t) => self.err(ExprErrorKind::Expected {
                expected: what,
                found: describe(t),
            }),
        }
    }

    fn expr(&mut self) -> Result<Node, ExprError> {
        let mut lhs = self.term()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek() {
            let f = if *c == '+' { Fn2::Add } else { Fn2::Sub };
            self.pos += 1;
            let rhs = self.term()?;
            lhs = Node::Call2(f, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Node, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek() {
            let f = if *c == '*' { Fn2::Mul } else { Fn2::Div };
            self.pos += 1;
            let rhs = self.unary()?;
            lhs = Node::Call2(f, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Node, ExprError> {
        match self.peek() {
            Some(Tok::Op('-')) => {
                self.pos += 1;
                Ok(Node::Neg(Box::new(self.unary()?)))
            }
            Some(Tok::Op('+')) => {
                self.pos += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Node, ExprError> {
        let base = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            self.pos += 1;
            let exp = self.unary()?;
            return Ok(Node::Call2(Fn2::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Node, ExprError> {
        let col = self.col();
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok(Node::Const(v))
            }
            Some(Tok::LParen) => {
                self.pos += 1;
                let e = self.expr()?;
                if self.peek() != Some(&Tok::RParen) {
                    return Err(self.expected("`)`"));
                }
                self.pos += 1;
                Ok(e)
            }
            Some(Tok::Name(name)) => {
                self.pos += 1;
                if self.peek() == Some(&Tok::LParen) {
                    self.pos += 1;
                    return self.call(name, col);
                }
                if let Some(node) = self.scope.resolve(&name) {
                    return Ok(node);
                }
                let kind = if Fn1::from_name(&name).is_some() || Fn2::from_name(&name).is_some() {
                    ExprErrorKind::FunctionAsValue(name)
                } else {
                    ExprErrorKind::UnknownName {
                        hint: self.scope.hint(&name),
                        name,
                    }
                };
                Err(ExprError { column: col, kind })
            }
            _ => Err(self.expected("a number, a name or `(`")),
        }
    }

    /// A call `name(` whose opening parenthesis is consumed.
    fn call(&mut self, name: String, col: usize) -> Result<Node, ExprError> {
        let mut args = Vec::new();
        if self.peek() != Some(&Tok::RParen) {
            loop {
                args.push(self.expr()?);
                match self.peek() {
                    Some(Tok::Comma) => self.pos += 1,
                    Some(Tok::RParen) => break,
                    _ => return Err(self.expected("`,` or `)`")),
                }
            }
        }
        self.pos += 1;
        let arity = |expected: usize, got: usize| ExprError {
            column: col,
            kind: ExprErrorKind::Arity {
                name: name.clone(),
                expected,
                got,
            },
        };
        if let Some(f) = Fn1::from_name(&name) {
            if args.len() != 1 {
                return Err(arity(1, args.len()));
            }
            return Ok(Node::Call1(f, Box::new(args.pop().unwrap())));
        }
        if let Some(f) = Fn2::from_name(&name) {
            if args.len() != 2 {
                return Err(arity(2, args.len()));
            }
            let b = args.pop().unwrap();
            let a = args.pop().unwrap();
            return Ok(Node::Call2(f, Box::new(a), Box::new(b)));
        }
        Err(ExprError {
            column: col,
            kind: ExprErrorKind::UnknownFunction(name),
        })
    }
}

/// Parses one expression into a resolved, constant-folded tree.
pub(crate) fn parse(src: &str, scope: &Scope<'_>) -> Result<Node, ExprError> {
    let toks = tokenize(src)?;
    let mut p = Parser {
        toks,
        pos: 0,
        end_col: src.chars().count() + 1,
        scope,
    };
    if p.peek().is_none() {
        return Err(p.err(ExprErrorKind::UnexpectedEnd("an expression")));
    }
    let node = p.expr()?;
    if p.peek().is_some() {
        return Err(p.expected("an operator or the end"));
    }
    Ok(node.fold())
}
