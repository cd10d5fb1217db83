"""Issue 32's last target: the "--order N is slow here" notes and the order limits
(`order_limits` in crates/cli/src/expand_cmd.rs) agree with measurements within 2x.

    python3 benches/slow_notes.py [BIN] [--quick]

Runs each time a note states (the command it describes, end to end, output to /dev/null),
prints claimed and measured seconds and their ratio, and exits 1 if any ratio is outside
[1/2, 2] (for a bound, "under a second", only above 2). --quick leaves out the runs the notes say take more than 60 s. Run it on a quiet
machine: a loaded one measures the load.
"""

import subprocess
import sys
import tempfile
import time

args = [a for a in sys.argv[1:] if not a.startswith("--")]
BIN = args[0] if args else "target/release/twistcar"
QUICK = "--quick" in sys.argv

POINT = "alpha=3/11,beta=5/13,v0=7/4"
SLEIGH = "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1"
IRRATIONAL = "alpha=1/4,beta=2/3,ib=1/2,mu=1/2,jf=1/3,v0=2"  # twistcar-inertia's rates irrational there

# (the note's kind, what it claims, seconds claimed, the command line)
CLAIMS = [
    ("Angle", "order 24 about 0.8 s", 0.8, "expand --input angle --phi0 0 --order 24"),
    ("Angle", "order 30 about 2.5 s", 2.5, "expand --input angle --phi0 0 --order 30"),
    ("Angle", "order 40 about 12 s", 12, "expand --input angle --phi0 0 --order 40"),
    ("AngleAtParameters", "order 36 about 0.1 s", 0.1, f"expand --input angle --phi0 0 --order 36 --at {POINT}"),
    ("AngleAtParameters", "order 40 about 0.12 s", 0.12, f"expand --input angle --phi0 0 --order 40 --at {POINT}"),
    ("TorqueSteady", "order 6 about 0.8 s", 0.8, "expand --input torque --mode steady --order 6"),
    ("TorqueSteady", "order 7 about 3 s", 3, "expand --input torque --mode steady --order 7"),
    ("TorqueSteady", "order 8 about 8 s", 8, "expand --input torque --mode steady --order 8"),
    ("TorqueFull", "order 5 about 15 s", 15, "expand --input torque --mode full --order 5"),
    ("TorqueFull", "order 6 about a minute", 60, "expand --input torque --mode full --order 6"),
    ("TorqueAtPoint", "steady order 10 about 0.04 s", 0.04, f"expand --input torque --mode steady --order 10 --at {POINT}"),
    ("TorqueAtPoint", "steady order 12 about 0.06 s", 0.06, f"expand --input torque --mode steady --order 12 --at {POINT}"),
    ("TorqueAtPoint", "full order 8 about 0.2 s", 0.2, f"expand --input torque --mode full --order 8 --at {POINT}"),
    ("TorqueAtPoint", "full order 10 about 0.8 s", 0.8, f"expand --input torque --mode full --order 10 --at {POINT}"),
    ("TorqueAtPoint", "full order 12 about 4 s", 4, f"expand --input torque --mode full --order 12 --at {POINT}"),
    ("GeneralSymbolicTwoMomenta", "order 3 under a second (bound)", 1, "expand --model sleigh-oscillator --order 3"),
    ("GeneralSymbolicTwoMomenta", "order 4 about 1.5 s", 1.5, "expand --model sleigh-oscillator --order 4"),
    ("GeneralSymbolicTwoMomenta", "order 5 about a minute", 60, "expand --model sleigh-oscillator --order 5"),
    ("GeneralSymbolicTwoMomenta", "at a point in under a second (bound)", 1, f"expand --model sleigh-oscillator --order 8 --at {SLEIGH}"),
    ("TwoMomentaCode", "order 3 about 0.5 s through codegen", 0.5,
     f"codegen --model sleigh-oscillator --order 3 --lang rust --out {tempfile.mkdtemp()}"),
    ("GeneralTorqueSymbolic", "the sleigh's order 3 about 0.6 s", 0.6,
     "expand --model sleigh-oscillator --input torque --order 3"),
    ("GeneralTorqueSymbolic", "order 4 about 10 s", 10, "expand --model sleigh-oscillator --input torque --order 4"),
    ("GeneralTransientFreeSymbolic", "order 2 takes under a second (bound)", 1,
     "expand --model twistcar-inertia --input torque --order 2"),
    ("GeneralTorqueAtPoint", "the sleigh's order 6 about 0.08 s", 0.08,
     f"expand --model sleigh-oscillator --input torque --order 6 --at {SLEIGH}"),
    ("GeneralTorqueAtPoint", "order 8 about 0.25 s", 0.25,
     f"expand --model sleigh-oscillator --input torque --order 8 --at {SLEIGH}"),
    ("GeneralTorqueAtPoint", "order 10 about 1 s", 1,
     f"expand --model sleigh-oscillator --input torque --order 10 --at {SLEIGH}"),
    ("GeneralTorqueAtPoint", "in Q(sqrt(D)): the inertia twistcar's order 6 about 0.3 s", 0.3,
     f"expand --model twistcar-inertia --input torque --mode full --order 6 --at {IRRATIONAL}"),
    ("GeneralTorqueAtPoint", "in Q(sqrt(D)): order 8 about 2 s", 2,
     f"expand --model twistcar-inertia --input torque --mode full --order 8 --at {IRRATIONAL}"),
    ("SymbolicAngle", "order 6 about 0.6 s", 0.6, "expand --phi0 symbolic --order 6"),
    ("SymbolicAngle", "order 8 about 3 s", 3, "expand --phi0 symbolic --order 8"),
]

bad = 0
for kind, claim, seconds, command in CLAIMS:
    if QUICK and seconds > 60:
        print(f"{kind:30s} {claim:36s} (left out: --quick)")
        continue
    start = time.perf_counter()
    done = subprocess.run([BIN, *command.split()], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    measured = time.perf_counter() - start
    ratio = measured / seconds
    bound = "(bound)" in claim
    ok = done.returncode == 0 and (bound or 0.5 <= ratio) and ratio <= 2
    bad += not ok
    status = "ok" if ok else ("FAILED: " + done.stderr.strip()[:80] if done.returncode else "OUTSIDE 2x")
    print(f"{kind:30s} {claim:36s} measured {measured:8.2f} s  ratio {ratio:5.2f}  {status}", flush=True)
sys.exit(1 if bad else 0)
