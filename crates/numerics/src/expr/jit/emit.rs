//! Lowering a [`Graph`] to Cranelift IR: one function for the values (`f64`) and one per
//! number of derivative lanes (`Jet<L>`), each the interpreter's arithmetic operation by
//! operation, so that compiled and interpreted results agree to the last bit wherever the
//! values are finite. Library functions (`sin`, `exp`, `pow`, …) are called, through the
//! same Rust functions the interpreter calls.
//!
//! Both functions take `(t: f64, x: *const f64, out: *mut f64, k: *const f64)`: the time,
//! the state (values, or `Jet<L>`s laid out as `L + 1` doubles), the output in the same
//! layout and the slots' values.

use super::graph::{G, Graph, Id};
use crate::expr::ast::{Fn1, Fn2};
use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    AbiParam, FuncRef, InstBuilder, MemFlagsData, Signature, UserFuncName, Value, types,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{FuncId, Linkage, Module, default_libcall_names};
use std::collections::HashMap;

extern "C" fn tl_sin(x: f64) -> f64 {
    x.sin()
}
extern "C" fn tl_cos(x: f64) -> f64 {
    x.cos()
}
extern "C" fn tl_tan(x: f64) -> f64 {
    x.tan()
}
extern "C" fn tl_asin(x: f64) -> f64 {
    x.asin()
}
extern "C" fn tl_acos(x: f64) -> f64 {
    x.acos()
}
extern "C" fn tl_atan(x: f64) -> f64 {
    x.atan()
}
extern "C" fn tl_sinh(x: f64) -> f64 {
    x.sinh()
}
extern "C" fn tl_cosh(x: f64) -> f64 {
    x.cosh()
}
extern "C" fn tl_tanh(x: f64) -> f64 {
    x.tanh()
}
extern "C" fn tl_exp(x: f64) -> f64 {
    x.exp()
}
extern "C" fn tl_ln(x: f64) -> f64 {
    x.ln()
}
extern "C" fn tl_log10(x: f64) -> f64 {
    x.log10()
}
extern "C" fn tl_cbrt(x: f64) -> f64 {
    x.cbrt()
}
extern "C" fn tl_powf(a: f64, b: f64) -> f64 {
    a.powf(b)
}
extern "C" fn tl_atan2(a: f64, b: f64) -> f64 {
    a.atan2(b)
}

/// The library functions the code calls: name, arguments, address.
fn library() -> [(&'static str, usize, *const u8); 15] {
    [
        ("tl_sin", 1, tl_sin as *const u8),
        ("tl_cos", 1, tl_cos as *const u8),
        ("tl_tan", 1, tl_tan as *const u8),
        ("tl_asin", 1, tl_asin as *const u8),
        ("tl_acos", 1, tl_acos as *const u8),
        ("tl_atan", 1, tl_atan as *const u8),
        ("tl_sinh", 1, tl_sinh as *const u8),
        ("tl_cosh", 1, tl_cosh as *const u8),
        ("tl_tanh", 1, tl_tanh as *const u8),
        ("tl_exp", 1, tl_exp as *const u8),
        ("tl_ln", 1, tl_ln as *const u8),
        ("tl_log10", 1, tl_log10 as *const u8),
        ("tl_cbrt", 1, tl_cbrt as *const u8),
        ("tl_powf", 2, tl_powf as *const u8),
        ("tl_atan2", 2, tl_atan2 as *const u8),
    ]
}

/// The symbol of a one-argument function that is called (not an instruction).
fn symbol1(f: Fn1) -> Option<&'static str> {
    Some(match f {
        Fn1::Sin => "tl_sin",
        Fn1::Cos => "tl_cos",
        Fn1::Tan => "tl_tan",
        Fn1::Asin => "tl_asin",
        Fn1::Acos => "tl_acos",
        Fn1::Atan => "tl_atan",
        Fn1::Sinh => "tl_sinh",
        Fn1::Cosh => "tl_cosh",
        Fn1::Tanh => "tl_tanh",
        Fn1::Exp => "tl_exp",
        Fn1::Ln => "tl_ln",
        Fn1::Log10 => "tl_log10",
        Fn1::Cbrt => "tl_cbrt",
        Fn1::Sqrt | Fn1::Abs => return None,
    })
}

