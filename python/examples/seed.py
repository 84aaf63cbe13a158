"""The seed figure from Python: density of the Kaniel splitting against the
exact solution on the seed case (100 cells), as `kfvs riemann` draws it in
plots/seed/density.png.

    python python/examples/seed.py [FIGURE.png]

Prints the L1 error of density (the CLI's value, 0.0203) and draws the
figure with matplotlib (skipped, with a note, when it is not installed).
"""

import sys

import numpy as np

import kfvs

r = kfvs.riemann(case="seed", flux="kaniel", n=100)
print(f"L1(rho) of kaniel on the seed case, n = 100: {r['l1']['rho']:.4f}")

# The exact solution finely sampled, so that its discontinuities stay sharp.
config = r["summary"]["config"]
fine = np.linspace(*config["domain"], 2000)
exact = kfvs.exact(x=fine, case="seed")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure (pip install matplotlib)")
    sys.exit(0)

fig, ax = plt.subplots(figsize=(8, 5))
ax.plot(fine, exact["rho"], color="black", label="exact")
ax.plot(r["x"], r["rho"], "o-", color="tab:blue", markersize=3, label=f"kaniel (L1 = {r['l1']['rho']:.4f})")
ax.set(
    xlabel="x",
    ylabel="density rho",
    title=f"seed, n = {config['n']}, t = {config['t_end']}, CFL {config['cfl']}, gamma {config['gamma']}",
)
ax.legend(loc="best")
path = sys.argv[1] if len(sys.argv) > 1 else "seed-density.png"
fig.savefig(path, dpi=120, bbox_inches="tight")
print(f"wrote {path}")
