//! RK4 step kernels: a run of classical Runge–Kutta steps of a state and its full frame of
//! `N` tangent vectors compiled as one function, the equations inlined into the loop and
//! the point carried in registers from step to step. It is the fixed-size path's loop
//! (`integrate::fixed`) operation for operation, over the lane function's arithmetic, so
//! its results are that loop's on compiled equations to the last bit. The derivative
//! lanes (the frame's rows) are carried in pairs (`F64X2`): each lane's arithmetic is the
//! same, two at a time.
//!
//! The function takes `(t0, h, h/2, h/6, bound: f64, from, to: i64, x, q: *mut f64,
//! k: *const f64, traces: *mut f64) -> i64`: steps `from..to` of step `h` from `t0`, on the
//! state `x` (`N` doubles) and the frame by rows `q` (`N × N`, row `i` the derivative part
//! of state `i`), with the slots `k`. With [`Stages::StepPoints`] it writes the trace of the
//! Jacobian at step `s`'s first stage to `traces[s − from]`. It returns `to`, or the first
//! step after which a component of the state is not within `bound` (NaN included), with the
//! point as that step left it.

use super::emit::{Dual, Emit, Jit};
use super::graph::Graph;
use crate::integrate::Stages;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::immediates::Offset32;
use cranelift_codegen::ir::{InstBuilder, MemFlagsData, Value, types};
use cranelift_frontend::Variable;

/// The largest graph compiled into a kernel (it is inlined four times per step).
pub(super) const MAX_KERNEL_NODES: usize = 25_000;

/// Compiles `g`'s RK4 kernel with stages `stages`; returns its entry point.
pub(super) fn compile(jit: &mut Jit, g: &Graph, stages: Stages) -> Result<*const u8, String> {
    if g.nodes.len() > MAX_KERNEL_NODES {
        return Err(format!(
            "{} operations, more than the {MAX_KERNEL_NODES} a step kernel inlines",
            g.nodes.len()
        ));
    }
    let sig = jit.signature_of(5, 6, true);
    jit.define(sig, |e, p| Kernel::new(e, g, p).emit(stages))
}

/// The emitter of one kernel.
struct Kernel<'a, 'g> {
    e: Emit<'a>,
    g: &'g Graph,
    n: usize,
    /// `t0, h, h/2, h/6, bound`.
    f: [Value; 5],
    /// `from, to, x, q, k, traces`.
    a: [Value; 6],
    /// The state's variables, then the frame's: row by row, a pair of lanes each.
    xs: Vec<Variable>,
    qs: Vec<Vec<Variable>>,
}

/// A point of the augmented system as values: the state, and the frame by rows (lane
/// pairs).
#[derive(Clone)]
struct Point {
    x: Vec<Value>,
    q: Vec<Vec<Value>>,
}

impl<'a, 'g> Kernel<'a, 'g> {
    fn new(e: Emit<'a>, g: &'g Graph, p: &[Value]) -> Self {
        Self {
            e,
            g,
            n: g.vars,
            f: [p[0], p[1], p[2], p[3], p[4]],
            a: [p[5], p[6], p[7], p[8], p[9], p[10]],
            xs: Vec::new(),
            qs: Vec::new(),
        }
    }

    fn emit(mut self, stages: Stages) -> cranelift_frontend::FunctionBuilder<'a> {
        let n = self.n;
        let [from, to, xp, qp, kp, tp] = self.a;
        self.e.k = kp;
        self.e.wide = true;
        let pairs = self.e.count(n);
        let slots = (0..self.g.slots.len())
            .map(|s| self.e.load(kp, s))
            .collect();
        self.e.slots = Some(slots);
        self.xs = (0..n).map(|_| self.e.b.declare_var(types::F64)).collect();
        self.qs = (0..n)
            .map(|_| {
                (0..pairs)
                    .map(|_| self.e.b.declare_var(types::F64X2))
                    .collect()
            })
            .collect();
        let iv = self.e.b.declare_var(types::I64);
        for i in 0..n {
            let v = self.e.load(xp, i);
            self.e.b.def_var(self.xs[i], v);
        }
        for i in 0..n {
            for k in 0..pairs {
                let v = self.load_pair(qp, i * n + 2 * k, 2 * k + 1 < n);
                self.e.b.def_var(self.qs[i][k], v);
            }
        }
        self.e.b.def_var(iv, from);
        let [header, body, next, fail, done] = [(); 5].map(|_| self.e.b.create_block());
        self.e.b.ins().jump(header, &[]);

        self.e.b.switch_to_block(header);
        let i = self.e.b.use_var(iv);
        let finished = self.e.b.ins().icmp(IntCC::SignedGreaterThanOrEqual, i, to);
        self.e.b.ins().brif(finished, done, &[], body, &[]);

