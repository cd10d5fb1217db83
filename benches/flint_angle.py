#!/usr/bin/env python3
"""Baseline for issue 32: the steering-angle expansion of the reduced speed v on FLINT (not run
by CI), checked equal to the engine's output coefficient for coefficient and timed beside it.

    cargo build --release && pip install python-flint && python3 benches/flint_angle.py 12 16 24

The same algorithm as the engine's paper route and benches/sympy_expansion.py: dv/dt = F v + G with
phi = eps sin t (phi0 = 0), v(0) = v0, F and G from `twistcar reduce --format json` (only the
expansion is compared, not the reduction). Coefficients are quotients of python-flint's
`fmpq_mpoly` in (alpha, beta, v0), cancelled by their gcd in every sum (see `Frac`); the series
in t are Poisson series (t^j cos nt, t^j sin nt) multiplied by product-to-sum and integrated from
0 in closed form. For each order N it
prints the FLINT expansion's time (in process, after the import), the engine's whole
`twistcar expand --input angle --phi0 0 --order N --format json` process, and whether every
coefficient of v agrees.
"""
import ast
import json
import subprocess
import sys
import time
from fractions import Fraction

import flint

BIN = "./target/release/twistcar"
CTX = flint.fmpq_mpoly_ctx.get(("alpha", "beta", "v0"), "lex")
ALPHA, BETA, V0 = CTX.gens()
ONE = CTX.from_dict({(0, 0, 0): 1})
ZERO = CTX.from_dict({})


class Frac:
    """n/d, brought to lowest terms (gcd-cancelled, the denominator's leading coefficient 1)
    where it is a sum: products and rational multiples are left uncancelled until they are added
    (the fastest of the variants tried: cancelling every product is 1.5x slower at order 24,
    leaving sums of equal denominators uncancelled lets them grow, 1.6x slower)."""

    __slots__ = ("n", "d")

    def __init__(self, n, d=None, cancel=True):
        d = ONE if d is None else d
        if not cancel:
            self.n, self.d = n, d
            return
        g = n.gcd(d)
        if g != ONE:
            n, d = n / g, d / g
        lc = d.leading_coefficient()
        if lc != 1:
            n, d = n / lc, d / lc
        self.n, self.d = n, d

    def is_zero(self):
        return self.n == ZERO

    def __add__(self, o):
        if not isinstance(o, Frac):
            return NotImplemented
        if self.d == o.d:
            return Frac(self.n + o.n, self.d)
        return Frac(self.n * o.d + o.n * self.d, self.d * o.d)

    def __neg__(self):
        r = Frac.__new__(Frac)
        r.n, r.d = -self.n, self.d
        return r

    def __sub__(self, o):
        if not isinstance(o, Frac):
            return NotImplemented
        return self + (-o)

    def __mul__(self, o):
        if not isinstance(o, Frac):
            return NotImplemented
        return Frac(self.n * o.n, self.d * o.d, cancel=False)

    def scale(self, q):
        """Times a rational number."""
        return Frac(self.n * flint.fmpq(q.numerator, q.denominator), self.d, cancel=False)

    def inverse(self):
        return Frac(self.d, self.n)

    def __eq__(self, o):
        return self.n * o.d == o.n * self.d


def const(q):
    return Frac(CTX.from_dict({(0, 0, 0): flint.fmpq(q.numerator, q.denominator)}))


# A Poisson series: {(j, trig, n): Frac}, trig "c" or "s", sin with n = 0 left out.
def p_add(a, b, sign=1):
    out = dict(a)
    for k, c in b.items():
        c = c if sign == 1 else -c
        if k in out:
            s = out[k] + c
            if s.is_zero():
                del out[k]
            else:
                out[k] = s
        else:
            out[k] = c
    return out


def p_add_term(out, key, c):
    j, trig, n = key
    if n < 0:
        n = -n
        if trig == "s":
            c = -c
    if trig == "s" and n == 0:
        return
    key = (j, trig, n)
    if key in out:
        s = out[key] + c
        if s.is_zero():
            del out[key]
        else:
            out[key] = s
    elif not c.is_zero():
        out[key] = c


HALF = Fraction(1, 2)


