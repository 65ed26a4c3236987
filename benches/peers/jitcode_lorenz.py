"""Peer benchmark: the full Lorenz spectrum with jitcode's jitcode_lyap.

Same workload as `cargo bench -p tetherlyap-numerics --bench lorenz`: sigma=10, rho=28,
beta=8/3, T = 1e4 after a transient, re-orthonormalisation every `tau` time units.
Prints the exponents, their error against the reference values and the wall time of the
integration (compilation excluded). Needs `pip install jitcode`.

    python3 benches/peers/jitcode_lorenz.py [--integrator dopri5] [--rtol 1e-6] [--tau 0.1]
"""
import argparse
import time

import numpy as np
from jitcode import jitcode_lyap, y

REFERENCE = np.array([0.9056, 0.0, -14.5723])

parser = argparse.ArgumentParser()
parser.add_argument("--integrator", default="dopri5")
parser.add_argument("--rtol", type=float, default=1e-6)
parser.add_argument("--atol", type=float, default=1e-9)
parser.add_argument("--tau", type=float, default=0.1)
parser.add_argument("--time", type=float, default=1e4)
parser.add_argument("--transient", type=float, default=100.0)
args = parser.parse_args()

sigma, rho, beta = 10.0, 28.0, 8.0 / 3.0
f = [sigma * (y(1) - y(0)), y(0) * (rho - y(2)) - y(1), y(0) * y(1) - beta * y(2)]
ode = jitcode_lyap(f, n_lyap=3, simplify=False, verbose=False)
t0 = time.perf_counter()
ode.compile_C(verbose=False)
compile_s = time.perf_counter() - t0
ode.set_integrator(args.integrator, rtol=args.rtol, atol=args.atol)
ode.set_initial_value(np.array([1.0, 1.0, 1.0]), 0.0)

t0 = time.perf_counter()
ode.integrate(args.transient)  # the tangent vectors align during the transient
start = ode.t
times = start + args.tau * np.arange(1, int(round(args.time / args.tau)) + 1)
acc = np.zeros(3)
for t in times:
    acc += ode.integrate(t)[1] * args.tau
wall = time.perf_counter() - t0
lyap = acc / args.time
print(f"integrator={args.integrator} rtol={args.rtol} atol={args.atol} tau={args.tau} T={args.time}")
print("exponents", lyap, "error", lyap - REFERENCE)
print(f"wall_s {wall:.3f} (compile {compile_s:.1f} s)")
