#!/usr/bin/env python3
"""Baseline for benches/expansion.rs: the same steering-angle expansion in SymPy (not run by CI).

    cargo build --release && pip install sympy && python3 benches/sympy_expansion.py 4

It expands the same derived equations: F, G and h_u come from `twistcar reduce --format json`, so
only the expansion is compared. phi = eps sin t (phi0 = 0), v(0) = v0; v_k from dv_k/dt = [F v + G]_k.
Prints the time per order N given on the command line.
"""
import json
import subprocess
import sys
import time

import sympy as sp

alpha, beta, v0, t, eps = sp.symbols("alpha beta v0 t eps")
c, s, pd, pdd = sp.symbols("cos_phi sin_phi phidot phiddot")

table = json.loads(subprocess.run(["./target/release/twistcar", "reduce", "--format", "json"], capture_output=True, check=True, text=True).stdout)
names = {"alpha": alpha, "beta": beta, "v0": v0, "cos_phi": c, "sin_phi": s, "phidot": pd, "phiddot": pdd}
F = sp.sympify(table["functions"]["F"].replace("^", "**"), locals=names)
G = sp.sympify(table["functions"]["G"].replace("^", "**"), locals=names)


def expand(order):
    phi = eps * sp.sin(t)
    subs = {c: sp.cos(phi), s: sp.sin(phi), pd: sp.diff(phi, t), pdd: sp.diff(phi, t, 2)}
    Fs = sp.series(F.subs(subs), eps, 0, order + 1).removeO()
    Gs = sp.series(G.subs(subs), eps, 0, order + 1).removeO()
    Fk = [sp.expand(Fs.coeff(eps, k)) for k in range(order + 1)]
    Gk = [sp.expand(Gs.coeff(eps, k)) for k in range(order + 1)]
    v = [v0]
    for k in range(1, order + 1):
        rate = Gk[k] + sum(Fk[i] * v[k - i] for i in range(1, k + 1))
        rate = sp.expand(sp.expand_trig(rate))
        vk = sp.integrate(rate, (t, 0, t))
        v.append(sp.simplify(vk))
    return v


for n in [int(a) for a in sys.argv[1:]] or [2, 4]:
    start = time.perf_counter()
    v = expand(n)
    print(f"sympy expansion of v to order {n}: {time.perf_counter() - start:.2f} s")
