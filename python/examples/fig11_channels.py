"""The paper's Fig. 11 from Python: Case 1 (take-off to 10,800 rpm, hover at 100 m,
landing), the running channel exponent of each state x … ψ in each phase against the time
since that phase's start, with the Table 3 values printed. Runnable as a script or cell by
cell in Jupyter:

    python python/examples/fig11_channels.py [OUT.png]
"""

import sys

import matplotlib

if __name__ == "__main__" and "ipykernel" not in sys.modules:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

import tetherlyap as tl

# %% The paper's Case 1: the built-in `paper` preset.
scenario = tl.Scenario.paper()
analysis = tl.analyze(scenario, tau=0.1)
print(f"{scenario.source}: airborne {analysis.airborne.lift_off:.2f}–{analysis.airborne.end:.2f} s")

# %% Table 3: the channel exponents (1/s) per phase.
symbols = ["x", "y", "z", "phi", "theta", "psi"]
print("phase      " + "".join(f"{s:>10}" for s in symbols))
for p in analysis.phases:
    print(f"{p.name:<11}" + "".join(f"{p.channels[s]:>10.4f}" for s in symbols))

# %% Fig. 11: one panel per channel, one line per phase.
labels = ["γ(x)", "γ(y)", "γ(z)", "γ(φ)", "γ(θ)", "γ(ψ)"]
fig, axes = plt.subplots(3, 2, figsize=(10, 9), sharex=True)
for k, ax in enumerate(axes.flat):
    for p in analysis.phases:
        if p.history is None:
            continue
        ax.plot(p.history.t, p.history.values[:, k], label=p.name)
    if all(p.history is not None and abs(p.history.values[:, k]).max() == 0.0 for p in analysis.phases):
        ax.text(0.5, 0.6, "0 in every phase: the lines coincide", transform=ax.transAxes, ha="center")
    ax.set_ylabel(f"{labels[k]} (1/s)")
    ax.grid(alpha=0.3)
for ax in axes[-1]:
    ax.set_xlabel("time since the phase's start (s)")
axes[0, 0].legend()
fig.suptitle("Case 1: channel exponents per phase (paper Fig. 11), tetherlyap")
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "fig11_channels.png"
fig.savefig(out, dpi=110)
print(f"wrote {out}")
