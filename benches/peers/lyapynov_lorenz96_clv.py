"""All 40 covariant Lyapunov vectors of Lorenz-96 (N = 40, F = 8) with lyapynov 1.0.1:
RK4 at dt = 0.01 with a QR every step; 1000 steps of transient, 1000 to align the frame,
10^4 steps of window (the vectors at every step), 1000 of backward span. Prints the wall
time (s) and the peak resident memory (MB) as JSON.

    pip install lyapynov==1.0.1 numpy
    python benches/peers/lyapynov_lorenz96_clv.py
"""
import json
import resource
import time

import numpy as np
import lyapynov

N, F, DT = 40, 8.0, 0.01


def f(x, t):
    return (np.roll(x, -1) - np.roll(x, 2)) * np.roll(x, 1) - x + F


def jac(x, t):
    j = np.zeros((N, N))
    for i in range(N):
        j[i, (i + 1) % N] = x[(i - 1) % N]
        j[i, (i - 2) % N] = -x[(i - 1) % N]
        j[i, (i - 1) % N] = x[(i + 1) % N] - x[(i - 2) % N]
        j[i, i] = -1.0
    return j


x0 = np.full(N, F)
x0[0] += 0.01
start = time.perf_counter()
system = lyapynov.ContinuousDS(x0, 0.0, f, jac, DT)
clv = lyapynov.CLV(system, N, 1000, 1000, 10_000, 1000, traj=False)
wall = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"peer": "lyapynov 1.0.1", "wall_s": wall, "peak_mb": peak, "vectors": len(clv)}))
