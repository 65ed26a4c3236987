"""Peer benchmark of the Python bindings, from Python, on the same data:

1. `lyap_r` on 10,000 Lorenz x samples (dt = 0.01): tetherlyap.nolds against nolds 0.6.2,
   end to end (call overhead included), with nolds's automatic lag and min_tsep and with the
   settings of the Rust bench (m = 10, lag = 10, min_tsep = 160), `fit="poly"`.
2. The Lorenz spectrum (T = 1e4 after 100, tau = 0.1, RK4 dt = 0.01) through
   `tetherlyap.lyapunov_spectrum`; jitcode's own number comes from jitcode_lorenz.py.
3. The overhead of a call on a 1,000-sample series: the Python call against the Rust
   kernel timed inside Rust on the same array (`_core.kernel_seconds_lyap_r`).

Needs the package (pip install ./python) and nolds==0.6.2.

    python3 benches/peers/python_bindings.py
"""
import time

import numpy as np

import tetherlyap as tl
import tetherlyap.nolds as tn
from tetherlyap import _core


def lorenz_x(n, dt=0.01):
    def f(s):
        x, y, z = s
        return np.array([10 * (y - x), x * (28 - z) - y, x * y - 8 / 3 * z])

    s = np.array([1.0, 1.0, 1.0])
    out = []
    for i in range(10_000 + n):
        k1 = f(s); k2 = f(s + dt / 2 * k1); k3 = f(s + dt / 2 * k2); k4 = f(s + dt * k3)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if i >= 10_000:
            out.append(s[0])
    return np.array(out)


def best(f, repeats):
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        v = f()
        t.append(time.perf_counter() - t0)
    return min(t), v


x = lorenz_x(10_000)
try:
    import nolds
except ImportError:
    nolds = None
for label, kw in [("automatic lag and min_tsep", {}), ("m=10 lag=10 min_tsep=160", dict(lag=10, min_tsep=160))]:
    ours, a = best(lambda: tn.lyap_r(x, emb_dim=10, fit="poly", **kw), 10)
    line = f"lyap_r 10k Lorenz x ({label}): tetherlyap {ours * 1e3:.2f} ms"
    if nolds is not None:
        theirs, b = best(lambda: nolds.lyap_r(x, emb_dim=10, fit="poly", **kw), 1)
        line += f", nolds {theirs:.2f} s: {theirs / ours:.0f}x, |difference| {abs(a - b):.1e}"
    print(line)

wall, s = best(lambda: tl.lyapunov_spectrum("lorenz", time=1e4, transient=100, tau=0.1, dt=0.01), 3)
print(f"Lorenz spectrum T=1e4 RK4 dt=0.01 from Python: {wall:.3f} s, exponents {np.round(s.exponents, 4)}"
      " (jitcode: python3 benches/peers/jitcode_lorenz.py)")

wall, s = best(lambda: tl.lyapunov_spectrum("lorenz", time=1e4, transient=100, tau=0.1, integrator="dopri5",
                                             rtol=1e-6, atol=1e-9), 3)
print(f"Lorenz spectrum T=1e4 dopri5 rtol=1e-6 atol=1e-9 (jitcode_lorenz.py's default tolerances): {wall:.3f} s, "
      f"exponents {np.round(s.exponents, 4)}")

small = x[:1000].copy()
kw = dict(emb_dim=10, lag=1, min_tsep=10, trajectory_len=20)
kernel = min(_core.kernel_seconds_lyap_r(small, kw["emb_dim"], kw["lag"], kw["min_tsep"], kw["trajectory_len"], 200)
             for _ in range(5))
calls = 200


def many():
    for _ in range(calls):
        tn.lyap_r(small, fit="poly", **kw)


py, _ = best(many, 5)
py /= calls
print(f"call on 1,000 samples: Python {py * 1e6:.1f} µs, Rust kernel {kernel * 1e6:.1f} µs: "
      f"overhead {100 * (py - kernel) / kernel:.1f} %")
