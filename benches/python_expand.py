"""What calling the engine from Python costs (issue 36 item 4): `Model.expand` (the engine in
process, its JSON parsed into exact Fractions) against the same expansion run in process without
the parsing (`twistcar.run`) and against the command line as a process, in the same run.

    python3 benches/python_expand.py            # after `pip install .`

Prints the median of 15 runs of each, alternating, and the ratios.
"""

import statistics
import subprocess
import sys
import time

import twistcar

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/twistcar"
FLAGS = ["expand", "--model", "twistcar", "--input", "angle", "--order", "12", "--format", "json"]
model = twistcar.Model.load("twistcar")


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


cases = {
    "Model.expand (parsed to Fractions)": lambda: model.expand(order=12),
    "twistcar.run (in process, JSON text)": lambda: twistcar.run(*FLAGS),
    "command line process": lambda: subprocess.run([BIN, *FLAGS], capture_output=True, check=True),
}
samples = {name: [] for name in cases}
for _ in range(15):
    for name, f in cases.items():
        samples[name].append(timed(f))
medians = {name: statistics.median(xs) for name, xs in samples.items()}
base = medians["twistcar.run (in process, JSON text)"]
for name, m in medians.items():
    print(f"{name:40s} {m * 1e3:8.1f} ms   ratio {m / base:5.3f}")
