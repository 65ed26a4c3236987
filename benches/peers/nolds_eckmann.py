"""Peer check: nolds.lyap_e on the Lorenz x fixture (crates/numerics/tests/data/
lorenz_x_4000.csv, written by nolds_rosenstein.py) with emb_dim = 10, matrix_dim = 4,
min_nb = 8 (nolds's defaults) and min_tsep = 160. Writes nolds's exponents (per sample,
tau = 1) next to the fixture, read by crates/numerics/tests/suite/nolds_agreement.rs, and prints
the wall time. Needs `pip install nolds==0.6.2`.

    python3 benches/peers/nolds_eckmann.py [FIXTURE_DIR]
"""
import sys
import time

import numpy as np
import nolds

out = sys.argv[1] if len(sys.argv) > 1 else "crates/numerics/tests/data"
x = np.loadtxt(f"{out}/lorenz_x_4000.csv")
t0 = time.perf_counter()
lexp = nolds.lyap_e(x, emb_dim=10, matrix_dim=4, min_nb=8, min_tsep=160, tau=1)
wall = time.perf_counter() - t0
with open(f"{out}/nolds_lyap_e_4000.txt", "w") as f:
    f.write(" ".join(repr(float(v)) for v in lexp) + "\n")
print(f"nolds.lyap_e N={len(x)}: {lexp} per sample, wall_s {wall:.3f}")
