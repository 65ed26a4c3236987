//! The expression graph the code generator lowers: the equations' trees with common
//! sub-expressions shared (hash-consing), parameter-only sub-trees turned into run-time
//! constants ("slots", computed in Rust with the interpreter's own folding), and every
//! node after the nodes it reads.

use crate::expr::ast::{Fn1, Fn2, Node};
use std::collections::HashMap;

/// Index of a node in [`Graph::nodes`].
pub(crate) type Id = u32;

/// One operation. Constants are stored by their bits so that nodes hash.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum G {
    /// A literal.
    Const(u64),
    /// A parameter-only sub-tree's value, read from the run-time constant table.
    Slot(u32),
    /// A state variable.
    Var(u32),
    /// The time (a flow) or the iteration (a map).
    Time,
    Neg(Id),
    Call1(Fn1, Id),
    Call2(Fn2, Id, Id),
    /// `a^n` with a constant whole exponent (`|n| ≤ 1024`), as the interpreter's `PowI`.
    PowI(Id, i32),
    /// `a^p` with any other constant exponent (its bits), as the interpreter's `PowF`.
    PowF(Id, u64),
}

/// The equations of a system as one graph.
#[derive(Debug, Clone)]
pub(crate) struct Graph {
    /// The nodes, each after those it reads.
    pub nodes: Vec<G>,
    /// The node of each equation, in state order.
    pub outputs: Vec<Id>,
    /// Number of state variables.
    pub vars: usize,
    /// The parameter-only sub-trees behind the slots, in slot order.
    pub slots: Vec<Node>,
}

/// What a sub-tree is while the graph is built.
enum Built {
    /// No state and no time in it: a literal or a parameter-only sub-tree.
    Constant,
    /// A node of the graph.
    Node(Id),
}

struct Builder<'a> {
    nodes: Vec<G>,
    index: HashMap<G, Id>,
    slots: Vec<Node>,
    slot_index: HashMap<String, u32>,
    params: &'a [f64],
}

impl Builder<'_> {
    fn add(&mut self, g: G) -> Id {
        if let Some(&id) = self.index.get(&g) {
            return id;
        }
        let id = self.nodes.len() as Id;
        self.nodes.push(g);
        self.index.insert(g, id);
        id
    }

    /// A constant sub-tree as a node: a literal, or a slot for a parameter-only tree.
    fn constant(&mut self, n: &Node) -> Id {
        if let Node::Const(c) = n {
            return self.add(G::Const(c.to_bits()));
        }
        let key = format!("{n:?}");
        let slot = match self.slot_index.get(&key) {
            Some(&s) => s,
            None => {
                let s = self.slots.len() as u32;
                self.slots.push(n.clone());
                self.slot_index.insert(key, s);
                s
            }
        };
        self.add(G::Slot(slot))
    }

    fn node_of(&mut self, n: &Node, b: Built) -> Id {
        match b {
            Built::Node(id) => id,
            Built::Constant => self.constant(n),
        }
    }

    fn walk(&mut self, n: &Node) -> Built {
        match n {
            Node::Const(_) | Node::Param(_) => Built::Constant,
            Node::Var(i) => Built::Node(self.add(G::Var(*i))),
            Node::Time => Built::Node(self.add(G::Time)),
            Node::Neg(a) => match self.walk(a) {
                Built::Constant => Built::Constant,
                Built::Node(a) => Built::Node(self.add(G::Neg(a))),
            },
            Node::Call1(f, a) => match self.walk(a) {
                Built::Constant => Built::Constant,
                Built::Node(a) => Built::Node(self.add(G::Call1(*f, a))),
            },
            Node::Call2(f, a, b) => {
                let (ba, bb) = (self.walk(a), self.walk(b));
                match (ba, bb) {
                    (Built::Constant, Built::Constant) => Built::Constant,
                    (Built::Node(ia), Built::Constant) if *f == Fn2::Pow => {
                        // The interpreter folds the exponent, parameters bound, and takes
                        // an integer or a real power of it: so does the code (the
                        // exponent's value is compiled in).
                        let Node::Const(c) = b.bind(self.params).fold() else {
                            unreachable!("a parameter-only tree folds to a constant")
                        };
                        Built::Node(if c.fract() == 0.0 && c.abs() <= 1024.0 {
                            self.add(G::PowI(ia, c as i32))
                        } else {
                            self.add(G::PowF(ia, c.to_bits()))
                        })
                    }
                    (ba, bb) => {
                        let ia = self.node_of(a, ba);
                        let ib = self.node_of(b, bb);
                        Built::Node(self.add(G::Call2(*f, ia, ib)))
                    }
                }
            }
        }
    }
}

impl Graph {
    /// The graph of `trees` (parameters symbolic) over `vars` variables; `params` are the
    /// values, needed only for exponents, which are compiled in.
    pub(crate) fn build(trees: &[Node], vars: usize, params: &[f64]) -> Self {
        let mut b = Builder {
            nodes: Vec::new(),
            index: HashMap::new(),
            slots: Vec::new(),
            slot_index: HashMap::new(),
            params,
        };
        let outputs = trees
            .iter()
            .map(|t| {
                let built = b.walk(t);
                b.node_of(t, built)
            })
            .collect();
        Self {
            nodes: b.nodes,
            outputs,
            vars,
            slots: b.slots,
        }
    }

    /// The slots' values for parameter values `params`, folded as the interpreter folds.
    pub(crate) fn slot_values(&self, params: &[f64]) -> Vec<f64> {
        self.slots
            .iter()
            .map(|s| match s.bind(params).fold() {
                Node::Const(c) => c,
                _ => unreachable!("a parameter-only tree folds to a constant"),
            })
            .collect()
    }

    /// What the generated code depends on: the nodes, the outputs and the number of
    /// variables and slots (not the slots' values, which are run-time arguments).
    pub(crate) fn key(&self) -> String {
        format!(
            "{} {} {:?} {:?}",
            self.vars,
            self.slots.len(),
            self.outputs,
            self.nodes
        )
    }
}
