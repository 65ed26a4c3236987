//! User-written equations: a small expression language compiled once into a compact
//! stack program, evaluated generic over [`Scalar`](crate::Scalar) so that Jacobians come
//! from the same automatic differentiation as for systems written in Rust.
//!
//! Syntax: numbers (`2`, `.5`, `1e-3`), names (variables, parameters, `t`, `pi`),
//! `+ - * /`, `^` or `**` (right-associative, binds tighter than unary minus: `-x^2` is
//! `-(x^2)`), parentheses, and the functions `sin cos tan asin acos atan sinh cosh tanh
//! exp ln log log10 sqrt cbrt abs` (one argument) and `atan2 min max pow` (two).

mod ast;
mod backend;
#[cfg(feature = "jit")]
mod jit;
pub mod parse;
mod program;
mod system;

pub use backend::{Backend, set_default_backend};
#[cfg(feature = "jit")]
pub use jit::MAX_NODES;
pub use program::Program;
pub use system::{ExprSystem, SystemError, SystemKind};

/// What went wrong in one expression, with the 1-based column (in characters).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("column {column}: {kind}")]
pub struct ExprError {
    /// 1-based column of the offending token.
    pub column: usize,
    /// What is wrong there.
    pub kind: ExprErrorKind,
}

/// The kinds of expression error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExprErrorKind {
    /// A character that starts no token.
    #[error("unexpected character `{0}`")]
    UnexpectedChar(char),
    /// A malformed number.
    #[error("malformed number `{0}`")]
    BadNumber(String),
    /// The expression ended where more was expected.
    #[error("unexpected end of expression, expected {0}")]
    UnexpectedEnd(&'static str),
    /// A token where another was expected.
    #[error("expected {expected}, found `{found}`")]
    Expected {
        /// What the grammar wanted.
        expected: &'static str,
        /// What was there.
        found: String,
    },
    /// A name that is no variable, parameter or constant.
    #[error("unknown name `{name}`{hint}")]
    UnknownName {
        /// The name.
        name: String,
        /// A suggestion and the list of known names.
        hint: String,
    },
    /// A call of a function that does not exist.
    #[error(
        "unknown function `{0}` (known: sin cos tan asin acos atan sinh cosh tanh exp ln log log10 sqrt cbrt abs atan2 min max pow)"
    )]
    UnknownFunction(String),
    /// A function called with the wrong number of arguments.
    #[error("`{name}` takes {expected} argument(s), got {got}")]
    Arity {
        /// Function name.
        name: String,
        /// Arguments it takes.
        expected: usize,
        /// Arguments given.
        got: usize,
    },
    /// A function name used as a value.
    #[error("`{0}` is a function: call it as {0}(...)")]
    FunctionAsValue(String),
    /// The expression nests deeper than the parser follows.
    #[error(
        "expression too deep: its {what} exceeds {max} (a chain of + or * counts one level a term); split it into shorter expressions"
    )]
    TooNested {
        /// Which limit (`nesting` or `tree depth`).
        what: &'static str,
        /// The limit.
        max: usize,
    },
    /// The expression is longer than accepted.
    #[error("expression of {length} characters is longer than the {max} accepted")]
    TooLong {
        /// Its length (characters).
        length: usize,
        /// The limit.
        max: usize,
    },
    /// The expression nests deeper than the evaluator's stack.
    #[error("expression nests too deeply (stack depth {0} > {max}); split it", max = program::MAX_STACK)]
    TooDeep(usize),
}