/// A JIT module for the host with the library functions declared.
pub(crate) struct Jit {
    pub module: JITModule,
    imports: HashMap<&'static str, FuncId>,
    ctx: FunctionBuilderContext,
    count: u32,
}

impl Jit {
    /// The module for the host machine, or why there is none; `optimise` runs Cranelift's
    /// mid-end (its e-graph).
    ///
    /// The value and lane functions are optimised (Lorenz-96's run about 9 % faster). The
    /// step kernels are not: the graph arrives with its common sub-expressions shared and
    /// its constants folded, and the e-graph's hoisting of loop invariants out of the step
    /// loop made the kernel's values spill (Lorenz's run 1.3× slower with it).
    pub(crate) fn new(optimise: bool) -> Result<Self, String> {
        use cranelift_codegen::settings::{self, Configurable};
        let mut flags = settings::builder();
        let level = if optimise { "speed" } else { "none" };
        for (k, v) in [("opt_level", level), ("enable_verifier", "false")] {
            flags.set(k, v).map_err(|e| e.to_string())?;
        }
        let isa = cranelift_native::builder()
            .map_err(|e| format!("no code generator for this machine: {e}"))?
            .finish(settings::Flags::new(flags))
            .map_err(|e| e.to_string())?;
        let mut jb = JITBuilder::with_isa(isa, default_libcall_names());
        for (name, _, ptr) in library() {
            jb.symbol(name, ptr);
        }
        let mut module = JITModule::new(jb);
        let mut imports = HashMap::new();
        for (name, arity, _) in library() {
            let mut sig = module.make_signature();
            for _ in 0..arity {
                sig.params.push(AbiParam::new(types::F64));
            }
            sig.returns.push(AbiParam::new(types::F64));
            let id = module
                .declare_function(name, Linkage::Import, &sig)
                .map_err(|e| e.to_string())?;
            imports.insert(name, id);
        }
        Ok(Self {
            module,
            imports,
            ctx: FunctionBuilderContext::new(),
            count: 0,
        })
    }

    fn signature(&self) -> Signature {
        self.signature_of(1, 3, false)
    }

    /// Compiles the graph's values (`lanes = None`) or its values with `L` derivative
    /// lanes, and returns the entry point.
    pub(crate) fn compile(&mut self, g: &Graph, lanes: Option<usize>) -> Result<*const u8, String> {
        let sig = self.signature();
        self.define(sig, |mut e, p| {
            (e.t, e.x, e.out, e.k) = (p[0], p[1], p[2], p[3]);
            match lanes {
                None => e.values(g),
                Some(l) => e.lanes(g, l),
            }
            e.b.ins().return_(&[]);
            e.b
        })
    }

    /// Defines a function of signature `sig` whose body `body` emits from the entry block
    /// (given the function's parameters) and returns the builder, and finalises it.
    pub(super) fn define(
        &mut self,
        sig: Signature,
        body: impl for<'b> FnOnce(Emit<'b>, &[Value]) -> FunctionBuilder<'b>,
    ) -> Result<*const u8, String> {
        self.count += 1;
        let name = format!("f{}", self.count);
        let id = self
            .module
            .declare_function(&name, Linkage::Local, &sig)
            .map_err(|e| e.to_string())?;
        let mut ctx = self.module.make_context();
        ctx.func.signature = sig;
        ctx.func.name = UserFuncName::user(0, id.as_u32());
        {
            let mut b = FunctionBuilder::new(&mut ctx.func, &mut self.ctx);
            let block = b.create_block();
            b.append_block_params_for_function_params(block);
            b.switch_to_block(block);
            let p = b.block_params(block).to_vec();
            let mut refs = HashMap::new();
            for (&name, &fid) in &self.imports {
                refs.insert(name, self.module.declare_func_in_func(fid, b.func));
            }
            let zero = b.ins().iconst(types::I64, 0);
            let e = Emit {
                b,
                refs,
                t: p[0],
                x: zero,
                out: zero,
                k: zero,
                slots: None,
                wide: false,
            };
            let mut b = body(e, &p);
            b.seal_all_blocks();
            b.finalize(self.module.target_config());
        }
        self.module
            .define_function(id, &mut ctx)
            .map_err(|e| format!("{e:?}"))?;
        self.module.clear_context(&mut ctx);
        self.module
            .finalize_definitions()
            .map_err(|e| e.to_string())?;
        Ok(self.module.get_finalized_function(id))
    }

    /// A signature of `floats` doubles then `ints` pointer-sized integers, returning an
    /// `i64` if `ret`.
    pub(super) fn signature_of(&self, floats: usize, ints: usize, ret: bool) -> Signature {
        let ptr = self.module.target_config().pointer_type();
        let mut sig = self.module.make_signature();
        sig.params
            .extend((0..floats).map(|_| AbiParam::new(types::F64)));
        sig.params.extend((0..ints).map(|_| AbiParam::new(ptr)));
        if ret {
            sig.returns.push(AbiParam::new(types::I64));
        }
        sig
    }
}

