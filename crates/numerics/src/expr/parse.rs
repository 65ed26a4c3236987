//! Tokeniser and recursive-descent parser, resolving names as it goes, with limits on
//! nesting, tree depth and length (hostile input is refused, never a stack overflow).

use super::ast::{Fn1, Fn2, Node};
use super::{ExprError, ExprErrorKind};

/// The names an expression may use.
pub(crate) struct Scope<'a> {
    /// State variables, in order.
    pub vars: &'a [String],
    /// Parameters with their values (resolved to [`Node::Param`] leaves).
    pub params: &'a [(String, f64)],
}

impl Scope<'_> {
    fn resolve(&self, name: &str) -> Option<Node> {
        if let Some(i) = self.vars.iter().position(|v| v == name) {
            return Some(Node::Var(i as u32));
        }
        if let Some(i) = self.params.iter().position(|(p, _)| p == name) {
            return Some(Node::Param(i as u32));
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

/// Deepest nesting of parentheses, calls, signs and powers the parser follows.
pub const MAX_NESTING: usize = 200;
/// Deepest expression tree accepted (a chain of `+` or `*` counts a level a term), so that
/// folding, compiling and dropping it stay well inside any thread's stack.
pub const MAX_TREE_DEPTH: usize = 2_000;
/// Longest expression accepted (characters).
pub const MAX_LENGTH: usize = 100_000;

struct Parser<'a> {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    nesting: usize,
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

    /// Counts one more level of nesting (parentheses, unary signs, powers, calls).
    fn enter(&mut self) -> Result<(), ExprError> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(self.err(ExprErrorKind::TooNested {
                what: "nesting",
                max: MAX_NESTING,
            }));
        }
        Ok(())
    }

    /// Checks the depth of a tree being built (a chain of `+` or `*` adds a level a term).
    fn deep(&self, depth: usize) -> Result<usize, ExprError> {
        if depth > MAX_TREE_DEPTH {
            return Err(self.err(ExprErrorKind::TooNested {
                what: "tree depth",
                max: MAX_TREE_DEPTH,
            }));
        }
        Ok(depth)
    }

    fn expr(&mut self) -> Result<(Node, usize), ExprError> {
        let (mut lhs, mut d) = self.term()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek() {
            let f = if *c == '+' { Fn2::Add } else { Fn2::Sub };
            self.pos += 1;
            let (rhs, dr) = self.term()?;
            d = self.deep(d.max(dr) + 1)?;
            lhs = Node::Call2(f, Box::new(lhs), Box::new(rhs));
        }
        Ok((lhs, d))
    }

    fn term(&mut self) -> Result<(Node, usize), ExprError> {
        let (mut lhs, mut d) = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek() {
            let f = if *c == '*' { Fn2::Mul } else { Fn2::Div };
            self.pos += 1;
            let (rhs, dr) = self.unary()?;
            d = self.deep(d.max(dr) + 1)?;
            lhs = Node::Call2(f, Box::new(lhs), Box::new(rhs));
        }
        Ok((lhs, d))
    }

    fn unary(&mut self) -> Result<(Node, usize), ExprError> {
        match self.peek() {
            Some(Tok::Op(c @ ('-' | '+'))) => {
                let neg = *c == '-';
                self.pos += 1;
                self.enter()?;
                let (a, d) = self.unary()?;
                self.nesting -= 1;
                if neg {
                    Ok((Node::Neg(Box::new(a)), self.deep(d + 1)?))
                } else {
                    Ok((a, d))
                }
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<(Node, usize), ExprError> {
        let (base, db) = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            self.pos += 1;
            self.enter()?;
            let (exp, de) = self.unary()?;
            self.nesting -= 1;
            let d = self.deep(db.max(de) + 1)?;
            return Ok((Node::Call2(Fn2::Pow, Box::new(base), Box::new(exp)), d));
        }
        Ok((base, db))
    }

    fn atom(&mut self) -> Result<(Node, usize), ExprError> {
        let col = self.col();
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok((Node::Const(v), 1))
            }
            Some(Tok::LParen) => {
                self.pos += 1;
                self.enter()?;
                let e = self.expr()?;
                self.nesting -= 1;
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
                    self.enter()?;
                    let call = self.call(name, col)?;
                    self.nesting -= 1;
                    return Ok(call);
                }
                if let Some(node) = self.scope.resolve(&name) {
                    return Ok((node, 1));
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
    fn call(&mut self, name: String, col: usize) -> Result<(Node, usize), ExprError> {
        let mut args = Vec::new();
        let mut depth = 0;
        if self.peek() != Some(&Tok::RParen) {
            loop {
                let (a, d) = self.expr()?;
                depth = depth.max(d);
                args.push(a);
                match self.peek() {
                    Some(Tok::Comma) => self.pos += 1,
                    Some(Tok::RParen) => break,
                    _ => return Err(self.expected("`,` or `)`")),
                }
            }
        }
        self.pos += 1;
        let depth = self.deep(depth + 1)?;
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
            return Ok((Node::Call1(f, Box::new(args.pop().unwrap())), depth));
        }
        if let Some(f) = Fn2::from_name(&name) {
            if args.len() != 2 {
                return Err(arity(2, args.len()));
            }
            let b = args.pop().unwrap();
            let a = args.pop().unwrap();
            return Ok((Node::Call2(f, Box::new(a), Box::new(b)), depth));
        }
        Err(ExprError {
            column: col,
            kind: ExprErrorKind::UnknownFunction(name),
        })
    }
}

/// Parses one expression into a resolved tree, its constant sub-trees folded (parameters
/// stay symbolic).
pub(crate) fn parse(src: &str, scope: &Scope<'_>) -> Result<Node, ExprError> {
    let length = src.chars().count();
    if length > MAX_LENGTH {
        return Err(ExprError {
            column: MAX_LENGTH + 1,
            kind: ExprErrorKind::TooLong {
                length,
                max: MAX_LENGTH,
            },
        });
    }
    let toks = tokenize(src)?;
    let mut p = Parser {
        toks,
        pos: 0,
        nesting: 0,
        end_col: src.chars().count() + 1,
        scope,
    };
    if p.peek().is_none() {
        return Err(p.err(ExprErrorKind::UnexpectedEnd("an expression")));
    }
    let (node, _) = p.expr()?;
    if p.peek().is_some() {
        return Err(p.expected("an operator or the end"));
    }
    Ok(node.fold())
}
