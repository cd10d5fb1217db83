# %% [markdown]
# # twistcar quickstart: from a model file to a verified expansion and a figure
#
# Run as a script (`python3 examples/quickstart.py [OUT_DIR]`, after `pip install .` from the
# repository) or as the notebook rendered from it (`examples/quickstart.ipynb`, written by
# `python3 examples/render_notebook.py`). Each `# %%` below is one notebook cell.
#
# 1. Load a vehicle: the shipped Chaplygin sleigh with an oscillating mass (any model file works).
# 2. Expand its motion under ψ = ε sin t exactly at a parameter point, through ε⁴.
# 3. Simulate the full constrained equations at the same point and amplitudes.
# 4. Check that the series converges to the simulation at the rate its order predicts.
# 5. Plot series and simulation with Matplotlib (OUT_DIR/quickstart.png).

# %%
import math
import os
import sys

import numpy as np

import twistcar

# Where the figure goes: the script's argument, or QUICKSTART_OUT, or here.
OUT_DIR = sys.argv[1] if __name__ == "__main__" and len(sys.argv) == 2 else os.environ.get("QUICKSTART_OUT", ".")

sleigh = twistcar.Model.load("sleigh-oscillator")  # or twistcar.Model.load("my-vehicle.toml")
print(sleigh, "\n", sleigh.description)
at = {"ib": "1/12", "mp": "1/4", "b": "1/2", "r": "1/4", "vx0": 1}

# %% [markdown]
# The exact series: each coefficient a `Fraction` at this point. `mode="full"`: the motion from
# the base state, transients included, which a simulation started there follows (the default
# is the transient-free solution, which differs from it at ε² until the transients decay).

# %%
series = sleigh.expand(order=4, at=at, mode="full")
print("eps^2 terms of v_x:", series.coefficients("vx", 2))

# %% [markdown]
# Series against the full equations: the error through ε^N falls like ε^(N+1) (here like ε⁶:
# the odd orders of v_x vanish).

# %%
t = np.linspace(0.0, 10.0, 201)
errors = {}
for eps in (0.05, 0.1, 0.2):
    run = sleigh.simulate(t_end=10.0, eps=eps, times=t, at=at)
    errors[eps] = float(np.max(np.abs(series.evaluate(eps, t)["vx"] - run["vx"])))
slope = math.log(errors[0.2] / errors[0.05]) / math.log(4.0)
print(f"max |series - simulation| of v_x: {errors}; slope {slope:.2f} (order 4 predicts 5 or more)")
assert slope > 4.5, "the series does not converge to the simulation at its order"

# %% [markdown]
# The figure: v_x(t) at ε = 0.2 both ways, and their difference on a log scale.

# %%
import matplotlib

if "ipykernel" not in sys.modules:  # a script or a test draws into the file only
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

run = sleigh.simulate(t_end=10.0, eps=0.2, times=t, at=at)
vx = series.evaluate(0.2, t)["vx"]
fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5), sharex=True, constrained_layout=True)
top.plot(t, run["vx"], label="simulation of the full constrained equations", lw=2)
top.plot(t, vx, "--", label=r"series through $\varepsilon^4$", lw=2)
top.set_ylabel(r"$v_x$  [$l\,\omega$]")
top.set_title(r"Chaplygin sleigh, $\psi = 0.2 \sin t$, $v_{x0} = 1$")
top.legend(loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=2, frameon=False)
bottom.semilogy(t[1:], np.abs(vx - run["vx"])[1:], color="k", lw=1)
bottom.set_ylabel(r"$|$series $-$ simulation$|$  [$l\,\omega$]")
bottom.set_xlabel(r"$t$  [$1/\omega$]")
figure = os.path.join(OUT_DIR, "quickstart.png")
fig.savefig(figure, dpi=120)
print("wrote", figure)
