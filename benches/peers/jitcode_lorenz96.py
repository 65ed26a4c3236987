"""Peer benchmark: the full Lorenz-96 spectrum (N = 40, F = 8) with jitcode's jitcode_lyap.

Same workload as `tetherlyap lyap examples/lorenz96.toml --integrator dopri5 --rtol 1e-8
--atol 1e-8 --transient 50 --time 200 --tau 1 --json`: all 40 exponents, T = 200 after a
transient of 50, re-orthonormalisation every `tau`. Prints the exponents, their sum
(−N exactly, the trace of the Jacobian) and the wall time of the integration (compilation
reported apart). Needs `pip install jitcode` and a C compiler.

    python3 benches/peers/jitcode_lorenz96.py [--rtol 1e-8] [--atol 1e-8] [--tau 1]
"""
import argparse
import time

import numpy as np
from jitcode import jitcode_lyap, y

parser = argparse.ArgumentParser()
parser.add_argument("--n", type=int, default=40)
parser.add_argument("--forcing", type=float, default=8.0)
parser.add_argument("--rtol", type=float, default=1e-8)
parser.add_argument("--atol", type=float, default=1e-8)
parser.add_argument("--tau", type=float, default=1.0)
parser.add_argument("--time", type=float, default=200.0)
parser.add_argument("--transient", type=float, default=50.0)
args = parser.parse_args()

n, F = args.n, args.forcing
f = [(y((i + 1) % n) - y((i - 2) % n)) * y((i - 1) % n) - y(i) + F for i in range(n)]
ode = jitcode_lyap(f, n_lyap=n, simplify=False, verbose=False)
t0 = time.perf_counter()
ode.compile_C(verbose=False)
compile_s = time.perf_counter() - t0
ode.set_integrator("dopri5", rtol=args.rtol, atol=args.atol)
x0 = np.full(n, F)
x0[0] += 0.01
ode.set_initial_value(x0, 0.0)

t0 = time.perf_counter()
ode.integrate(args.transient)  # the tangent vectors align during the transient
start = ode.t
steps = int(round(args.time / args.tau))
acc = np.zeros(n)
for s in range(1, steps + 1):
    acc += ode.integrate(start + s * args.tau)[1] * args.tau
wall = time.perf_counter() - t0
lyap = acc / args.time
print(f"n={n} F={F} rtol={args.rtol} atol={args.atol} tau={args.tau} T={args.time}")
print("lambda1..3", lyap[:3], "sum", lyap.sum())
print(f"wall_s {wall:.3f} compile_s {compile_s:.2f}")