def p_mul(a, b):
    out = {}
    for (j, t1, n), c1 in a.items():
        for (k, t2, m), c2 in b.items():
            c = (c1 * c2).scale(HALF)
            jk = j + k
            if t1 == "c" and t2 == "c":
                p_add_term(out, (jk, "c", n - m), c)
                p_add_term(out, (jk, "c", n + m), c)
            elif t1 == "s" and t2 == "s":
                p_add_term(out, (jk, "c", n - m), c)
                p_add_term(out, (jk, "c", n + m), -c)
            elif t1 == "s":  # sin n cos m
                p_add_term(out, (jk, "s", n + m), c)
                p_add_term(out, (jk, "s", n - m), c)
            else:  # cos n sin m
                p_add_term(out, (jk, "s", n + m), c)
                p_add_term(out, (jk, "s", n - m), -c)
    return out


def p_scale(a, c):
    return {k: v * c for k, v in a.items()}


_antiderivatives = {}


def antiderivative(j, trig, n):
    """The integral from 0 to t of tau^j trig(n tau) as {key: Fraction}."""
    key = (j, trig, n)
    if key in _antiderivatives:
        return _antiderivatives[key]
    out = {}

    def add(k, q):
        if q:
            out[k] = out.get(k, 0) + q
            if out[k] == 0:
                del out[k]

    if trig == "c" and n == 0:
        add((j + 1, "c", 0), Fraction(1, j + 1))
    elif trig == "c":
        add((j, "s", n), Fraction(1, n))
        if j > 0:
            for k, q in antiderivative(j - 1, "s", n).items():
                add(k, -Fraction(j, n) * q)
    else:
        add((j, "c", n), -Fraction(1, n))
        if j == 0:
            add((0, "c", 0), Fraction(1, n))
        else:
            for k, q in antiderivative(j - 1, "c", n).items():
                add(k, Fraction(j, n) * q)
    _antiderivatives[key] = out
    return out


def p_integrate(a):
    out = {}
    for (j, trig, n), c in a.items():
        for k, q in antiderivative(j, trig, n).items():
            p_add_term(out, k, c.scale(q))
    return out


class Eps:
    """A truncated series in eps of Poisson series: parts[k] the eps^k part."""

    order = 0

    def __init__(self, parts):
        self.parts = (parts + [{}] * (Eps.order + 1))[: Eps.order + 1]

    @staticmethod
    def constant(c):
        return Eps([{(0, "c", 0): c}] if not c.is_zero() else [])

    def __add__(self, o):
        o = lift(o)
        return Eps([p_add(a, b) for a, b in zip(self.parts, o.parts)])

    __radd__ = __add__

    def __neg__(self):
        return Eps([{k: -c for k, c in a.items()} for a in self.parts])

    def __sub__(self, o):
        return self + (-lift(o))

    def __rsub__(self, o):
        return lift(o) + (-self)

    def __mul__(self, o):
        o = lift(o)
        out = [{} for _ in range(Eps.order + 1)]
        for i, a in enumerate(self.parts):
            if not a:
                continue
            for k, b in enumerate(o.parts[: Eps.order + 1 - i]):
                if b:
                    out[i + k] = p_add(out[i + k], p_mul(a, b))
        return Eps(out)

    __rmul__ = __mul__

    def inverse(self):
        # a0 must be a constant (no t): 1/(a0 + r) = (1/a0) sum (-r/a0)^k.
        a0 = self.parts[0]
        assert list(a0) == [(0, "c", 0)], "the eps^0 part must be a constant"
        inv = a0[(0, "c", 0)].inverse()
        rest = Eps([{}] + self.parts[1:]) * Eps.constant(-inv)
        out, power = Eps.constant(ONE_F), Eps.constant(ONE_F)
        for _ in range(Eps.order):
            power = power * rest
            out = out + power
        return out * Eps.constant(inv)

    def __truediv__(self, o):
        return self * lift(o).inverse()

    def __pow__(self, e):
        out = Eps.constant(ONE_F)
        for _ in range(e):
            out = out * self
        return out


ONE_F = Frac(ONE)


def lift(x):
    if isinstance(x, Eps):
        return x
    if isinstance(x, Frac):
        return Eps.constant(x)
    return Eps.constant(const(Fraction(x)))


