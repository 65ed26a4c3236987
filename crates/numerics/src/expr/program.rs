//! The compiled form: a flat stack program with leaf operands fused into the operators,
//! evaluated without allocation, generic over the scalar type.

use super::ast::{Fn1, Fn2, Node};
use super::{ExprError, ExprErrorKind};
use crate::scalar::Scalar;

/// Deepest evaluation stack a program may need.
pub const MAX_STACK: usize = 32;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Leaf {
    Const(f64),
    Var(u32),
    Time,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Push(Leaf),
    Neg,
    Call1(Fn1),
    /// Pops `b`, `a`; pushes `f(a, b)`.
    Bin(Fn2),
    /// `top = f(top, leaf)`.
    BinLeaf(Fn2, Leaf),
    /// `top = f(leaf, top)`.
    LeafBin(Fn2, Leaf),
    PowI(i32),
    PowF(f64),
    /// Pops into output `i`.
    Store(u32),
}

/// A compiled set of expressions, one per output.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    ops: Vec<Op>,
    outputs: usize,
    depth: usize,
}

fn leaf_of(n: &Node) -> Option<Leaf> {
    match *n {
        Node::Const(c) => Some(Leaf::Const(c)),
        Node::Var(i) => Some(Leaf::Var(i)),
        Node::Time => Some(Leaf::Time),
        Node::Param(_) => unreachable!("parameters are bound before a program is compiled"),
        _ => None,
    }
}

struct Emitter {
    ops: Vec<Op>,
    depth: usize,
    max: usize,
}

impl Emitter {
    fn push(&mut self, op: Op, delta: isize) {
        self.ops.push(op);
        self.depth = (self.depth as isize + delta) as usize;
        self.max = self.max.max(self.depth);
    }

    fn node(&mut self, n: &Node) {
        match n {
            Node::Const(_) | Node::Var(_) | Node::Time | Node::Param(_) => {
                self.push(Op::Push(leaf_of(n).unwrap()), 1)
            }
            Node::Neg(a) => {
                self.node(a);
                self.push(Op::Neg, 0);
            }
            Node::Call1(f, a) => {
                self.node(a);
                self.push(Op::Call1(*f), 0);
            }
            Node::Call2(Fn2::Pow, a, b) if matches!(**b, Node::Const(_)) => {
                let Node::Const(c) = **b else { unreachable!() };
                self.node(a);
                if c.fract() == 0.0 && c.abs() <= 1024.0 {
                    self.push(Op::PowI(c as i32), 0);
                } else {
                    self.push(Op::PowF(c), 0);
                }
            }
            Node::Call2(f, a, b) => match (leaf_of(a), leaf_of(b)) {
                (_, Some(lb)) => {
                    self.node(a);
                    self.push(Op::BinLeaf(*f, lb), 0);
                }
                (Some(la), None) => {
                    self.node(b);
                    self.push(Op::LeafBin(*f, la), 0);
                }
                (None, None) => {
                    self.node(a);
                    self.node(b);
                    self.push(Op::Bin(*f), -1);
                }
            },
        }
    }
}

#[inline(always)]
fn leaf<T: Scalar>(l: Leaf, t: f64, x: &[T]) -> T {
    match l {
        Leaf::Const(c) => T::from(c),
        Leaf::Var(i) => x[i as usize],
        Leaf::Time => T::from(t),
    }
}

#[inline(always)]
fn bin<T: Scalar>(f: Fn2, a: T, b: T) -> T {
    match f {
        Fn2::Add => a + b,
        Fn2::Sub => a - b,
        Fn2::Mul => a * b,
        Fn2::Div => a / b,
        Fn2::Pow => a.powd(b),
        Fn2::Atan2 => a.atan2(b),
        Fn2::Min => {
            if a.re() <= b.re() {
                a
            } else {
                b
            }
        }
        Fn2::Max => {
            if a.re() >= b.re() {
                a
            } else {
                b
            }
        }
    }
}

#[inline(always)]
fn call1<T: Scalar>(f: Fn1, a: T) -> T {
    match f {
        Fn1::Sin => a.sin(),
        Fn1::Cos => a.cos(),
        Fn1::Tan => a.tan(),
        Fn1::Asin => a.asin(),
        Fn1::Acos => a.acos(),
        Fn1::Atan => a.atan(),
        Fn1::Sinh => a.sinh(),
        Fn1::Cosh => a.cosh(),
        Fn1::Tanh => a.tanh(),
        Fn1::Exp => a.exp(),
        Fn1::Ln => a.ln(),
        Fn1::Log10 => a.log10(),
        Fn1::Sqrt => a.sqrt(),
        Fn1::Cbrt => a.cbrt(),
        Fn1::Abs => a.abs(),
    }
}

impl Program {
    /// Compiles resolved trees, output `i` from tree `i`.
    pub(crate) fn compile(trees: &[Node]) -> Result<Self, (usize, ExprError)> {
        let mut e = Emitter {
            ops: Vec::new(),
            depth: 0,
            max: 0,
        };
        // The stack the whole program needs: the deepest of its trees (not the last's).
        let mut deepest = 0;
        for (i, t) in trees.iter().enumerate() {
            e.max = 0;
            e.node(t);
            deepest = deepest.max(e.max);
            if e.max > MAX_STACK {
                return Err((
                    i,
                    ExprError {
                        column: 1,
                        kind: ExprErrorKind::TooDeep(e.max),
                    },
                ));
            }
            e.push(Op::Store(i as u32), -1);
        }
        Ok(Self {
            ops: e.ops,
            outputs: trees.len(),
            depth: deepest,
        })
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the program has no instructions.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates every output at time (or iteration) `t` and state `x` into `out`.
    #[inline]
    pub fn eval<T: Scalar>(&self, t: f64, x: &[T], out: &mut [T]) {
        // A stack sized to the program: initialising a large one costs more than a small
        // expression.
        if self.depth <= 8 {
            self.run::<T, 8>(t, x, out)
        } else {
            self.run::<T, MAX_STACK>(t, x, out)
        }
    }

    #[inline]
    fn run<T: Scalar, const S: usize>(&self, t: f64, x: &[T], out: &mut [T]) {
        let zero = T::from(0.0);
        let mut stack = [zero; S];
        let mut sp = 0usize; // number of values on the stack
        for op in &self.ops {
            match *op {
                Op::Push(l) => {
                    stack[sp] = leaf(l, t, x);
                    sp += 1;
                }
                Op::Neg => stack[sp - 1] = -stack[sp - 1],
                Op::Call1(f) => stack[sp - 1] = call1(f, stack[sp - 1]),
                Op::Bin(f) => {
                    sp -= 1;
                    stack[sp - 1] = bin(f, stack[sp - 1], stack[sp]);
                }
                Op::BinLeaf(f, l) => stack[sp - 1] = bin(f, stack[sp - 1], leaf(l, t, x)),
                Op::LeafBin(f, l) => stack[sp - 1] = bin(f, leaf(l, t, x), stack[sp - 1]),
                Op::PowI(n) => stack[sp - 1] = stack[sp - 1].powi(n),
                Op::PowF(p) => stack[sp - 1] = stack[sp - 1].powf(p),
                Op::Store(i) => {
                    sp -= 1;
                    out[i as usize] = stack[sp];
                }
            }
        }
    }
}