/// The emitter of one function: its builder and the values the graph's leaves read.
pub(super) struct Emit<'a> {
    pub(super) b: FunctionBuilder<'a>,
    refs: HashMap<&'static str, FuncRef>,
    /// The time.
    pub(super) t: Value,
    /// The state's address (the value and lane functions).
    x: Value,
    /// The output's address (the value and lane functions).
    out: Value,
    /// The slots' address.
    pub(super) k: Value,
    /// The slots' values, loaded once before a loop (the step kernels); `None`: loaded
    /// where a graph reads them.
    pub(super) slots: Option<Vec<Value>>,
    /// Lanes in pairs (`F64X2` values, the last one's second lane padding for an odd
    /// count) rather than one `f64` each.
    pub(super) wide: bool,
}

/// A node in the lane function: its value and its lanes (`None`: all zero), one value a
/// lane or, [`Emit::wide`], one a pair of lanes.
#[derive(Clone)]
pub(super) struct Dual {
    pub(super) v: Value,
    pub(super) d: Option<Vec<Value>>,
}

impl Emit<'_> {
    pub(super) fn c(&mut self, v: f64) -> Value {
        self.b.ins().f64const(v)
    }

    pub(super) fn load(&mut self, base: Value, index: usize) -> Value {
        self.b.ins().load(
            types::F64,
            MemFlagsData::trusted(),
            base,
            (8 * index) as i32,
        )
    }

    /// Writes `values` from double `at` of the output on, two doubles a store: the caller
    /// reads arrays back in pairs (16-byte loads from an array's start), and a wide load
    /// of two narrow stores stalls the processor (the store buffer cannot forward it),
    /// which cost a third of a small system's time.
    fn store_run(&mut self, values: &[Value], at: usize) {
        let out = self.out;
        for (p, pair) in values.chunks(2).enumerate() {
            let v = match *pair {
                [a, b] => {
                    let v = self.b.ins().scalar_to_vector(types::F64X2, a);
                    self.b.ins().insertlane(v, b, 1)
                }
                _ => pair[0],
            };
            self.b
                .ins()
                .store(MemFlagsData::trusted(), v, out, (8 * (at + 2 * p)) as i32);
        }
    }

    fn call(&mut self, name: &'static str, args: &[Value]) -> Value {
        let f = self.refs[name];
        let inst = self.b.ins().call(f, args);
        self.b.inst_results(inst)[0]
    }

    fn fn1(&mut self, f: Fn1, a: Value) -> Value {
        match (f, symbol1(f)) {
            (_, Some(name)) => self.call(name, &[a]),
            (Fn1::Sqrt, None) => self.b.ins().sqrt(a),
            _ => self.b.ins().fabs(a),
        }
    }

    pub(super) fn add(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fadd(a, b)
    }
    pub(super) fn sub(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fsub(a, b)
    }
    pub(super) fn mul(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fmul(a, b)
    }
    fn div(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fdiv(a, b)
    }

    /// `a.min(b)` as the interpreter takes it: `a` where `a ≤ b`, else `b`.
    fn pick(&mut self, f: Fn2, a: Value, b: Value) -> Value {
        let cc = if f == Fn2::Min {
            FloatCC::LessThanOrEqual
        } else {
            FloatCC::GreaterThanOrEqual
        };
        self.b.ins().fcmp(cc, a, b)
    }

    /// `a.powi(n)` by the binary method of `__powidf2` (compiler-builtins), operation by
    /// operation, so the result is the library's to the last bit.
    fn powi(&mut self, a: Value, n: i32) -> Value {
        let mut pow = n.unsigned_abs();
        let mut base = a;
        let mut acc: Option<Value> = None;
        loop {
            if pow & 1 != 0 {
                // `1.0 * x` is `x` exactly: the first factor is taken as it is.
                acc = Some(match acc {
                    None => base,
                    Some(m) => self.mul(m, base),
                });
            }
            pow >>= 1;
            if pow == 0 {
                break;
            }
            base = self.mul(base, base);
        }
        let m = match acc {
            Some(m) => m,
            None => self.c(1.0),
        };
        if n < 0 {
            let one = self.c(1.0);
            self.div(one, m)
        } else {
            m
        }
    }

    /// The value function: `f64` arithmetic as `Program::eval::<f64>`.
    fn values(&mut self, g: &Graph) {
        let mut v: Vec<Value> = Vec::with_capacity(g.nodes.len());
        for node in &g.nodes {
            let at = |i: Id| v[i as usize];
            let r = match *node {
                G::Const(bits) => self.c(f64::from_bits(bits)),
                G::Slot(s) => self.slot(s as usize),
                G::Var(i) => {
                    let x = self.x;
                    self.load(x, i as usize)
                }
                G::Time => self.t,
                G::Neg(a) => self.b.ins().fneg(at(a)),
                G::Call1(f, a) => self.fn1(f, at(a)),
                G::Call2(f, a, b) => {
                    let (a, b) = (at(a), at(b));
                    match f {
                        Fn2::Add => self.add(a, b),
                        Fn2::Sub => self.sub(a, b),
                        Fn2::Mul => self.mul(a, b),
                        Fn2::Div => self.div(a, b),
                        Fn2::Pow => self.call("tl_powf", &[a, b]),
                        Fn2::Atan2 => self.call("tl_atan2", &[a, b]),
                        Fn2::Min | Fn2::Max => {
                            let c = self.pick(f, a, b);
                            self.b.ins().select(c, a, b)
                        }
                    }
                }
                G::PowI(a, n) => self.powi(at(a), n),
                G::PowF(a, p) => {
                    let p = self.c(f64::from_bits(p));
                    self.call("tl_powf", &[at(a), p])
                }
            };
            v.push(r);
        }
        let outputs: Vec<Value> = g.outputs.iter().map(|&o| v[o as usize]).collect();
        self.store_run(&outputs, 0);
    }

    /// Slot `s`'s value: loaded before, or loaded here.
    fn slot(&mut self, s: usize) -> Value {
        match &self.slots {
            Some(v) => v[s],
            None => {
                let k = self.k;
                self.load(k, s)
            }
        }
    }

    /// Every lane of `d` times `s`, as `Jet::chain`.
    fn chain(&mut self, d: &Option<Vec<Value>>, s: Value) -> Option<Vec<Value>> {
        d.as_ref()
            .map(|d| d.iter().map(|&x| self.lmul(x, s)).collect())
    }

    /// The number of lane values for `l` lanes (pairs when [`Self::wide`]).
    pub(super) fn count(&self, l: usize) -> usize {
        if self.wide { l.div_ceil(2) } else { l }
    }

    /// A scalar where a lane value is expected: itself, or both lanes of a pair.
    pub(super) fn splat(&mut self, s: Value) -> Value {
        if self.wide {
            self.b.ins().splat(types::F64X2, s)
        } else {
            s
        }
    }

    /// A lane value times a scalar.
    pub(super) fn lmul(&mut self, x: Value, s: Value) -> Value {
        let s = self.splat(s);
        self.mul(x, s)
    }

    /// A lane value over a scalar.
    fn ldiv(&mut self, x: Value, s: Value) -> Value {
        let s = self.splat(s);
        self.div(x, s)
    }

    /// A lane value of zeros.
    pub(super) fn lzero(&mut self) -> Value {
        let z = self.c(0.0);
        self.splat(z)
    }

    /// The lane function: `Jet<L>` arithmetic as `Program::eval::<Jet<L>>`, lanes known
    /// to be zero (constants, the time) left out.
    fn lanes(&mut self, g: &Graph, l: usize) {
        let x = self.x;
        let vars: Vec<Dual> = (0..g.vars)
            .map(|i| {
                let base = (l + 1) * i;
                Dual {
                    v: self.load(x, base),
                    d: Some((0..l).map(|j| self.load(x, base + 1 + j)).collect()),
                }
            })
            .collect();
        let outputs = self.duals(g, l, &vars);
        // Each dual number as `Jet<L>` is read: its value, then its lanes as an array.
        let zero = self.c(0.0);
        for (i, n) in outputs.iter().enumerate() {
            let lanes: Vec<Value> = (0..l)
                .map(|j| n.d.as_ref().map_or(zero, |d| d[j]))
                .collect();
            let v = n.v;
            self.store_run(&[v], (l + 1) * i);
            self.store_run(&lanes, (l + 1) * i + 1);
        }
    }

    /// The graph's outputs over the dual numbers `vars` (one per variable, `l` lanes
    /// each) at the time `self.t`.
    pub(super) fn duals(&mut self, g: &Graph, l: usize, vars: &[Dual]) -> Vec<Dual> {
        let mut nodes: Vec<Dual> = Vec::with_capacity(g.nodes.len());
        for node in &g.nodes {
            let r = match *node {
                G::Const(bits) => Dual {
                    v: self.c(f64::from_bits(bits)),
                    d: None,
                },
                G::Slot(s) => Dual {
                    v: self.slot(s as usize),
                    d: None,
                },
                G::Time => Dual { v: self.t, d: None },
                G::Var(i) => vars[i as usize].clone(),
                G::Neg(a) => {
                    let a = nodes[a as usize].clone();
                    Dual {
                        v: self.b.ins().fneg(a.v),
                        d: a.d
                            .map(|d| d.iter().map(|&x| self.b.ins().fneg(x)).collect()),
                    }
                }
                G::Call1(f, a) => {
                    let a = nodes[a as usize].clone();
                    self.lane_fn1(f, a)
                }
                G::Call2(f, a, b) => {
                    let (a, b) = (nodes[a as usize].clone(), nodes[b as usize].clone());
                    self.lane_fn2(f, a, b, l)
                }
                G::PowI(a, n) => {
                    let a = nodes[a as usize].clone();
                    match n {
                        0 => Dual {
                            v: self.c(1.0),
                            d: None,
                        },
                        1 => a,
                        2 => {
                            let v = self.mul(a.v, a.v);
                            let two = self.c(2.0);
                            let s = self.mul(two, a.v);
                            Dual {
                                v,
                                d: self.chain(&a.d, s),
                            }
                        }
                        _ => {
                            let p = self.powi(a.v, n - 1);
                            let v = self.mul(p, a.v);
                            let nf = self.c(f64::from(n));
                            let s = self.mul(nf, p);
                            Dual {
                                v,
                                d: self.chain(&a.d, s),
                            }
                        }
                    }
                }
                G::PowF(a, p) => {
                    let a = nodes[a as usize].clone();
                    let p = f64::from_bits(p);
                    if p == 0.0 {
                        Dual {
                            v: self.c(1.0),
                            d: None,
                        }
                    } else {
                        let pm = self.c(p - 1.0);
                        let w = self.call("tl_powf", &[a.v, pm]);
                        let v = self.mul(w, a.v);
                        let pc = self.c(p);
                        let s = self.mul(pc, w);
                        Dual {
                            v,
                            d: self.chain(&a.d, s),
                        }
                    }
                }
            };
            nodes.push(r);
        }
        g.outputs
            .iter()
            .map(|&o| nodes[o as usize].clone())
            .collect()
    }

    /// A function of one argument on a dual number, as `Jet`'s `Scalar` methods.
    fn lane_fn1(&mut self, f: Fn1, a: Dual) -> Dual {
        let want = a.d.is_some();
        let one = |e: &mut Self| e.c(1.0);
        let (v, s) = match f {
            Fn1::Sin | Fn1::Cos if !want => {
                let v = self.fn1(f, a.v);
                (v, v)
            }
            Fn1::Sin | Fn1::Cos => {
                let s = self.call("tl_sin", &[a.v]);
                let c = self.call("tl_cos", &[a.v]);
                if f == Fn1::Sin {
                    (s, c)
                } else {
                    let ns = self.b.ins().fneg(s);
                    (c, ns)
                }
            }
            Fn1::Tan => {
                let t = self.call("tl_tan", &[a.v]);
                let tt = self.mul(t, t);
                let o = one(self);
                (t, self.add(o, tt))
            }
            Fn1::Asin | Fn1::Acos | Fn1::Atan => {
                let v = self.fn1(f, a.v);
                let aa = self.mul(a.v, a.v);
                let o = one(self);
                let s = if f == Fn1::Atan {
                    let den = self.add(o, aa);
                    self.div(o, den)
                } else {
                    let r = self.sub(o, aa);
                    let den = self.b.ins().sqrt(r);
                    let num = if f == Fn1::Asin { o } else { self.c(-1.0) };
                    self.div(num, den)
                };
                (v, s)
            }
            Fn1::Sinh | Fn1::Cosh => {
                // Each is the other's derivative.
                let v = self.fn1(f, a.v);
                let other = if f == Fn1::Sinh { Fn1::Cosh } else { Fn1::Sinh };
                let s = if want { self.fn1(other, a.v) } else { v };
                (v, s)
            }
            Fn1::Tanh => {
                let t = self.call("tl_tanh", &[a.v]);
                let tt = self.mul(t, t);
                let o = one(self);
                (t, self.sub(o, tt))
            }
            Fn1::Exp => {
                let e = self.call("tl_exp", &[a.v]);
                (e, e)
            }
            Fn1::Ln => {
                let v = self.call("tl_ln", &[a.v]);
                let o = one(self);
                (v, self.div(o, a.v))
            }
            Fn1::Log10 => {
                let v = self.call("tl_log10", &[a.v]);
                let ln10 = self.c(std::f64::consts::LN_10);
                let den = self.mul(a.v, ln10);
                let o = one(self);
                (v, self.div(o, den))
            }
            Fn1::Sqrt => {
                let s = self.b.ins().sqrt(a.v);
                let half = self.c(0.5);
                (s, self.div(half, s))
            }
            Fn1::Cbrt => {
                let c = self.call("tl_cbrt", &[a.v]);
                let three = self.c(3.0);
                let c3 = self.mul(three, c);
                let den = self.mul(c3, c);
                let o = one(self);
                (c, self.div(o, den))
            }
            Fn1::Abs => {
                let v = self.b.ins().fabs(a.v);
                let zero = self.c(0.0);
                let pos = self.b.ins().fcmp(FloatCC::GreaterThan, a.v, zero);
                let neg = self.b.ins().fcmp(FloatCC::LessThan, a.v, zero);
                let (p1, m1) = (self.c(1.0), self.c(-1.0));
                let inner = self.b.ins().select(neg, m1, zero);
                (v, self.b.ins().select(pos, p1, inner))
            }
        };
        Dual {
            v,
            d: self.chain(&a.d, s),
        }
    }

    /// The lanes of a binary operation, `g` forming each from the operands' (`None`:
    /// known zero); `None` when both operands' lanes are all zero.
    fn lanes_of(
        &mut self,
        a: &Dual,
        b: &Dual,
        l: usize,
        mut g: impl FnMut(&mut Self, Option<Value>, Option<Value>) -> Value,
    ) -> Option<Vec<Value>> {
        if a.d.is_none() && b.d.is_none() {
            return None;
        }
        Some(
            (0..self.count(l))
                .map(|j| {
                    let x = a.d.as_ref().map(|d| d[j]);
                    let y = b.d.as_ref().map(|d| d[j]);
                    g(self, x, y)
                })
                .collect(),
        )
    }

    /// A function of two arguments on dual numbers, as `Jet`'s operators and methods.
    fn lane_fn2(&mut self, f: Fn2, a: Dual, b: Dual, l: usize) -> Dual {
        match f {
            Fn2::Add => {
                let v = self.add(a.v, b.v);
                let d = self.lanes_of(&a, &b, l, |e, x, y| match (x, y) {
                    (Some(x), Some(y)) => e.add(x, y),
                    (Some(x), None) | (None, Some(x)) => x,
                    _ => unreachable!(),
                });
                Dual { v, d }
            }
            Fn2::Sub => {
                let v = self.sub(a.v, b.v);
                let d = self.lanes_of(&a, &b, l, |e, x, y| match (x, y) {
                    (Some(x), Some(y)) => e.sub(x, y),
                    (Some(x), None) => x,
                    (None, Some(y)) => e.b.ins().fneg(y),
                    _ => unreachable!(),
                });
                Dual { v, d }
            }
            Fn2::Mul => {
                let v = self.mul(a.v, b.v);
                let (av, bv) = (a.v, b.v);
                let d = self.lanes_of(&a, &b, l, |e, x, y| match (x, y) {
                    (Some(x), Some(y)) => {
                        let p = e.lmul(x, bv);
                        let q = e.lmul(y, av);
                        e.add(p, q)
                    }
                    (Some(x), None) => e.lmul(x, bv),
                    (None, Some(y)) => e.lmul(y, av),
                    _ => unreachable!(),
                });
                Dual { v, d }
            }
            Fn2::Div => {
                let one = self.c(1.0);
                let inv = self.div(one, b.v);
                let q = self.mul(a.v, inv);
                let d = self.lanes_of(&a, &b, l, |e, x, y| match (x, y) {
                    (Some(x), Some(y)) => {
                        let p = e.lmul(y, q);
                        let r = e.sub(x, p);
                        e.lmul(r, inv)
                    }
                    (Some(x), None) => e.lmul(x, inv),
                    (None, Some(y)) => {
                        let p = e.lmul(y, q);
                        let r = e.b.ins().fneg(p);
                        e.lmul(r, inv)
                    }
                    _ => unreachable!(),
                });
                Dual { v: q, d }
            }
            Fn2::Pow => {
                // d x^p = p x^(p-1) dx + x^p ln x dp, with the zero guards of `Jet::powd`.
                let v = self.call("tl_powf", &[a.v, b.v]);
                let zero = self.c(0.0);
                let dx = a.d.as_ref().map(|_| {
                    let pv = self.mul(b.v, v);
                    let r = self.div(pv, a.v);
                    let is0 = self.b.ins().fcmp(FloatCC::Equal, a.v, zero);
                    self.b.ins().select(is0, zero, r)
                });
                let dp = b.d.as_ref().map(|_| {
                    let ln = self.call("tl_ln", &[a.v]);
                    let r = self.mul(v, ln);
                    let is0 = self.b.ins().fcmp(FloatCC::Equal, v, zero);
                    self.b.ins().select(is0, zero, r)
                });
                let d = self.lanes_of(&a, &b, l, |e, x, y| match (x, y) {
                    (Some(x), Some(y)) => {
                        let p = e.lmul(x, dx.unwrap());
                        let q = e.lmul(y, dp.unwrap());
                        e.add(p, q)
                    }
                    (Some(x), None) => e.lmul(x, dx.unwrap()),
                    (None, Some(y)) => e.lmul(y, dp.unwrap()),
                    _ => unreachable!(),
                });
                Dual { v, d }
            }
            Fn2::Atan2 => {
                let v = self.call("tl_atan2", &[a.v, b.v]);
                let aa = self.mul(a.v, a.v);
                let bb = self.mul(b.v, b.v);
                let r2 = self.add(aa, bb);
                let (av, bv) = (a.v, b.v);
                let d = self.lanes_of(&a, &b, l, |e, x, y| {
                    let num = match (x, y) {
                        (Some(x), Some(y)) => {
                            let p = e.lmul(x, bv);
                            let q = e.lmul(y, av);
                            e.sub(p, q)
                        }
                        (Some(x), None) => e.lmul(x, bv),
                        (None, Some(y)) => {
                            let q = e.lmul(y, av);
                            e.b.ins().fneg(q)
                        }
                        _ => unreachable!(),
                    };
                    e.ldiv(num, r2)
                });
                Dual { v, d }
            }
            Fn2::Min | Fn2::Max => {
                let c = self.pick(f, a.v, b.v);
                let v = self.b.ins().select(c, a.v, b.v);
                let zero = self.lzero();
                let d = self.lanes_of(&a, &b, l, |e, x, y| {
                    e.b.ins().select(c, x.unwrap_or(zero), y.unwrap_or(zero))
                });
                Dual { v, d }
            }
        }
    }
}