def evaluate(text, names):
    """The expression `text` (the engine's syntax) with `names` bound, over Eps or Frac."""

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.BinOp):
            a, b = ev(node.left), ev(node.right)
            if isinstance(node.op, ast.Add):
                return a + b
            if isinstance(node.op, ast.Sub):
                return a - b
            if isinstance(node.op, ast.Mult):
                return a * b
            if isinstance(node.op, ast.Div):
                if isinstance(a, Frac) and isinstance(b, Frac):
                    return a * b.inverse()
                return lift(a) / b
            if isinstance(node.op, ast.Pow):
                e = int(node.right.value)
                out = a
                for _ in range(e - 1):
                    out = out * a
                return out
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -ev(node.operand)
        if isinstance(node, ast.Constant):
            return const(Fraction(node.value))
        if isinstance(node, ast.Name):
            return names[node.id]
        raise ValueError(ast.dump(node))

    return ev(ast.parse(text.replace("^", "**"), mode="eval"))


def expand_v(order, F_text, G_text):
    Eps.order = order
    sin1 = {(0, "s", 1): ONE_F}
    cos1 = {(0, "c", 1): ONE_F}
    # cos(eps sin t), sin(eps sin t) by their Taylor series; phidot = eps cos t, phiddot = -eps sin t.
    cos_phi, sin_phi = [{} for _ in range(order + 1)], [{} for _ in range(order + 1)]
    power, fact = {(0, "c", 0): ONE_F}, 1
    for k in range(order + 1):
        if k > 0:
            power, fact = p_mul(power, sin1), fact * k
        sign = Fraction((-1) ** (k // 2), fact)
        (cos_phi if k % 2 == 0 else sin_phi)[k] = p_scale(power, const(sign))
    phidot = [{}, cos1]
    phiddot = [{}, {(0, "s", 1): -ONE_F}]
    names = {"alpha": Frac(ALPHA), "beta": Frac(BETA), "v0": Frac(V0), "cos_phi": Eps(cos_phi),
             "sin_phi": Eps(sin_phi), "phidot": Eps(phidot), "phiddot": Eps(phiddot)}
    F, G = evaluate(F_text, names), evaluate(G_text, names)
    F, G = lift(F), lift(G)
    v = [{(0, "c", 0): Frac(V0)}]
    for k in range(1, order + 1):
        rate = dict(G.parts[k])
        for i in range(1, k + 1):
            if F.parts[i] and v[k - i]:
                rate = p_add(rate, p_mul(F.parts[i], v[k - i]))
        v.append(p_integrate(rate))
    return v


def engine_v(order):
    start = time.perf_counter()
    out = subprocess.run([BIN, "expand", "--input", "angle", "--phi0", "0", "--order", str(order), "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    took = time.perf_counter() - start
    names = {"alpha": Frac(ALPHA), "beta": Frac(BETA), "v0": Frac(V0)}
    terms = {}
    for term in json.loads(out)["series"]["v"]:
        key = (term["eps"], term["t"], "c" if term["trig"] == "cos" else "s", term["harmonic"])
        terms[key] = evaluate(term["coeff"], names)
    return terms, took


def main():
    table = json.loads(subprocess.run([BIN, "reduce", "--format", "json"], capture_output=True, check=True,
                                      text=True).stdout)
    F_text, G_text = table["functions"]["F"], table["functions"]["G"]
    for order in [int(a) for a in sys.argv[1:]] or [8, 12]:
        _antiderivatives.clear()
        start = time.perf_counter()
        v = expand_v(order, F_text, G_text)
        flint_time = time.perf_counter() - start
        engine, engine_time = engine_v(order)
        ours = {(k, j, trig, n): c for k, part in enumerate(v) for (j, trig, n), c in part.items()}
        same = ours.keys() == engine.keys() and all(ours[key] == engine[key] for key in ours)
        print(f"order {order}: FLINT port {flint_time:.3f} s (in process), engine {engine_time:.3f} s (whole process), "
              f"engine/FLINT {engine_time / flint_time:.2f}; {len(ours)} terms of v, "
              f"{'every coefficient equal' if same else 'DIFFERENT'}")
        if not same:
            missing = set(ours) ^ set(engine)
            print("  keys only on one side:", sorted(missing)[:10])
            sys.exit(1)


if __name__ == "__main__":
    main()
