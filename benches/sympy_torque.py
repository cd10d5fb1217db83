#!/usr/bin/env python3
"""Baseline for benches/torque.rs: the steady torque expansion in SymPy (not run by CI).

A first version that let `sp.series` expand the substituted right-hand sides did not finish order 2
in 25 minutes; this one Taylor-expands each model function in x = phi first (as the engine does)
and substitutes the eps-polynomials afterwards, by truncated series products; products of
sin t, cos t are turned into harmonics (TR8) before dsolve, as the engine's Poisson series do.

    cargo build --release && pip install sympy && python3 benches/sympy_torque.py 2 3 4

The same derived equations: f_*, g_*, h_u, w_v, w_u come from `twistcar reduce --format json`,
so only the expansion is compared. tau = eps sin t about phi0 = 0, v(0) = v0, u_0 = 0. At each
order the forcing is the eps^k coefficient of the right sides with the lower orders substituted;
(u_k, phi_k) is the particular solution (dsolve, undetermined coefficients, constants set to 0)
of phi'' - a phi' - b c phi = c r_u + r_x' - a r_x with u = (phi' - r_x)/c, and v_k is integrated
from 0. Prints the time per order N given on the command line.
"""
import json
import subprocess
import sys
import time

import sympy as sp
from sympy.simplify.fu import TR8

alpha, beta, v0, t, eps = sp.symbols("alpha beta v0 t eps")
c, s = sp.symbols("cos_phi sin_phi")
V, U, TAU = sp.symbols("v u tau")

table = json.loads(
    subprocess.run(["./target/release/twistcar", "reduce", "--format", "json"], capture_output=True, check=True, text=True).stdout
)
names = {"alpha": alpha, "beta": beta, "v0": v0, "cos_phi": c, "sin_phi": s}


def fn(name):
    return sp.sympify(table["functions"][name].replace("^", "**"), locals=names)


x = sp.Symbol("x")
ORDERS = [int(a) for a in sys.argv[1:] if a.isdigit()] or [2, 3]
ORDER = max(ORDERS)


def by_harmonics(e):
    """Collect e by its t^j sin/cos(n t) parts and bring each coefficient to lowest terms: the
    engine's normal form (cancel on the whole expression expands it into one huge fraction)."""
    groups = {}
    for term in sp.Add.make_args(sp.expand(e)):
        coeff, part = term.as_independent(t, as_Add=False)
        groups[part] = groups.get(part, 0) + coeff
    return sp.Add(*[sp.cancel(c) * part for part, c in groups.items()])


# --tidy=harmonics|simplify|cancel|none: how each order's result is tidied before the next uses it.
TIDY = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--tidy=")), "harmonics")
tidy = {"harmonics": by_harmonics, "simplify": sp.simplify, "cancel": sp.cancel, "none": sp.expand}[TIDY]


def taylor(name):
    """Taylor polynomial in x = phi of a model function, through x^ORDER."""
    f = fn(name).subs({c: sp.cos(x), s: sp.sin(x)})
    return sp.expand(sp.series(f, x, 0, ORDER + 1).removeO())


vdot = taylor("f_v") * V**2 + taylor("f_u") * U**2 + taylor("f_uv") * U * V + taylor("f_tau") * TAU
udot = taylor("g_v") * V**2 + taylor("g_u") * U**2 + taylor("g_uv") * U * V + taylor("g_tau") * TAU
xdot = taylor("h_u") * U


def mul(a, b, k):
    """Product of two eps-series (coefficient lists), truncated after eps^k."""
    return [sp.expand(sum(a[i] * b[n - i] for i in range(n + 1) if i < len(a) and n - i < len(b))) for n in range(k + 1)]


def coeff(expr, k, xs, us, vs):
    """The eps^k coefficient of expr (a polynomial in x, u, v, tau) with x, u, v the series so far
    (order k set to 0: it is the unknown), by truncated series arithmetic rather than expanding
    the substituted expression whole."""
    series = {
        x: xs + [0] * (k + 1 - len(xs)),
        U: us + [0] * (k + 1 - len(us)),
        V: vs + [0] * (k + 1 - len(vs)),
        TAU: [0, sp.sin(t)] + [0] * (k - 1),
    }
    powers = {}

    def power(var, n):
        if (var, n) not in powers:
            powers[(var, n)] = [1] + [0] * k if n == 0 else mul(power(var, n - 1), series[var], k)
        return powers[(var, n)]

    total = 0
    for (i, j, l, m), c in sp.Poly(expr, x, U, V, TAU).terms():
        term = [c]
        for var, n in ((x, i), (U, j), (V, l), (TAU, m)):
            if n:
                term = mul(term, power(var, n), k)
        total += term[k] if k < len(term) else 0
    return sp.expand(TR8(sp.expand(total)))


def note(what, since):
    """Progress on stderr: long runs should say where they are."""
    print(f"  {what} after {time.perf_counter() - since:.1f} s", file=sys.stderr, flush=True)


def expand(order):
    a = tidy(sp.diff(udot, U).subs({U: 0, V: v0, x: 0, TAU: 0}))
    b = tidy(sp.diff(udot, x).subs({U: 0, V: v0, x: 0, TAU: 0}))
    cc = tidy(sp.diff(xdot, U).subs({U: 0, V: v0, x: 0}))
    xs, us, vs = [sp.Integer(0)], [sp.Integer(0)], [v0]
    f = sp.Function("f")
    for k in range(1, order + 1):
        xs.append(sp.Integer(0))
        us.append(sp.Integer(0))
        vs.append(sp.Integer(0))
        step = time.perf_counter()
        ru, rx = coeff(udot, k, xs, us, vs), coeff(xdot, k, xs, us, vs)
        note(f"order {k}: forcing", step)
        rhs = sp.expand(cc * ru + sp.diff(rx, t) - a * rx)
        if rhs == 0:  # odd orders only are forced (eps -> -eps symmetry); dsolve rejects a homogeneous ODE here
            xk = sp.Integer(0)
        else:
            sol = sp.dsolve(sp.Eq(f(t).diff(t, 2) - a * f(t).diff(t) - b * cc * f(t), rhs), f(t),
                            hint="nth_linear_constant_coeff_undetermined_coefficients")
            xk = sol.rhs.subs({sym: 0 for sym in sol.rhs.free_symbols if sym.name.startswith("C")})
        note(f"order {k}: dsolve", step)
        xk = tidy(xk)
        uk = tidy((sp.diff(xk, t) - rx) / cc)
        xs[k], us[k] = xk, uk
        rate = coeff(vdot, k, xs, us, vs)
        vs[k] = tidy(sp.integrate(rate, (t, 0, t)))
        note(f"order {k}: done", step)
    return xs, us, vs


for n in ORDERS:
    start = time.perf_counter()
    expand(n)
    print(f"sympy steady torque expansion to order {n} (tidy={TIDY}): {time.perf_counter() - start:.2f} s", flush=True)
