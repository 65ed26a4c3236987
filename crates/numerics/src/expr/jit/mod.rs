//! Compiled systems: the equations lowered to native code with Cranelift at load time, a
//! function for the values and one per number of derivative lanes (the dual numbers the
//! engine differentiates with), each compiled once per process and shared by every system
//! of the same equations (a sweep over parameters compiles once: parameters are run-time
//! arguments). The interpreter stays the reference and the fallback.

mod emit;
mod graph;
mod kernel;

pub(crate) use graph::Graph;

use crate::integrate::{KernelEntry, Stages};
use crate::scalar::{Jet, Scalar};
use std::any::TypeId;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

/// The entry point of a compiled function: time, state, output, slots.
type Entry = unsafe extern "C" fn(f64, *const f64, *mut f64, *const f64);

/// Most derivative lanes a function is compiled for (more fall back to the interpreter).
const MAX_LANES: usize = 16;

/// Largest graph compiled (nodes after sharing): beyond it a system is interpreted.
pub const MAX_NODES: usize = 100_000;

/// Systems kept compiled in the process (least recently used dropped first).
const CACHE: usize = 16;

// The code reads a `Jet<L>` as `L + 1` consecutive doubles.
const _: () = assert!(std::mem::size_of::<Jet<8>>() == 72 && std::mem::align_of::<Jet<8>>() == 8);

/// The module, movable between threads: it is only touched under the mutex.
struct Module(emit::Jit);
// SAFETY: the JIT module owns its code memory and is used by one thread at a time (under
// `Compiled::jit`'s mutex); the finalised code it hands out is immutable.
unsafe impl Send for Module {}

/// A system's compiled functions.
pub struct Compiled {
    jit: Mutex<Option<Module>>,
    /// The kernels' module (compiled without the mid-end), made on first use.
    kernel_jit: Mutex<Option<Module>>,
    graph: Graph,
    value: Entry,
    lanes: [OnceLock<Option<Entry>>; MAX_LANES + 1],
    /// The RK4 kernels, by [`Stages`] (step points, directional).
    kernels: [OnceLock<Option<KernelEntry>>; 2],
    seconds: Mutex<f64>,
}

impl std::fmt::Debug for Compiled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Compiled({} nodes)", self.graph.nodes.len())
    }
}

impl Drop for Compiled {
    fn drop(&mut self) {
        for m in [&mut self.jit, &mut self.kernel_jit] {
            if let Some(Module(jit)) = m.get_mut().ok().and_then(Option::take) {
                // SAFETY: the entry points die with `self`: nothing calls them any more.
                unsafe { jit.module.free_memory() };
            }
        }
    }
}

impl Compiled {
    /// Compiles `graph`'s values and its lanes for each count in `eager`.
    fn new(graph: Graph, eager: &[usize]) -> Result<Self, String> {
        let start = Instant::now();
        let mut jit = emit::Jit::new(true)?;
        let ptr = jit.compile(&graph, None)?;
        // SAFETY: the function was generated with `Entry`'s signature.
        let value: Entry = unsafe { std::mem::transmute(ptr) };
        let c = Self {
            jit: Mutex::new(Some(Module(jit))),
            kernel_jit: Mutex::new(None),
            graph,
            value,
            lanes: std::array::from_fn(|_| OnceLock::new()),
            kernels: [OnceLock::new(), OnceLock::new()],
            seconds: Mutex::new(start.elapsed().as_secs_f64()),
        };
        for &l in eager {
            c.lane_entry(l);
        }
        Ok(c)
    }

    /// The lane function for `l` lanes, compiled on first use (`None` if it cannot be).
    fn lane_entry(&self, l: usize) -> Option<Entry> {
        *self.lanes.get(l)?.get_or_init(|| {
            let start = Instant::now();
            let mut guard = self.jit.lock().ok()?;
            let Module(jit) = guard.as_mut()?;
            let ptr = jit.compile(&self.graph, Some(l)).ok()?;
            if let Ok(mut s) = self.seconds.lock() {
                *s += start.elapsed().as_secs_f64();
            }
            // SAFETY: the function was generated with `Entry`'s signature.
            Some(unsafe { std::mem::transmute::<*const u8, Entry>(ptr) })
        })
    }

