#!/usr/bin/env python3
"""Baseline for benches/torque.rs: the steady torque expansion in SymPy (not run by CI).

A first version that let `sp.series` expand the substituted right-hand sides did not finish order 2
in 25 minutes; this one Taylor-expands each model function in x = phi first (as the engine does)
and substitutes the eps-polynomials afterwards.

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
ORDER = max([int(a) for a in sys.argv[1:]] or [3])


def taylor(name):
    """Taylor polynomial in x = phi of a model function, through x^ORDER."""
    f = fn(name).subs({c: sp.cos(x), s: sp.sin(x)})
    return sp.expand(sp.series(f, x, 0, ORDER + 1).removeO())


vdot = taylor("f_v") * V**2 + taylor("f_u") * U**2 + taylor("f_uv") * U * V + taylor("f_tau") * TAU
udot = taylor("g_v") * V**2 + taylor("g_u") * U**2 + taylor("g_uv") * U * V + taylor("g_tau") * TAU
xdot = taylor("h_u") * U


def coeff(expr, k, xs, us, vs):
    """The eps^k coefficient of expr with x, u, v the truncated series (unknown order k = 0)."""
    sub = {
        x: sum(eps**i * xs[i] for i in range(len(xs))),
        U: sum(eps**i * us[i] for i in range(len(us))),
        V: v0 + sum(eps**i * vs[i] for i in range(1, len(vs))),
        TAU: eps * sp.sin(t),
    }
    e = sp.expand(expr.subs(sub))
    return sp.expand(e.coeff(eps, k))


def expand(order):
    a = sp.simplify(sp.diff(udot, U).subs({U: 0, V: v0, x: 0, TAU: 0}))
    b = sp.simplify(sp.diff(udot, x).subs({U: 0, V: v0, x: 0, TAU: 0}))
    cc = sp.simplify(sp.diff(xdot, U).subs({U: 0, V: v0, x: 0}))
    xs, us, vs = [sp.Integer(0)], [sp.Integer(0)], [v0]
    f = sp.Function("f")
    for k in range(1, order + 1):
        xs.append(sp.Integer(0))
        us.append(sp.Integer(0))
        vs.append(sp.Integer(0))
        ru, rx, rv = coeff(udot, k, xs, us, vs), coeff(xdot, k, xs, us, vs), coeff(vdot, k, xs, us, vs)
        rhs = sp.expand(cc * ru + sp.diff(rx, t) - a * rx)
        sol = sp.dsolve(sp.Eq(f(t).diff(t, 2) - a * f(t).diff(t) - b * cc * f(t), rhs), f(t),
                        hint="nth_linear_constant_coeff_undetermined_coefficients")
        xk = sol.rhs.subs({sym: 0 for sym in sol.rhs.free_symbols if sym.name.startswith("C")})
        xk = sp.simplify(xk)
        uk = sp.simplify((sp.diff(xk, t) - rx) / cc)
        xs[k], us[k] = xk, uk
        rate = coeff(vdot, k, xs, us, vs)
        vs[k] = sp.simplify(sp.integrate(rate, (t, 0, t)))
    return xs, us, vs


for n in [int(a) for a in sys.argv[1:]] or [2, 3]:
    start = time.perf_counter()
    expand(n)
    print(f"sympy steady torque expansion to order {n}: {time.perf_counter() - start:.2f} s", flush=True)
