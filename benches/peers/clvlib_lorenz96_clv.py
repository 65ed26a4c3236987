"""All 40 covariant Lyapunov vectors of Lorenz-96 (N = 40, F = 8) with clvlib 0.1.5: RK4
at dt = 0.01 with a QR every step, as in lyapynov_lorenz96_clv.py and the criterion bench
`crates/numerics/benches/clv.rs`. clvlib has no transient of its own: the state alone is
stepped 1000 RK4 steps first (numpy, counted in the time), then its variational run covers
1000 steps to align the frame, 10^4 steps of window and 1000 of backward span, and its
Ginelli pass gives the vectors at every step. Prints the wall time (s) and the peak resident
memory (MB) as JSON.

    pip install clvlib==0.1.5 numpy scipy
    python benches/peers/clvlib_lorenz96_clv.py
"""
import json
import os
import resource
import time

os.environ.setdefault("TQDM_DISABLE", "1")  # clvlib's progress bars, off for timing

import numpy as np
from clvlib.numpy import lyap_analysis_from_ic

N, F, DT = 40, 8.0, 0.01
I = np.arange(N)


def f(t, x):
    return (np.roll(x, -1) - np.roll(x, 2)) * np.roll(x, 1) - x + F


def jac(t, x):
    j = np.zeros((N, N))
    j[I, (I + 1) % N] = x[(I - 1) % N]
    j[I, (I - 2) % N] = -x[(I - 1) % N]
    j[I, (I - 1) % N] = x[(I + 1) % N] - x[(I - 2) % N]
    j[I, I] = -1.0
    return j


x = np.full(N, F)
x[0] += 0.01
start = time.perf_counter()
for _ in range(1000):
    k1 = f(0.0, x)
    k2 = f(0.0, x + 0.5 * DT * k1)
    k3 = f(0.0, x + 0.5 * DT * k2)
    k4 = f(0.0, x + DT * k3)
    x = x + DT / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
t = np.arange(12_001) * DT
out = lyap_analysis_from_ic(f, jac, x, t, stepper="rk4")
clv = out[4][1000:11_001]
wall = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"peer": "clvlib 0.1.5", "wall_s": wall, "peak_mb": peak,
                  "vectors": len(clv), "exponents_head": [float(v) for v in out[0][:3]]}))
