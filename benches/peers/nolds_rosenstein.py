"""Peer benchmark: nolds.lyap_r on Lorenz x (dt = 0.01), the settings of
`cargo bench -p tetherlyap-numerics --bench rosenstein` (m = 10, lag = 10, Theiler 160,
trajectory_len = 20, plain least-squares fit over the whole curve). Needs
`pip install nolds==0.6.2` (0.6.3 does not import on Python 3.11).

    python3 benches/peers/nolds_rosenstein.py [N [FIXTURE_DIR]]
"""
import sys
import time

import numpy as np
import nolds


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


n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
x = lorenz_x(n)
if len(sys.argv) > 2:
    # Write a test fixture: the series and nolds's value on it
    # (crates/numerics/tests/data/, read by tests/suite/nolds_agreement.rs).
    out = sys.argv[2]
    np.savetxt(f"{out}/lorenz_x_{n}.csv", x, fmt="%.17g")
    value = nolds.lyap_r(x, emb_dim=10, lag=10, min_tsep=160, trajectory_len=20, fit="poly")
    with open(f"{out}/nolds_lyap_r_{n}.txt", "w") as f:
        f.write(f"{value!r}\n")
t0 = time.perf_counter()
per_sample = nolds.lyap_r(x, emb_dim=10, lag=10, min_tsep=160, trajectory_len=20, fit="poly")
wall = time.perf_counter() - t0
print(f"nolds.lyap_r N={n}: {per_sample:.6f} per sample = {per_sample / 0.01:.4f} 1/s, wall_s {wall:.3f}")