    /// The RK4 kernel with `stages`, compiled on first use (`None` if it cannot be).
    pub(crate) fn kernel(&self, stages: Stages) -> Option<KernelEntry> {
        let i = usize::from(stages == Stages::Directional);
        *self.kernels[i].get_or_init(|| {
            let start = Instant::now();
            let mut guard = self.kernel_jit.lock().ok()?;
            if guard.is_none() {
                *guard = Some(Module(emit::Jit::new(false).ok()?));
            }
            let Module(jit) = guard.as_mut()?;
            let ptr = kernel::compile(jit, &self.graph, stages).ok()?;
            if let Ok(mut s) = self.seconds.lock() {
                *s += start.elapsed().as_secs_f64();
            }
            // SAFETY: the function was generated with `KernelEntry`'s signature.
            Some(unsafe { std::mem::transmute::<*const u8, KernelEntry>(ptr) })
        })
    }

    /// The number of slots the code reads.
    pub(crate) fn slot_count(&self) -> usize {
        self.graph.slots.len()
    }

    /// The number of state variables.
    pub(crate) fn vars(&self) -> usize {
        self.graph.vars
    }

    /// Wall time spent compiling so far (seconds).
    pub fn seconds(&self) -> f64 {
        self.seconds.lock().map_or(0.0, |s| *s)
    }

    /// The entry point for scalars of type `T`: `f64`, or `Jet<L>` up to [`MAX_LANES`].
    #[inline(always)]
    fn entry<T: Scalar>(&self) -> Option<Entry> {
        let id = TypeId::of::<T>();
        if id == TypeId::of::<f64>() {
            return Some(self.value);
        }
        macro_rules! lanes {
            ($($l:literal)*) => {$(
                if id == TypeId::of::<Jet<$l>>() {
                    return self.lane_entry($l);
                }
            )*};
        }
        lanes!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        None
    }

    /// Evaluates every output at `(t, x)` into `out` with the slots `k`; `false` (nothing
    /// written) where there is no compiled function for `T` or the lengths do not match.
    #[inline(always)]
    pub(crate) fn eval<T: Scalar>(&self, t: f64, x: &[T], out: &mut [T], k: &[f64]) -> bool {
        if x.len() != self.graph.vars
            || out.len() != self.graph.outputs.len()
            || k.len() != self.graph.slots.len()
        {
            return false;
        }
        let Some(f) = self.entry::<T>() else {
            return false;
        };
        // SAFETY: `T` is `f64` or `Jet<L>` (`repr(C)`: `L + 1` doubles) for the `L` the
        // function was compiled for; the lengths were checked above, and the code reads
        // `x` and `k` and writes `out` within them only.
        unsafe { f(t, x.as_ptr().cast(), out.as_mut_ptr().cast(), k.as_ptr()) };
        true
    }
}

type Cache = Mutex<Vec<(String, Arc<Compiled>)>>;

fn cache() -> &'static Cache {
    static C: OnceLock<Cache> = OnceLock::new();
    C.get_or_init(|| Mutex::new(Vec::new()))
}

/// The compiled functions of `graph`, from the process's cache when the same equations
/// were compiled before (with any parameter values), else compiled now with the lanes
/// `eager`.
pub(crate) fn compiled(graph: Graph, eager: &[usize]) -> Result<Arc<Compiled>, String> {
    if graph.nodes.len() > MAX_NODES {
        return Err(format!(
            "{} operations after sharing, more than the {MAX_NODES} compiled",
            graph.nodes.len()
        ));
    }
    let key = graph.key();
    if let Ok(mut c) = cache().lock()
        && let Some(i) = c.iter().position(|(k, _)| *k == key)
    {
        let hit = c.remove(i);
        let code = hit.1.clone();
        c.push(hit);
        return Ok(code);
    }
    let code = Arc::new(Compiled::new(graph, eager)?);
    if let Ok(mut c) = cache().lock() {
        if c.len() >= CACHE {
            c.remove(0);
        }
        c.push((key, code.clone()));
    }
    Ok(code)
}
