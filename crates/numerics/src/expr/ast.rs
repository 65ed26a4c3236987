//! The syntax tree of one expression, with constant folding.

/// Built-in functions of one argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Fn1 {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Sqrt,
    Cbrt,
    Abs,
}

/// Built-in functions and operators of two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Fn2 {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
}

impl Fn1 {
    pub(crate) fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "sin" => Fn1::Sin,
            "cos" => Fn1::Cos,
            "tan" => Fn1::Tan,
            "asin" => Fn1::Asin,
            "acos" => Fn1::Acos,
            "atan" => Fn1::Atan,
            "sinh" => Fn1::Sinh,
            "cosh" => Fn1::Cosh,
            "tanh" => Fn1::Tanh,
            "exp" => Fn1::Exp,
            "ln" | "log" => Fn1::Ln,
            "log10" => Fn1::Log10,
            "sqrt" => Fn1::Sqrt,
            "cbrt" => Fn1::Cbrt,
            "abs" => Fn1::Abs,
            _ => return None,
        })
    }

    pub(crate) fn apply(self, x: f64) -> f64 {
        match self {
            Fn1::Sin => x.sin(),
            Fn1::Cos => x.cos(),
            Fn1::Tan => x.tan(),
            Fn1::Asin => x.asin(),
            Fn1::Acos => x.acos(),
            Fn1::Atan => x.atan(),
            Fn1::Sinh => x.sinh(),
            Fn1::Cosh => x.cosh(),
            Fn1::Tanh => x.tanh(),
            Fn1::Exp => x.exp(),
            Fn1::Ln => x.ln(),
            Fn1::Log10 => x.log10(),
            Fn1::Sqrt => x.sqrt(),
            Fn1::Cbrt => x.cbrt(),
            Fn1::Abs => x.abs(),
        }
    }
}

impl Fn2 {
    pub(crate) fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "atan2" => Fn2::Atan2,
            "min" => Fn2::Min,
            "max" => Fn2::Max,
            "pow" => Fn2::Pow,
            _ => return None,
        })
    }

    pub(crate) fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Fn2::Add => a + b,
            Fn2::Sub => a - b,
            Fn2::Mul => a * b,
            Fn2::Div => a / b,
            Fn2::Pow => a.powf(b),
            Fn2::Atan2 => a.atan2(b),
            Fn2::Min => a.min(b),
            Fn2::Max => a.max(b),
        }
    }
}

/// A resolved expression tree.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Node {
    Const(f64),
    Var(u32),
    /// A parameter, by its index in the system's list: bound to its value
    /// ([`Node::bind`]) for the interpreter, read at run time by compiled code.
    Param(u32),
    Time,
    Neg(Box<Node>),
    Call1(Fn1, Box<Node>),
    Call2(Fn2, Box<Node>, Box<Node>),
}

impl Node {
    /// The tree with every parameter replaced by its value in `values`.
    pub(crate) fn bind(&self, values: &[f64]) -> Node {
        match self {
            Node::Param(i) => Node::Const(values[*i as usize]),
            Node::Neg(a) => Node::Neg(Box::new(a.bind(values))),
            Node::Call1(f, a) => Node::Call1(*f, Box::new(a.bind(values))),
            Node::Call2(f, a, b) => {
                Node::Call2(*f, Box::new(a.bind(values)), Box::new(b.bind(values)))
            }
            leaf => leaf.clone(),
        }
    }

    /// Folds constant sub-trees (a parameter is not a constant here: bind it first to
    /// fold it).
    pub(crate) fn fold(self) -> Node {
        match self {
            Node::Neg(a) => match a.fold() {
                Node::Const(c) => Node::Const(-c),
                a => Node::Neg(Box::new(a)),
            },
            Node::Call1(f, a) => match a.fold() {
                Node::Const(c) => Node::Const(f.apply(c)),
                a => Node::Call1(f, Box::new(a)),
            },
            Node::Call2(f, a, b) => match (a.fold(), b.fold()) {
                (Node::Const(x), Node::Const(y)) => Node::Const(f.apply(x, y)),
                (a, b) => Node::Call2(f, Box::new(a), Box::new(b)),
            },
            leaf => leaf,
        }
    }
}
