#!/usr/bin/env python3
"""Baseline for benches/algebra.rs: the same operations in SymPy (not run by CI).

    pip install sympy && python3 benches/sympy_baseline.py

Prints the median of repeated timings for each operation.
"""
import statistics
import time

import sympy as sp
from sympy import Rational, Poly, cancel, symbols
from sympy.simplify.fu import TR8

alpha, beta, v0, s = symbols("alpha beta v0 s")
gens3 = (alpha, beta, v0)
gens4 = (alpha, beta, v0, s)


def P(expr, gens):
    return Poly(sp.expand(expr), *gens, domain="QQ")


def timeit(label, fn, min_time=2.0):
    fn()
    times = []
    start = time.perf_counter()
    while time.perf_counter() - start < min_time or len(times) < 5:
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    print(f"{label:24s} median {statistics.median(times) * 1e3:10.3f} ms  ({len(times)} runs)")


f = P((1 + alpha + beta + v0) ** 6, gens3)
g1 = P((alpha - 2 * beta + 3 * v0 - 1) ** 4 * (alpha * beta - v0 + 2), gens3)
g2 = P((beta + v0**2 - alpha + 5) ** 3 * (alpha**2 + beta**2 + 1), gens3)
f4 = P((1 + alpha + beta + v0 + s) ** 5, gens4)
h1 = P((alpha - beta + 2 * s - 3) ** 5, gens4)
h2 = P((v0 + s**2 - alpha * beta + 1) ** 3, gens4)
m3 = (P((1 + alpha + 2 * beta + 3 * v0) ** 10, gens3), P((1 - alpha + beta - v0) ** 10, gens3))
m4 = (P((1 + alpha + beta + v0 + s) ** 6, gens4), P((2 - alpha + beta - v0 + 3 * s) ** 6, gens4))
a3, b3 = f * g1, f * g2
a4, b4 = f4 * h1, f4 * h2
r1 = alpha * beta * (alpha + beta) / (2 * (1 - alpha) ** 3 * (alpha**2 + beta**2 + 1)) + v0 / (alpha * beta**2)
r2 = (beta**2 + alpha) * (v0**2 + 1) / (4 * (1 - alpha) ** 4 * (beta**2 + 1)) - v0**2 / ((1 - alpha) * alpha**2)
r1, r2 = cancel(r1), cancel(r2)

print(f"sympy {sp.__version__}")
timeit("mul_3var_deg10x10", lambda: m3[0] * m3[1])
timeit("mul_4var_deg6x6", lambda: m4[0] * m4[1])
timeit("gcd_3var_deg11", lambda: a3.gcd(b3))
timeit("gcd_4var_deg10", lambda: a4.gcd(b4))
timeit("ratfun_add (cancel)", lambda: cancel(r1 + r2))
timeit("ratfun_mul (cancel)", lambda: cancel(r1 * r2))

t = symbols("t")


def poisson(n, seed):
    # Same coefficients as poisson() in benches/algebra.rs, as a sum of terms.
    terms = []
    for j in range(3):
        for k in range(n):
            c = Rational(((k * 7 + j * 3 + seed) % 23) - 11, (k % 5) + 1)
            terms.append(c * t**j * sp.cos(k * t))
            terms.append(c / 3 * t**j * sp.sin((k + 1) * t))
    return sp.Add(*terms)


pa, pb = poisson(50, 1), poisson(50, 4)
# SymPy has no Poisson-series type: the product is expanded and reduced to the canonical
# t^j cos(n t), t^j sin(n t) basis with product-to-sum rules (TR8), the same work our product does.
timeit("poisson_mul_300x300", lambda: sp.expand(TR8(sp.expand(pa * pb))), min_time=1.0)