        self.e.b.switch_to_block(body);
        let p = self.point();
        let stepped = self.step(stages, i, &p, from, tp);
        self.set(&stepped);
        let ok = self.within(&stepped.x);
        self.e.b.ins().brif(ok, next, &[], fail, &[]);

        self.e.b.switch_to_block(next);
        let i1 = self.e.b.ins().iadd_imm_s(i, 1);
        self.e.b.def_var(iv, i1);
        self.e.b.ins().jump(header, &[]);

        for (block, ret) in [(fail, i), (done, to)] {
            self.e.b.switch_to_block(block);
            let p = self.point();
            for (j, &v) in p.x.iter().enumerate() {
                self.store(xp, j, v);
            }
            for (i, row) in p.q.iter().enumerate() {
                for (k, &v) in row.iter().enumerate() {
                    self.store_pair(qp, i * n + 2 * k, v, 2 * k + 1 < n);
                }
            }
            self.e.b.ins().return_(&[ret]);
        }
        self.e.b
    }

    /// The point held in the variables.
    fn point(&mut self) -> Point {
        let x = self.xs.iter().map(|&v| self.e.b.use_var(v)).collect();
        let q = self
            .qs
            .iter()
            .map(|row| row.iter().map(|&v| self.e.b.use_var(v)).collect())
            .collect();
        Point { x, q }
    }

    /// Sets the variables to `p`.
    fn set(&mut self, p: &Point) {
        for (&var, &v) in self.xs.iter().zip(&p.x) {
            self.e.b.def_var(var, v);
        }
        for (row, vals) in self.qs.iter().zip(&p.q) {
            for (&var, &v) in row.iter().zip(vals) {
                self.e.b.def_var(var, v);
            }
        }
    }

    /// Doubles `index` and `index + 1` of `base` as a pair (`both`), or double `index`
    /// with a zero beside it (the last of an odd row: its neighbour is another row's).
    fn load_pair(&mut self, base: Value, index: usize, both: bool) -> Value {
        if both {
            let flags = MemFlagsData::new().with_notrap();
            let off = Offset32::new((8 * index) as i32);
            return self.e.b.ins().load(types::F64X2, flags, base, off);
        }
        let v = self.e.load(base, index);
        self.e.b.ins().scalar_to_vector(types::F64X2, v)
    }

    /// The inverse of [`Self::load_pair`].
    fn store_pair(&mut self, base: Value, index: usize, v: Value, both: bool) {
        let v = if both {
            v
        } else {
            self.e.b.ins().extractlane(v, 0)
        };
        let flags = MemFlagsData::new().with_notrap();
        self.e.b.ins().store(flags, v, base, (8 * index) as i32);
    }

    /// Lane `j` of a row of lane pairs, as a scalar.
    fn lane(&mut self, row: &[Value], j: usize) -> Value {
        self.e.b.ins().extractlane(row[j / 2], (j % 2) as u8)
    }

    fn store(&mut self, base: Value, index: usize, v: Value) {
        self.e
            .b
            .ins()
            .store(MemFlagsData::trusted(), v, base, (8 * index) as i32);
    }

    /// Whether every `|x_i| ≤ bound` (false for NaN), as `check_state`'s test.
    fn within(&mut self, x: &[Value]) -> Value {
        let bound = self.f[4];
        let mut ok: Option<Value> = None;
        for &v in x {
            let a = self.e.b.ins().fabs(v);
            let c = self.e.b.ins().fcmp(FloatCC::LessThanOrEqual, a, bound);
            ok = Some(match ok {
                None => c,
                Some(o) => self.e.b.ins().band(o, c),
            });
        }
        ok.unwrap_or_else(|| self.e.b.ins().iconst(types::I8, 1))
    }

    /// One RK4 step from `p` at step index `i`, as `FixedTangent::rk4_loop`.
    fn step(&mut self, stages: Stages, i: Value, p: &Point, from: Value, tp: Value) -> Point {
        let [t0, h, hh, h6, _] = self.f;
        let fi = self.e.b.ins().fcvt_from_uint(types::F64, i);
        let ih = self.e.mul(fi, h);
        let ti = self.e.add(t0, ih);
        let mut k1 = match stages {
            Stages::StepPoints => {
                let (k, trace) = self.jacobian_field(ti, p);
                let off = self.e.b.ins().isub(i, from);
                let bytes = self.e.b.ins().imul_imm_s(off, 8);
                let at = self.e.b.ins().iadd(tp, bytes);
                self.store(at, 0, trace);
                k
            }
            Stages::Directional => self.field(ti, p),
        };
        let th = self.e.add(ti, hh);
        let ys = self.combine(p, &k1, hh);
        let k2 = self.field(th, &ys);
        let ys = self.combine(p, &k2, hh);
        let two = self.e.c(2.0);
        k1 = self.combine(&k1, &k2, two);
        let k3 = self.field(th, &ys);
        let ys = self.combine(p, &k3, h);
        k1 = self.combine(&k1, &k3, two);
        let tf = self.e.add(ti, h);
        let k4 = self.field(tf, &ys);
        k1 = self.sum(&k1, &k4);
        self.combine(p, &k1, h6)
    }

    /// `a + c·b`, component by component (`c` a scalar, for the pairs in both lanes).
    fn combine(&mut self, a: &Point, b: &Point, c: Value) -> Point {
        let cc = self.e.splat(c);
        self.zip(a, b, |e, u, v, pair| {
            let cv = e.mul(if pair { cc } else { c }, v);
            e.add(u, cv)
        })
    }

    /// `a + b`, component by component.
    fn sum(&mut self, a: &Point, b: &Point) -> Point {
        self.zip(a, b, |e, u, v, _| e.add(u, v))
    }

    /// `g(u, v, pair)` over the components `u` of `a` and `v` of `b`; `pair` for the
    /// frame's lane pairs.
    fn zip(
        &mut self,
        a: &Point,
        b: &Point,
        mut g: impl FnMut(&mut Emit<'a>, Value, Value, bool) -> Value,
    ) -> Point {
        let x = a.x.iter().zip(&b.x);
        let x = x.map(|(&u, &v)| g(&mut self.e, u, v, false)).collect();
        let q =
            a.q.iter()
                .zip(&b.q)
                .map(|(ra, rb)| {
                    ra.iter()
                        .zip(rb)
                        .map(|(&u, &v)| g(&mut self.e, u, v, true))
                        .collect()
                })
                .collect();
        Point { x, q }
    }

    /// The outputs at `(t, x)` seeded with `seeds[i]` (lane pairs) for state `i`: each
    /// the value, then its lane pairs (zeros where it has none).
    fn pass(&mut self, t: Value, x: &[Value], seeds: &[Vec<Value>]) -> Vec<(Value, Vec<Value>)> {
        let n = self.n;
        let pairs = self.e.count(n);
        let vars: Vec<Dual> = x
            .iter()
            .zip(seeds)
            .map(|(&v, s)| Dual {
                v,
                d: Some(s.clone()),
            })
            .collect();
        self.e.t = t;
        let out = self.e.duals(self.g, n, &vars);
        let zero = self.e.lzero();
        out.into_iter()
            .map(|o| (o.v, o.d.unwrap_or_else(|| vec![zero; pairs])))
            .collect()
    }

    /// The field with the frame's rows as seeds: `J·Q` directly.
    fn field(&mut self, t: Value, p: &Point) -> Point {
        let (x, q) = self.pass(t, &p.x, &p.q).into_iter().unzip();
        Point { x, q }
    }

    /// The field with unit seeds: the Jacobian, multiplied into the frame row by row, and
    /// its trace (sums from `+0` in index order, as `FixedTangent::field`).
    fn jacobian_field(&mut self, t: Value, p: &Point) -> (Point, Value) {
        let n = self.n;
        let pairs = self.e.count(n);
        let (zero, one) = (self.e.c(0.0), self.e.c(1.0));
        let zeros = self.e.lzero();
        // Unit seeds: state i's lane i is 1, its other lanes 0.
        let units: Vec<Vec<Value>> = (0..n)
            .map(|i| {
                (0..pairs)
                    .map(|k| match i.checked_sub(2 * k) {
                        Some(j @ (0 | 1)) => self.e.b.ins().insertlane(zeros, one, j as u8),
                        _ => zeros,
                    })
                    .collect()
            })
            .collect();
        let out = self.pass(t, &p.x, &units);
        let mut trace = zero;
        for (i, (_, d)) in out.iter().enumerate() {
            let jii = self.lane(d, i);
            trace = self.e.add(trace, jii);
        }
        // Row i of J·Q: Σ_l J_il (row l of Q), from +0 in the order of l.
        let mut q = Vec::with_capacity(n);
        for (_, d) in &out {
            let mut row = vec![zeros; pairs];
            for (l, ql) in p.q.iter().enumerate() {
                let a = self.lane(d, l);
                for (acc, &v) in row.iter_mut().zip(ql) {
                    let m = self.e.lmul(v, a);
                    *acc = self.e.add(*acc, m);
                }
            }
            q.push(row);
        }
        let x = out.iter().map(|(v, _)| *v).collect();
        (Point { x, q }, trace)
    }
}
