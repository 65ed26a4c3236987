"""Flight data to Lyapunov exponents in a few lines: a flight log as a CSV file (here one
written from the paper's simulated flight in light Dryden turbulence, so that the script
runs anywhere), read with
pandas, the altitude's maximal exponent by nolds's `lyap_r` (the drop-in) and by
tetherlyap's own automatic settings, and the divergence curve plotted.

    python python/examples/flight_csv.py [OUT.png]
"""

import sys

import matplotlib

if __name__ == "__main__" and "ipykernel" not in sys.modules:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import tetherlyap as tl
import tetherlyap.nolds as nolds

# %% A flight log: the paper's flight (cascade PID, light turbulence), 50 s at 50 Hz.
s = tl.Scenario.preset("paper-flight").set("sim.duration", 50.0)
tl.simulate(s, as_frame=True)[["x", "y", "z", "phi", "theta", "psi"]].to_csv("flight.csv")

# %% What a user does with their own log.
log = pd.read_csv("flight.csv")
hover = log[(log.t >= 25) & (log.t <= 45)]  # the preset's hover phase
dt = float(np.median(np.diff(hover.t)))
lam_nolds = nolds.lyap_r(hover.z.to_numpy(), emb_dim=6, fit="poly", tau=dt)
r = tl.lyap_series(hover.z.to_numpy(), dt=dt)
print(f"z in the hover (25–45 s): nolds-style lyap_r {lam_nolds:.4f} 1/s; automatic {r.lyapunov:.4f} 1/s "
      f"(m = {r.emb_dim}, lag = {r.lag}, Theiler = {r.theiler}, R² = {r.r2:.3f}, periodic: {r.periodic})")

# The two disagree: nolds's defaults here (a Theiler window of a quarter of the record, a
# 20-step curve, 0.4 s, fitted whole) see the curve's first dip; the automatic settings
# follow it over two seconds and fit where it grows. Plot the curve before trusting either.

# %% The divergence curve and its fit.
k = np.arange(len(r.curve))
a, b = r.fit_range
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(k * dt, r.curve, label="⟨ln d⟩")
ax.plot(k[a:b] * dt, r.intercept + r.per_sample * k[a:b], label=f"fit: λ = {r.lyapunov:.3f} 1/s")
ax.set_xlabel("time along the divergence (s)")
ax.set_ylabel("⟨ln d⟩")
ax.set_title(f"altitude z in the hover: Rosenstein divergence (m = {r.emb_dim}, lag = {r.lag})")
ax.legend()
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "flight_csv.png"
fig.savefig(out, dpi=110)
print(f"wrote {out}")
