//! A system defined by user-written equations, usable as a [`Flow`] or a [`Map`].

use super::ExprError;
use super::parse::{Scope, parse};
use super::program::Program;
use crate::error::RhsError;
use crate::scalar::Scalar;
use crate::system::{Flow, Map};

/// Continuous (`dx/dt = …`) or discrete (`x_{n+1} = …`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SystemKind {
    /// A flow: the equations give the time derivatives.
    Flow,
    /// A map: the equations give the next values; `t` is the iteration index.
    Map,
}

/// Why a set of equations does not define a system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// No variables.
    #[error("the system has no variables")]
    NoVariables,
    /// A variable or parameter name that is not an identifier.
    #[error("`{0}` is not a valid name (letters, digits and `_`, starting with a letter)")]
    InvalidName(String),
    /// A name that is reserved (`t`, `pi`, a function).
    #[error(
        "`{0}` is reserved (the time, a constant or a function) and cannot be a variable or parameter"
    )]
    Reserved(String),
    /// The same name twice.
    #[error("`{0}` is defined twice (variables and parameters share one namespace)")]
    Duplicate(String),
    /// A variable without an equation.
    #[error("no equation for variable `{0}`")]
    MissingEquation(String),
    /// An equation for something that is not a variable.
    #[error("equation for `{name}`, which is not a variable (variables: {vars})")]
    ExtraEquation {
        /// The left-hand side given.
        name: String,
        /// The declared variables.
        vars: String,
    },
    /// A bad expression in the equation of `variable`.
    #[error("equation for `{variable}`: {error}")]
    Expression {
        /// Whose equation.
        variable: String,
        /// What is wrong.
        error: ExprError,
    },
}

/// A system compiled from equations.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprSystem {
    /// Flow or map.
    pub kind: SystemKind,
    /// Variable names, in state order.
    pub vars: Vec<String>,
    /// Parameters and the values compiled in.
    pub params: Vec<(String, f64)>,
    program: Program,
}

fn valid_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_alphabetic())
        && s.chars().all(|ch| ch.is_alphanumeric() || ch == '_')
}

fn reserved(s: &str) -> bool {
    matches!(s, "t" | "pi")
        || super::ast::Fn1::from_name(s).is_some()
        || super::ast::Fn2::from_name(s).is_some()
}

impl ExprSystem {
    /// Compiles `equations` (pairs of variable name and expression, in any order).
    pub fn new(
        kind: SystemKind,
        vars: Vec<String>,
        params: Vec<(String, f64)>,
        equations: &[(&str, &str)],
    ) -> Result<Self, SystemError> {
        if vars.is_empty() {
            return Err(SystemError::NoVariables);
        }
        let mut seen: Vec<&str> = Vec::new();
        for name in vars.iter().chain(params.iter().map(|(p, _)| p)) {
            if !valid_name(name) {
                return Err(SystemError::InvalidName(name.clone()));
            }
            if reserved(name) {
                return Err(SystemError::Reserved(name.clone()));
            }
            if seen.contains(&name.as_str()) {
                return Err(SystemError::Duplicate(name.clone()));
            }
            seen.push(name);
        }
        for (lhs, _) in equations {
            if !vars.iter().any(|v| v == lhs) {
                return Err(SystemError::ExtraEquation {
                    name: lhs.to_string(),
                    vars: vars.join(", "),
                });
            }
        }
        let scope = Scope {
            vars: &vars,
            params: &params,
        };
        let mut trees = Vec::with_capacity(vars.len());
        for v in &vars {
            let (_, src) = equations
                .iter()
                .find(|(lhs, _)| lhs == v)
                .ok_or_else(|| SystemError::MissingEquation(v.clone()))?;
            let tree = parse(src, &scope).map_err(|error| SystemError::Expression {
                variable: v.clone(),
                error,
            })?;
            trees.push(tree);
        }
        let program = Program::compile(&trees).map_err(|(i, error)| SystemError::Expression {
            variable: vars[i].clone(),
            error,
        })?;
        Ok(Self {
            kind,
            vars,
            params,
            program,
        })
    }

    /// The compiled program.
    pub fn program(&self) -> &Program {
        &self.program
    }
}

impl Flow for ExprSystem {
    fn dim(&self) -> usize {
        self.vars.len()
    }
    #[inline]
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        self.program.eval(t, x, dx);
        Ok(())
    }
}

impl Map for ExprSystem {
    fn dim(&self) -> usize {
        self.vars.len()
    }
    #[inline]
    fn next<T: Scalar>(&self, n: u64, x: &[T], next: &mut [T]) {
        self.program.eval(n as f64, x, next)
    }
}
