"""What a simulation or a sweep costs from Python (issue 36 item 4): the arrays as the package
returns them now (the samples or rows cross from the engine as one buffer of doubles) against
the way it did before, in the same run: the command line's JSON (simulate) or CSV (sweep)
written in process and parsed in Python, a conversion per sample.

    python3 benches/python_arrays.py             # after `pip install .`

Prints the median of 5 runs of each, alternating, and the ratios.
"""

import io
import json
import statistics
import time

import numpy as np

import twistcar

sleigh = twistcar.Model.load("sleigh-oscillator")
SIMULATE = ["simulate", "--model", "sleigh-oscillator", "--input", "angle", "--t-end", "1000.0", "--amplitude", "0.2",
            "--dt", "0.01"]
SWEEP = ["sweep", "--model", "sleigh-oscillator", "--source", "series", "--order", "4", "--input", "angle",
         "--axis", "mp=0.1:0.5:20", "--axis", "vx0=0:1:5", "--eps", "0.05:0.2:4", "--t", "0:20:201"]


def simulate_by_json():
    document = json.loads(twistcar.run(*SIMULATE, "--format", "json"))
    samples = document.pop("samples")
    return {c: np.fromiter((s[c] for s in samples), dtype=float, count=len(samples)) for c in samples[0]}


def sweep_by_csv():
    header, _, body = twistcar.run(*SWEEP, "--format", "csv").partition("\n")
    data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)
    return {c: data[:, i].copy() for i, c in enumerate(header.split(","))}


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


new = sleigh.simulate(t_end=1000.0, eps=0.2, dt=0.01)
old = simulate_by_json()
assert len(new["t"]) == 100001 and all(np.array_equal(new[c], old[c]) for c in old), "the same samples"
rows = twistcar.sweep(sleigh, {"mp": "0.1:0.5:20", "vx0": "0:1:5"}, eps="0.05:0.2:4", t="0:20:201", as_frame=False)
assert all(np.array_equal(rows[c], v) for c, v in sweep_by_csv().items()), "the same rows"

cases = {
    "simulate 10^5 samples: Model.simulate (one buffer)": lambda: sleigh.simulate(t_end=1000.0, eps=0.2, dt=0.01),
    "simulate 10^5 samples: JSON parsed per sample (before)": simulate_by_json,
    "sweep 80400 rows: twistcar.sweep (one buffer)": lambda: twistcar.sweep(
        sleigh, {"mp": "0.1:0.5:20", "vx0": "0:1:5"}, eps="0.05:0.2:4", t="0:20:201", as_frame=False),
    "sweep 80400 rows: CSV parsed by numpy (before)": sweep_by_csv,
}
samples = {name: [] for name in cases}
for _ in range(5):
    for name, f in cases.items():
        samples[name].append(timed(f))
medians = {name: statistics.median(xs) for name, xs in samples.items()}
names = list(cases)
for new_name, old_name in ((names[0], names[1]), (names[2], names[3])):
    print(f"{new_name:58s} {medians[new_name]:7.3f} s")
    print(f"{old_name:58s} {medians[old_name]:7.3f} s   new/old {medians[new_name] / medians[old_name]:5.3f}")
