//! A system defined by user-written equations, usable as a [`Flow`] or a [`Map`].

use super::ExprError;
use super::ast::Node;
use super::backend::{Backend, Code};
use super::parse::{Scope, parse};
use super::program::Program;
use crate::error::RhsError;
use crate::integrate::{Rk4Kernel, Stages};
use crate::scalar::Scalar;
use crate::sparse::{Pattern, Sparsity};
use crate::system::{Flow, Map};
use std::sync::Arc;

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

/// A system compiled from equations: the interpreter's program (parameters folded in)
/// and, where the machine has a code generator, native code (parameters as run-time
/// values, shared by every system of the same equations in the process).
#[derive(Debug, Clone, PartialEq)]
pub struct ExprSystem {
    /// Flow or map.
    pub kind: SystemKind,
    /// Variable names, in state order.
    pub vars: Vec<String>,
    /// Parameters and the values compiled in.
    pub params: Vec<(String, f64)>,
    program: Program,
    /// The equations with parameters symbolic, in state order.
    trees: Arc<Vec<Node>>,
    code: Code,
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
        let values: Vec<f64> = params.iter().map(|(_, v)| *v).collect();
        let bound: Vec<Node> = trees.iter().map(|t| t.bind(&values).fold()).collect();
        let program = Program::compile(&bound).map_err(|(i, error)| SystemError::Expression {
            variable: vars[i].clone(),
            error,
        })?;
        drop(bound);
        let sys = Self {
            kind,
            vars,
            params,
            program,
            trees: Arc::new(trees),
            code: Code::Interpreted(None),
        };
        Ok(sys.with_backend(Backend::default_for_process()))
    }

    /// The interpreter's program.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The same system run by `backend`: compiled (or the reason it cannot be, kept for
    /// [`ExprSystem::note`]) or interpreted.
    pub fn with_backend(mut self, backend: Backend) -> Self {
        let values: Vec<f64> = self.params.iter().map(|(_, v)| *v).collect();
        self.code = Code::new(backend, &self.trees, self.vars.len(), &values);
        self
    }

    /// What evaluates the equations: [`Backend::Compiled`] or [`Backend::Interpreted`].
    pub fn backend(&self) -> Backend {
        self.code.backend()
    }

    /// Why a system asked to be compiled is interpreted (`None` when it is compiled or
    /// was asked to be interpreted).
    pub fn note(&self) -> Option<&str> {
        self.code.note()
    }

    /// Wall time spent compiling this system's equations to native code in this process
    /// (seconds; 0 when interpreted).
    pub fn compile_seconds(&self) -> f64 {
        self.code.seconds()
    }

    /// Whether `other` runs on the same compiled code (the same equations compiled once
    /// in the process, whatever the parameter values).
    pub fn shares_code_with(&self, other: &ExprSystem) -> bool {
        self.code.same_code(&other.code)
    }

    /// Which variables each equation reads, from the expressions: row `i` lists the `j`
    /// with `∂f_i/∂x_j` possibly non-zero.
    pub fn reads(&self) -> Vec<Vec<usize>> {
        fn walk(n: &Node, out: &mut Vec<usize>) {
            match n {
                Node::Var(j) => out.push(*j as usize),
                Node::Neg(a) | Node::Call1(_, a) => walk(a, out),
                Node::Call2(_, a, b) => {
                    walk(a, out);
                    walk(b, out);
                }
                Node::Const(_) | Node::Param(_) | Node::Time => {}
            }
        }
        self.trees
            .iter()
            .map(|t| {
                let mut r = Vec::new();
                walk(t, &mut r);
                r.sort_unstable();
                r.dedup();
                r
            })
            .collect()
    }

    #[inline(always)]
    fn eval<T: Scalar>(&self, t: f64, x: &[T], out: &mut [T]) {
        if !self.code.eval(t, x, out) {
            self.interpret(t, x, out);
        }
    }

    /// The interpreter, out of line: the compiled path stays small enough to inline.
    #[inline(never)]
    fn interpret<T: Scalar>(&self, t: f64, x: &[T], out: &mut [T]) {
        self.program.eval(t, x, out);
    }
}

impl Flow for ExprSystem {
    fn dim(&self) -> usize {
        self.vars.len()
    }
    #[inline(always)]
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        self.eval(t, x, dx);
        Ok(())
    }
    /// The pattern the equations read (the tangents take it where it is sparse).
    fn sparsity(&self) -> Option<Sparsity> {
        Pattern::from_rows(&self.reads())
            .ok()
            .map(Sparsity::natural)
    }
    /// The compiled kernel, for a compiled system.
    fn rk4_kernel(&self, stages: Stages) -> Option<Rk4Kernel<'_>> {
        self.code.rk4_kernel(stages)
    }
}

impl Map for ExprSystem {
    fn dim(&self) -> usize {
        self.vars.len()
    }
    #[inline(always)]
    fn next<T: Scalar>(&self, n: u64, x: &[T], next: &mut [T]) {
        self.eval(n as f64, x, next)
    }
}
