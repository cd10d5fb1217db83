"""twistcar from Python: exact perturbation series of nonholonomic vehicles, in process.

The engine is the Rust one of the ``twistcar`` command line, linked into this package: every
call here builds the command line's own flags and runs them in this process (the GIL released,
Ctrl-C honoured), so the numbers are the command line's, bit for bit, and its errors arrive as
:class:`TwistcarError` with its one-line message.

Quick start::

    import twistcar
    m = twistcar.Model.load("twistcar")            # a shipped model, or a path to a model file
    e = m.expand(order=4, at={"alpha": "1/5", "beta": "1/2", "v0": 1})
    e.coefficients("vx", 2)                         # exact terms of eps^2 (fractions.Fraction)
    vx = e.evaluate(eps=0.1, t=numpy.linspace(0, 20, 201))["vx"]
    run = m.simulate(t_end=20, eps=0.1, at={"alpha": "1/5", "beta": "1/2"})
    run["vx"]                                       # NumPy arrays by column
"""

from __future__ import annotations

import cmath
import json
import os
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ._twistcar import TwistcarError, __version__
from ._twistcar import model_info as _model_info
from ._twistcar import run as _run
from ._twistcar import shipped as _shipped
from ._twistcar import simulate_columns as _simulate_columns
from ._twistcar import sweep_rows as _sweep_rows_native

__all__ = [
    "Model",
    "Expansion",
    "Term",
    "Surd",
    "Simulation",
    "TwistcarError",
    "SeriesRangeWarning",
    "RANGE_TOLERANCE",
    "shipped_models",
    "sweep",
    "simplify",
    "paper_check",
    "figures",
    "codegen_solutions",
    "run",
    "__version__",
]

class SeriesRangeWarning(RuntimeWarning):
    """A series evaluated where its last order's term is more than RANGE_TOLERANCE of its terms."""


# A series is out of its range where its eps^order term is more than this share of the sum of
# its terms' magnitudes (the sweep's and the generated modules' estimate, twistcar-numeric's).
RANGE_TOLERANCE = 0.1
# False turns off the SeriesRangeWarning Expansion.evaluate gives, once per process.
RANGE_WARNINGS = True
_range_warned = False

Number = Union[int, str, Fraction]
Point = Mapping[str, Number]


def run(*args: str) -> str:
    """Runs ``twistcar ARGS...`` in this process and returns its standard output.

    The escape hatch for what the classes below do not wrap: ``twistcar.run("paper-check")``.
    Raises :class:`TwistcarError` (``str(e)`` the message, ``e.code`` the exit code: 2 for bad
    input, 1 for failed work) where the command line exits with an error.
    """
    return _run([str(a) for a in args])


def shipped_models() -> List[str]:
    """The names of the models shipped with the engine (``Model.load`` takes each)."""
    return list(_shipped())


def _exact(value: Number) -> str:
    """A point value as the engine reads it: an exact number's text (``1/5``, ``0.2``, ``3``)."""
    if isinstance(value, bool):
        raise TypeError(f"{value!r} is not a number")
    if isinstance(value, (int, Fraction)):
        return str(value)
    if isinstance(value, float):
        # Its shortest decimal text: 0.2 is 1/5, not the double nearest it (as `sweep` reads grids).
        return repr(value)
    if isinstance(value, str):
        return value.strip()
    raise TypeError(f"{value!r} is not a number: give an int, a Fraction, a float or a text such as '1/5'")


def _point_flag(point: Point) -> str:
    return ",".join(f"{name}={_exact(v)}" for name, v in point.items())


def _fraction_or_text(text: str) -> Union[Fraction, str]:
    """An exact coefficient: a Fraction where it is a number, else its rational function's text."""
    try:
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        return text


def _sympy_reader(named: Dict[str, Any]) -> Any:
    """A reader of the engine's expression texts into SymPy: every name a symbol (beta, gamma
    are SymPy functions by default), but those `named` gives an expression of their own."""
    import sympy

    symbols: Dict[str, Any] = {"eps": sympy.Symbol("eps"), "t": sympy.Symbol("t")}

    def read(text: str) -> Any:
        for name in re.findall(r"[A-Za-z_][A-Za-z_0-9]*", text):
            symbols.setdefault(name, named.get(name, sympy.Symbol(name)))
        return sympy.parse_expr(text.replace("^", "**"), local_dict=symbols)

    return read


@dataclass(frozen=True)
class Surd:
    """An exact number ``p + q*sqrt(d)`` of the field Q(sqrt(d)), d a rational that is no
    square: the coefficients and rates of a full expansion at a point whose transient rates are
    irrational (the JSON's ``sqrt_discriminant``, the symbol ``sqrtD``). ``float(x)`` is its value;
    where d < 0 (complex rates: sqrtD = i*sqrt(-d)) ``complex(x)`` is, and ``float`` refuses."""

    p: Fraction
    q: Fraction
    d: Fraction

    def __float__(self) -> float:
        if self.d < 0 and self.q:
            raise TypeError(f"{self} is complex (sqrtD = i*sqrt({-self.d})): use complex()")
        return float(self.p) + float(self.q) * float(self.d) ** 0.5

    def __complex__(self) -> complex:
        return complex(self.p) + complex(self.q) * cmath.sqrt(float(self.d))

    def conjugate(self) -> "Surd":
        """``p - q*sqrt(d)``: the term of the other rate of the pair."""
        return Surd(self.p, -self.q, self.d)

    def __str__(self) -> str:
        return f"{self.p} + {self.q}*sqrtD" if self.q else str(self.p)


def _surd_or_text(text: str, d: Fraction) -> Union[Fraction, Surd, str]:
    """An exact coefficient or rate in Q(sqrt(d)): "a*sqrtD + b" (the engine's form at a
    point) as a Surd, a plain number as a Fraction, anything else as its text."""
    plain = _fraction_or_text(text)
    if not isinstance(plain, str):
        return plain
    p = q = Fraction(0)
    for term in re.findall(r"[+-]?[^+-]+", text.replace(" ", "")):
        sign, body = (-1 if term.startswith("-") else 1), term.lstrip("+-")
        try:
            if body.endswith("sqrtD"):
                q += sign * Fraction(body[: -len("sqrtD")].rstrip("*") or "1")
            else:
                p += sign * Fraction(body)
        except (ValueError, ZeroDivisionError):
            return text
    return Surd(p, q, d)


@dataclass(frozen=True)
class Term:
    """One term ``coeff * eps**eps_power * t**t_power * trig(harmonic*t) * exp(rate*t)``.

    ``coeff`` and ``rate`` are exact: Fractions at a point (:class:`Surd` where the point's
    transient rates are irrational), rational-function texts otherwise.
    """

    coeff: Union[Fraction, "Surd", str]
    eps_power: int
    t_power: int
    harmonic: int
    trig: str
    rate: Union[Fraction, "Surd", str] = Fraction(0)

    @classmethod
    def _of(cls, d: Mapping[str, Any], sqrt_of: Optional[Fraction] = None) -> "Term":
        exact = _fraction_or_text if sqrt_of is None else (lambda text: _surd_or_text(text, sqrt_of))
        return cls(
            coeff=exact(d["coeff"]),
            eps_power=int(d["eps"]),
            t_power=int(d["t"]),
            harmonic=int(d["harmonic"]),
            trig=d["trig"],
            rate=exact(d.get("exp_rate", "0")),
        )


class Expansion:
    """The ε-series of every quantity of one expansion, as the engine computed them exactly.

    Attributes: ``order``, ``model``, ``input`` ("angle" or "torque"), ``at`` (the point, exact,
    or None where symbolic), ``conditions`` (where a symbolic result is singular: a list of
    ``{"denominator_factor", "vanishes"}``), ``quantities`` (the series' names), ``json`` (the
    command line's JSON document, parsed).
    """

    def __init__(self, document: Mapping[str, Any], flags: Sequence[str]):
        self.json: Dict[str, Any] = dict(document)
        self._flags = list(flags)
        self.order: int = int(document["order"])
        self.model: str = document["model"]
        self.input: str = document["input"]
        at = document.get("at")
        self.at: Optional[Dict[str, Fraction]] = None if at is None else {k: Fraction(v) for k, v in at.items()}
        self.conditions: List[Dict[str, str]] = list(document.get("conditions", []))
        self.quantities: List[str] = list(document["series"])
        # Where the point's transient rates are irrational: D, the coefficients in Q(sqrt(D)).
        root = document.get("sqrt_discriminant")
        self.sqrt_of: Optional[Fraction] = None if root is None else Fraction(root["square"])
        # Each quantity's terms are built when first asked for (most callers read a few).
        self._series: Dict[str, List[Term]] = {}

    def __repr__(self) -> str:
        where = "symbolic" if self.at is None else ",".join(f"{k}={v}" for k, v in self.at.items())
        return f"<Expansion of {self.model} ({self.input} input) through eps^{self.order}, {where}>"

    def terms(self, quantity: str) -> List[Term]:
        """Every term of a quantity's series."""
        if quantity not in self._series:
            terms = self.json["series"].get(quantity)
            if terms is None:
                raise KeyError(f"no series {quantity!r}: the series are {', '.join(self.quantities)}")
            self._series[quantity] = [Term._of(t, self.sqrt_of) for t in terms]
        return list(self._series[quantity])

    def coefficients(self, quantity: str, k: int) -> List[Term]:
        """The terms of eps^k in a quantity's series."""
        return [t for t in self.terms(quantity) if t.eps_power == k]

    def evaluate(self, eps: Any, t: Any, quantities: Optional[Iterable[str]] = None) -> Dict[str, np.ndarray]:
        """Each quantity's series through eps^order at (eps, t), broadcast as NumPy broadcasts.

        Needs a point (the coefficients must be numbers): expand with ``at=...``. Where a series'
        eps^order term is more than ``RANGE_TOLERANCE`` of the sum of its terms' magnitudes (the
        series out of its range), a :class:`SeriesRangeWarning` is given, once per process
        (``twistcar.RANGE_WARNINGS = False`` turns it off).
        """
        if self.at is None:
            error = TwistcarError("a symbolic expansion has no values: expand at a point (at={...}) to evaluate it")
            error.code = 2
            raise error
        eps_a, t_a = np.broadcast_arrays(np.asarray(eps, dtype=float), np.asarray(t, dtype=float))
        # Complex rates (D < 0): each term in complex arithmetic, sqrtD = i*sqrt(-D); the terms of a
        # conjugate pair sum to a real value, so each order's part is its real part.
        number = complex if self.sqrt_of is not None and self.sqrt_of < 0 else float
        out: Dict[str, np.ndarray] = {}
        for name in quantities if quantities is not None else self.quantities:
            # Each order's part eps^k c_k(t): their sum, and the range estimate from them.
            parts: Dict[int, np.ndarray] = {}
            for term in self.terms(name):
                value = number(term.coeff) * eps_a**term.eps_power
                if term.t_power:
                    value = value * t_a**term.t_power
                if term.harmonic or term.trig == "sin":
                    trig = np.sin if term.trig == "sin" else np.cos
                    value = value * trig(term.harmonic * t_a)
                if term.rate != 0:
                    value = value * np.exp(number(term.rate) * t_a)
                parts[term.eps_power] = parts.get(term.eps_power, np.zeros(eps_a.shape)) + value
            parts = {k: np.real(v) if number is complex else v for k, v in parts.items()}
            out[name] = sum(parts.values(), np.zeros(eps_a.shape))
            if self.order >= 2 and self.order in parts:
                _check_range(self.model, name, self.order, eps_a, t_a, parts)
        return out

    def to_latex(self) -> str:
        """The series as LaTeX (the command line's ``--format latex``)."""
        return run(*self._flags, "--format", "latex")

    def text(self) -> str:
        """The series as text (the command line's default output)."""
        return run(*self._flags, "--format", "text")

    def to_sympy(self, quantity: str) -> Any:
        """A quantity's series as a SymPy expression in eps, t and the parameters (needs SymPy)."""
        import sympy

        eps, t = sympy.symbols("eps t")
        exact = _sympy_reader({} if self.sqrt_of is None else {"sqrtD": sympy.sqrt(sympy.Rational(
            self.sqrt_of.numerator, self.sqrt_of.denominator))})
        total = sympy.Integer(0)
        for term in self.terms(quantity):
            trig = sympy.sin if term.trig == "sin" else sympy.cos
            total += (
                exact(_text(term.coeff))
                * eps**term.eps_power
                * t**term.t_power
                * trig(term.harmonic * t)
                * sympy.exp(exact(_text(term.rate)) * t)
            )
        return total


def _text(x: Union[Fraction, Surd, str]) -> str:
    """An exact value as the engine writes it (a Surd with the symbol sqrtD)."""
    return f"({x.p}) + ({x.q})*sqrtD" if isinstance(x, Surd) else str(x)


class Simulation(dict):
    """A simulation of the full constrained equations: each sample column as a NumPy array
    (``t``, the pose, the shapes, the velocities, the torques, the constraint residual), and
    ``summary`` (the command line's summary numbers)."""

    summary: Dict[str, Any]


class Model:
    """A vehicle: a shipped model or a model file (docs/models.md), as ``--model`` names it
    (``Model.load``), or the command line's built-in default vehicle (``Model.builtin()``).

    Attributes: ``name``, ``description``, ``parameters``, ``shapes``, ``defaults`` (exact),
    ``domains`` (their texts), ``speed`` (what a point calls the initial speed: ``vx0``, or the
    paper's ``v0`` for a model of its form).
    """

    def __init__(self, reference: Optional[str], info: Mapping[str, Any]):
        # None: the command line's built-in default vehicle (no --model).
        self.reference = reference
        self.name: str = info["name"]
        self.description: str = info["description"]
        self.parameters: List[str] = list(info["parameters"])
        self.shapes: List[str] = list(info["shapes"])
        self.defaults: Dict[str, Fraction] = {k: Fraction(v) for k, v in info["defaults"]}
        self.domains: List[str] = list(info["domains"])
        self.speed: str = info["speed"]

    @classmethod
    def load(cls, model: str = "twistcar") -> "Model":
        """Loads a shipped model by name (``shipped_models()``) or a model file by path."""
        return cls(str(model), _model_info(str(model)))

    @classmethod
    def builtin(cls) -> "Model":
        """The command line's built-in default vehicle, as a command without ``--model`` runs
        it: the paper's twistcar (Chakon & Or 2017) on its own routes. Its series are those of
        ``Model.load("twistcar")``; what differs is what only the paper's vehicle has:
        ``simulate`` integrates the dimensional vehicle (SI units; ``m``, ``l1``, ``l2``, ``l3``,
        ``waveform``, ...), ``verify`` checks against the paper's own simulator (orders to 8, its
        long-time laws), ``analyze`` and ``average`` are the paper's analyses, ``codegen`` names
        its modules as ``crates/solutions`` does, and ``sweep`` takes the axes alpha, beta, v0."""
        return cls(None, _model_info("twistcar"))

    def __repr__(self) -> str:
        which = "built-in " if self.reference is None else ""
        return f"<Model {which}{self.name}: parameters {', '.join(self.parameters)}; shapes {', '.join(self.shapes)}>"

    def _model_flags(self) -> List[str]:
        """``--model REF``, or nothing for the built-in vehicle."""
        return [] if self.reference is None else ["--model", self.reference]

    def reduce(self, format: str = "text") -> Union[str, Dict[str, Any]]:
        """The reduced equations: text, "latex", "markdown", or "json" (parsed)."""
        out = run("reduce", *self._model_flags(), "--format", format)
        return json.loads(out) if format == "json" else out

    def reduce_sympy(self) -> Dict[str, Any]:
        """The reduced equations as SymPy expressions (needs SymPy), by name: the paper form's
        functions (F, G, ..., w_v, w_u) or the general reduction's body velocities and momentum
        rates; cos_s, sin_s become cos(s), sin(s) of each shape s, rates stay symbols (sdot)."""
        import sympy

        document = self.reduce("json")
        trig = {}
        for name, meaning in document.get("variables", {}).items():
            head, _, argument = meaning.partition("(")
            if head in ("cos", "sin") and argument.endswith(")"):
                shape = sympy.Symbol(argument[:-1])
                trig[name] = (sympy.cos if head == "cos" else sympy.sin)(shape)
        exact = _sympy_reader(trig)
        out: Dict[str, Any] = {}
        for key in ("functions", "body", "rates"):
            for name, text in document.get(key, {}).items():
                out[name] = exact(text)
        for key in ("w_v", "w_u"):
            if isinstance(document.get(key), list):
                out[key] = [exact(text) for text in document[key]]
        for key in ("determinant", "pivots"):
            if isinstance(document.get(key), str):
                out[key] = exact(document[key])
        return out

    def expand(
        self,
        order: int,
        at: Optional[Point] = None,
        input: str = "angle",
        mode: Optional[str] = None,
        s0: Optional[Mapping[str, str]] = None,
        gait: Optional[Union[str, Sequence[str]]] = None,
        torque: Optional[Union[str, Sequence[str]]] = None,
        initial: Optional[Mapping[str, str]] = None,
    ) -> Expansion:
        """Expands the motion in the input amplitude eps through eps^order, exactly.

        - ``at``: a parameter point ``{"alpha": "1/5", "vx0": 1}`` (exact values: ints,
          Fractions, texts; floats by their shortest decimal text); names left out stay
          symbolic; None: symbolic in every parameter.
        - ``input``: "angle" (the driven shape prescribed) or "torque" (the torque on it).
        - ``mode``: under torque, "steady" (the transient-free solution) or "full" (with the
          transients from the base state); None: the command line's default.
        - ``s0``: the operating angle of the driven shape, ``{"phi": "pi/2"}`` or "symbolic".
        - ``gait`` / ``torque``: waveforms as the command line writes them, ``"phi = sin(t)"``
          (several for several shapes).
        - ``initial``: free velocities started at exact polynomials in eps,
          ``{"thetadot": "eps/3"}`` (with ``mode="full"``).
        """
        flags = ["expand", *self._problem_flags(at, input, mode, s0, gait, torque), "--order", str(order)]
        if initial:
            flags += ["--initial", ",".join(f"{name}={value}" for name, value in initial.items())]
        document = json.loads(run(*flags, "--format", "json"))
        return Expansion(document, flags)

    def _problem_flags(
        self,
        at: Optional[Point],
        input: str,
        mode: Optional[str],
        s0: Optional[Mapping[str, str]],
        gait: Optional[Union[str, Sequence[str]]],
        torque: Optional[Union[str, Sequence[str]]],
    ) -> List[str]:
        """The flags every expanding command shares (one place: the command line's own names)."""
        flags = [*self._model_flags(), "--input", input]
        if at:
            flags += ["--at", _point_flag(at)]
        if mode is not None:
            flags += ["--mode", mode]
        flags += _s0_flags(s0)
        for flag, waves in (("--gait", gait), ("--torque", torque)):
            for w in [waves] if isinstance(waves, str) else (waves or []):
                flags += [flag, w]
        return flags

    def verify(
        self,
        orders: Optional[Sequence[int]] = (1, 2, 3, 4),
        at: Optional[Union[Point, Sequence[Point]]] = None,
        input: str = "angle",
        mode: Optional[str] = None,
        eps: Optional[Sequence[float]] = None,
        t_end: Optional[float] = None,
        gait: Optional[Union[str, Sequence[str]]] = None,
        torque: Optional[Union[str, Sequence[str]]] = None,
        s0: Optional[Union[str, Mapping[str, str]]] = None,
        svg: Optional[str] = None,
        long_time: bool = True,
    ) -> Dict[str, Any]:
        """The series against the full equations' integration (the command line's ``verify``):
        the errors (``rows``), the fitted error slopes against eps with what each order predicts
        (``fits``, each with ``agrees``), notes. ``at`` one point or a list of points; ``orders``
        None: the command line's default (1-8 on the built-in vehicle's angle route); ``s0`` the
        operating angle; ``svg`` a path for the error plot; ``long_time=False`` skips the
        built-in vehicle's long-time torque checks (``--no-long-time``)."""
        points = [at] if isinstance(at, Mapping) else list(at or [])
        flags = ["verify", *self._problem_flags(None, input, mode, s0, gait, torque)]
        if orders is not None:
            flags += ["--orders", ",".join(str(n) for n in orders)]
        if svg is not None:
            flags += ["--svg", str(svg)]
        if not long_time:
            flags += ["--no-long-time"]
        if points:
            flags += ["--at", ";".join(_point_flag(p) for p in points)]
        if eps is not None:
            flags += ["--eps", ",".join(repr(float(e)) for e in eps)]
        if t_end is not None:
            flags += ["--t-end", repr(float(t_end))]
        return json.loads(run(*flags, "--format", "json"))

    def gait(
        self,
        harmonics: int = 3,
        at: Optional[Point] = None,
        input: str = "angle",
        s0: Optional[Mapping[str, str]] = None,
        objective: str = "forward",
        amplitude: Optional[float] = None,
        order: int = 4,
        search: str = "series",
        evaluations: int = 200,
        eps4: bool = False,
        svg: Optional[str] = None,
    ) -> Dict[str, Any]:
        """The gait of up to ``harmonics`` harmonics that moves the vehicle most at order eps^2
        for its effort (the command line's ``gait``): the exact quadratic form, its maximizers,
        the best gait and its gain over the sine.

        - ``s0``: the first shape's operating angle, e.g. ``{"s1": "pi/2"}``; ``objective``:
          "forward", "turning", "displacement" or "efficiency".
        - ``amplitude``: also the best gait at this finite eps (``["finite_amplitude"]``): the
          simplex search from the eps^2 optimum on the order-``order`` series at the gait
          (``search="series"``) or on the simulation (``"simulation"``), at most ``evaluations``
          steps; the simulation judges, and the series' prediction is given at every order.
        - ``eps4``: also the eps^4 quartic form on the eps^2 optimum's family (it breaks ties);
          ``svg``: a path for the plot of the best gait.
        """
        flags = ["gait", *self._model_flags(), "--harmonics", str(harmonics), "--input", input,
                 "--objective", objective]
        if at:
            flags += ["--at", _point_flag(at)]
        flags += _s0_flags(s0)
        if eps4:
            flags += ["--eps4"]
        if svg is not None:
            flags += ["--svg", str(svg)]
        if amplitude is not None:
            flags += ["--amplitude", repr(float(amplitude)), "--order", str(order), "--search", search,
                      "--evaluations", str(evaluations)]
        return json.loads(run(*flags, "--format", "json"))

    def geometry(
        self,
        s0: Optional[Mapping[str, str]] = None,
        gait: Optional[Union[str, Sequence[str]]] = None,
        at: Optional[Point] = None,
        out: Optional[str] = None,
        eps: float = 0.5,
    ) -> Dict[str, Any]:
        """A principally kinematic vehicle's geometry (the command line's ``geometry``): its local
        connection A(s) (``["connection"][component][shape]``, body velocity = -A(s) times the
        shape rates), its constraint curvature F = dA - [A_1, A_2] (``["curvature"]``) exact in
        the shapes' cosines and sines, and with ``gait`` (one ``"SHAPE = G(t)"`` per shape, about
        the operating point ``s0``, e.g. ``{"s1": "pi/2"}``) the displacement per cycle to eps^2:
        ``["displacement_per_cycle_over_eps2_pi"]`` and ``["mean_velocity_eps2"]`` as exact
        texts (``fractions.Fraction(text)``). ``out``: a directory for sysplotter's pictures (SVG)
        and the sampled values (CSV), the path drawn at amplitude ``eps``."""
        flags = ["geometry", *self._model_flags(), "--eps", repr(float(eps))]
        if at:
            flags += ["--at", _point_flag(at)]
        flags += _s0_flags(s0)
        for g in [gait] if isinstance(gait, str) else (gait or []):
            flags += ["--gait", g]
        if out is not None:
            flags += ["--out", str(out)]
        return json.loads(run(*flags, "--format", "json"))

    def codegen(
        self,
        lang: str,
        out: str,
        order: int = 2,
        at: Optional[Point] = None,
        input: str = "angle",
        mode: Optional[str] = None,
        s0: Optional[Mapping[str, str]] = None,
        gait: Optional[Union[str, Sequence[str]]] = None,
        torque: Optional[Union[str, Sequence[str]]] = None,
    ) -> List[str]:
        """Writes the expansion's coefficient functions as a module in ``lang`` (rust, c,
        python, latex, markdown) into the directory ``out`` (a file whose content is unchanged
        is left untouched); returns the module's path."""
        flags = ["codegen", *self._problem_flags(at, input, mode, s0, gait, torque)]
        flags += ["--lang", lang, "--order", str(order), "--out", str(out)]
        paths = []
        for line in run(*flags).splitlines():
            if line.startswith("wrote "):
                paths.append(line[len("wrote "):].rsplit(" (", 1)[0])
            elif line.startswith("unchanged (left untouched): "):
                names, _, directory = line[len("unchanged (left untouched): "):].rpartition(" in ")
                paths += [f"{directory}/{n.strip()}" for n in names.split(",")]
        return paths

    def simulate(
        self,
        t_end: Optional[float] = None,
        at: Optional[Point] = None,
        input: str = "angle",
        eps: Optional[float] = None,
        gait: Optional[Union[str, Sequence[str]]] = None,
        torque: Optional[Union[str, Sequence[str]]] = None,
        dt: Optional[float] = None,
        times: Optional[Sequence[float]] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        offset: Optional[Union[float, str]] = None,
        waveform: Optional[str] = None,
        omega: Optional[float] = None,
        phase: Optional[float] = None,
        harmonics: Optional[str] = None,
        initial: Optional[Mapping[str, Number]] = None,
        phi_initial: Optional[float] = None,
        phidot_initial: Optional[float] = None,
        max_steps: Optional[int] = None,
        vehicle: Optional[Mapping[str, float]] = None,
    ) -> Simulation:
        """Integrates the full constrained equations (the command line's ``simulate``).

        - ``t_end``: the final time (None: the command line's default, 20).
        - ``at``: the parameters and the initial speed (``vx0``), exact or floats.
        - ``input``: "angle" or "torque"; ``eps`` the input's amplitude (``--amplitude``);
          ``waveform`` ("sine", "triangle", ...), ``omega``, ``phase``, ``harmonics``
          (``"A:N:PSI,..."``) or ``gait``/``torque`` waveforms (``"phi = sin(t)"``).
        - Samples every ``dt`` or at ``times`` (``--at-times``); ``rtol``, ``atol``,
          ``max_steps`` the integrator's.
        - ``offset``: the first shape's operating angle (a number, or ``"pi/2"``,
          ``"atan2(4, 3)"``); ``initial``: free velocities' initial values
          (``{"thetadot": 0.1}``); ``phi_initial``, ``phidot_initial``: the driven shape's under
          torque input.
        - ``vehicle``: on the built-in vehicle (``Model.builtin()``), its dimensional
          parameters and start in SI units: ``m`` (kg), ``l1``, ``l2``, ``l3`` (m), ``xdot0``
          (m/s), ``x0``, ``y0`` (m), ``theta0`` (rad).

        Returns the columns as NumPy arrays (``run["vx"]``; on the built-in vehicle t, x, y,
        theta, phi, their rates, vx, vy, tau and the constraint residual), the summary as
        ``.summary``. The samples cross from the engine as one buffer, bit for bit the
        command line's JSON numbers.
        """
        flags = ["simulate", *self._model_flags(), "--input", input]
        if t_end is not None:
            flags += ["--t-end", repr(float(t_end))]
        if at:
            flags += ["--at", _point_flag(at)]
        for flag, value in (("--amplitude", eps), ("--omega", omega), ("--phase", phase), ("--dt", dt),
                            ("--rtol", rtol), ("--atol", atol), ("--phi-initial", phi_initial),
                            ("--phidot-initial", phidot_initial)):
            if value is not None:
                flags += [flag, repr(float(value))]
        for flag, text in (("--waveform", waveform), ("--harmonics", harmonics)):
            if text is not None:
                flags += [flag, text]
        if max_steps is not None:
            flags += ["--max-steps", str(int(max_steps))]
        for flag, waves in (("--gait", gait), ("--torque", torque)):
            for w in [waves] if isinstance(waves, str) else (waves or []):
                flags += [flag, w]
        if times is not None:
            flags += ["--at-times", ",".join(repr(float(x)) for x in times)]
        if offset is not None:
            flags += ["--offset", offset if isinstance(offset, str) else repr(float(offset))]
        if initial:
            flags += ["--initial", _point_flag(initial)]
        for name, value in (vehicle or {}).items():
            if name not in _VEHICLE_FLAGS:
                raise TypeError(f"vehicle: {name!r} is not one of {', '.join(_VEHICLE_FLAGS)}")
            flags += [f"--{name}", repr(float(value))]
        # The samples come as one buffer of floats, column after column (the JSON's numbers bit
        # for bit, without a conversion per sample); each column is a view into it.
        names, data, rows, document = _simulate_columns([*flags, "--format", "json"])
        table = np.frombuffer(data, dtype=np.float64).reshape(len(names), rows)
        result = Simulation()
        for name, column in zip(names, table):
            result[name] = column
        result.summary = json.loads(document).get("summary", {})
        return result

    def analyze(self, input: str = "angle", order: Optional[int] = None,
                at: Optional[Point] = None) -> Dict[str, Any]:
        """The mean forward acceleration by order, its sign and the best parameters (the command
        line's ``analyze``, parsed JSON); ``at`` a parameter point (models)."""
        flags = ["analyze", *self._model_flags(), "--input", input]
        if order is not None:
            flags += ["--order", str(order)]
        if at:
            flags += ["--at", _point_flag(at)]
        return json.loads(run(*flags, "--format", "json"))

    def average(self, at: Optional[Point] = None, eps: Optional[float] = None, vbar0: Optional[float] = None,
                times: Optional[Sequence[float]] = None) -> Dict[str, Any]:
        """The averaged slow dynamics under torque input (the command line's ``average``, parsed
        JSON): d vbar/dt = eps^2 a(vbar); on the built-in vehicle the paper's (30), (31) and
        long-time laws, and with ``at`` (alpha, beta), ``eps``, ``vbar0`` the vbar(t) table at
        ``times``."""
        flags = ["average", *self._model_flags()]
        if at:
            flags += ["--at", _point_flag(at)]
        for flag, value in (("--eps", eps), ("--vbar0", vbar0)):
            if value is not None:
                flags += [flag, repr(float(value))]
        if times is not None:
            flags += ["--times", ",".join(repr(float(x)) for x in times)]
        return json.loads(run(*flags, "--format", "json"))


# The built-in vehicle's dimensional flags (simulate's ``vehicle``).
_VEHICLE_FLAGS = ("m", "l1", "l2", "l3", "xdot0", "x0", "y0", "theta0")


def _s0_flags(s0: Optional[Union[str, Mapping[str, str]]]) -> List[str]:
    """``--s0 SHAPE=ANGLE`` for each shape given; the text "symbolic" for the first shape's
    operating angle as a symbol (``--phi0 symbolic``)."""
    if isinstance(s0, str):
        return ["--phi0", s0]
    return [f for shape, angle in (s0 or {}).items() for f in ("--s0", f"{shape}={angle}")]


def simplify(expression: str, format: str = "text", at: Optional[Point] = None,
             timeout: Optional[float] = None) -> Union[str, Dict[str, Any]]:
    """A rational expression in lowest terms, factored (the command line's ``simplify``): text,
    "latex", or "json" (parsed: the result, its parts and factors); ``at`` substitutes exact
    values; ``timeout`` in seconds."""
    flags = ["simplify", expression, "--format", format]
    if at:
        flags += ["--at", _point_flag(at)]
    if timeout is not None:
        flags += ["--timeout", repr(float(timeout))]
    out = run(*flags)
    return json.loads(out) if format == "json" else out


def paper_check() -> str:
    """The paper's printed formulas (Chakon & Or 2017, Sections 3.1-3.3) held against the engine,
    differences decided by integration (the command line's ``paper-check``; docs/paper-check.md)."""
    return run("paper-check")


def figures(out: str = "figures") -> List[str]:
    """Writes the paper's Figs. 2-8 as SVG with the CSV behind each into ``out`` (the command
    line's ``figures``); returns the figures' paths."""
    listing = run("figures", "--out", str(out))
    return [line.split("  ", 1)[0] for line in listing.splitlines() if line.split("  ", 1)[0].endswith(".svg")]


def codegen_solutions(check: bool = False, out: Optional[str] = None) -> str:
    """Regenerates the checked-in modules of ``crates/solutions`` in the workspace around the
    current directory (the command line's ``codegen --solutions``; ``out`` another directory
    instead); ``check=True`` only compares, and raises TwistcarError naming a file that drifted.
    Returns the command line's report."""
    flags = ["codegen", "--solutions", *(["--check"] if check else [])]
    if out is not None:
        flags += ["--out", str(out)]
    return run(*flags)


def _check_range(model: str, quantity: str, order: int, eps: np.ndarray, t: np.ndarray,
                 parts: Mapping[int, np.ndarray]) -> None:
    """A SeriesRangeWarning, once per process, where |eps^N c_N| exceeds RANGE_TOLERANCE of
    sum_k |eps^k c_k| (N the order), naming the worst (eps, t)."""
    global _range_warned
    if _range_warned or not RANGE_WARNINGS:
        return
    total = sum((np.abs(p) for p in parts.values()), np.zeros(eps.shape))
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where((total > 0) & np.isfinite(total), np.abs(parts[order]) / total, 0.0)
    if not np.any(fraction > RANGE_TOLERANCE):
        return
    import warnings

    i = int(np.argmax(fraction))
    _range_warned = True
    warnings.warn(
        f"{model}: the series are outside their range at eps = {float(eps.flat[i]):g}, t = {float(t.flat[i]):g}: "
        f"the eps^{order} term of {quantity} is {100 * float(fraction.flat[i]):.0f}% of its terms' sum there (more "
        f"than the {100 * RANGE_TOLERANCE:.0f}% this warns at); use a smaller eps or t, or a higher order (warned "
        "once; twistcar.RANGE_WARNINGS = False turns it off)",
        SeriesRangeWarning,
        stacklevel=3,
    )


def _values_text(values: Any) -> str:
    """An axis as the command line reads it: a text (``"0.1:0.5:5"``, ``"0.1,0.2"``) as given, a
    number or a sequence of numbers as a list of their exact texts."""
    if isinstance(values, str):
        return values
    if np.ndim(values) == 0:
        values = [values]
    return ",".join(_exact(v.item() if isinstance(v, np.generic) else v) for v in values)


def _sweep_rows(flags: Sequence[str], shard: Optional[str] = None) -> Tuple[List[str], bytearray]:
    """One sweep (or one shard of it) as (columns, rows as float64 bytes): what a Dask task runs
    on its worker (bytes travel back cheaply; the numbers are the CSV's)."""
    extra = ["--shard", shard] if shard else []
    return _sweep_rows_native([*flags, *extra])


def _sweep_parquet(flags: Sequence[str], shard: str, path: str) -> int:
    """One shard written as Parquet where it ran; its row count."""
    frame = _table([_sweep_rows(flags, shard)], True)
    frame.to_parquet(path, index=False)
    return len(frame)


def _table(parts: Sequence[Tuple[List[str], bytearray]], as_frame: bool) -> Any:
    """The rows of `parts` (in order; the same columns) as one table: a dict of NumPy arrays,
    or a pandas DataFrame."""
    columns = parts[0][0]
    data = np.frombuffer(b"".join(bytes(rows) for _, rows in parts) if len(parts) > 1 else parts[0][1],
                         dtype=np.float64).reshape(-1, len(columns))
    table = {c: data[:, i].copy() for i, c in enumerate(columns)}
    if not as_frame:
        return table
    import pandas

    return pandas.DataFrame(table, columns=columns)


def sweep(
    model: Union[str, "Model"],
    axes: Optional[Mapping[str, Any]] = None,
    eps: Any = "0.05:0.3:6",
    t: Any = "0:20:201",
    source: str = "series",
    order: int = 4,
    input: str = "angle",
    mode: Optional[str] = None,
    client: Any = None,
    shards: Optional[int] = None,
    progress: Optional[Any] = None,
    as_frame: bool = True,
    parquet: Optional[str] = None,
    s0: Optional[Union[str, Mapping[str, str]]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> Any:
    """A model's motion over a grid of its own parameters, amplitudes and times (the command
    line's ``sweep --model``), on all local cores or on a Dask cluster.

    - ``model``: a Model or its name; ``Model.builtin()`` sweeps the built-in vehicle's
      generated solutions (``twistcar-solutions``) or its simulations over alpha, beta and v0.
    - ``axes``: ``{"mp": [0.1, 0.2], "vx0": "0:1:5"}`` (a parameter not given takes the model's
      default, the speed 1); ``eps``, ``t`` alike. ``s0`` the operating angle; ``rtol``,
      ``atol`` the simulations' tolerances.
    - ``source``: "series" (each point's series expanded exactly there through ``order``) or
      "simulation" (the model file's own simulation at each point and eps, started where the
      series start).
    - ``client``: a ``dask.distributed.Client``: the grid is cut into ``shards`` blocks (default
      four per worker thread), each a task running the engine on a worker (``sweep --shard K/N``),
      gathered in order; the rows are those of one machine's sweep, bit for bit.
      ``progress(done, total)`` is called as shards finish.
    - Returns a pandas DataFrame (``as_frame=False``: a dict of NumPy arrays), columns the
      parameters, the speed, eps, t, vx, vy, theta and the driven shape.
    - ``parquet``: a path: the rows are written as Parquet (pandas with pyarrow) instead, and the
      path is returned. Without a client, one file; with one, a dataset directory of one file per
      shard (``part-00001.parquet``, ...), each written by the worker that ran the shard, so the
      rows never pass through the scheduler (the path must be one every worker can write, a
      shared filesystem on a cluster); ``pandas.read_parquet(path)`` reads the whole in order.
    """
    model = model if isinstance(model, Model) else Model.load(str(model))
    flags = ["sweep", *model._model_flags(), "--source", source, "--order", str(order), "--input", input]
    for name, values in (axes or {}).items():
        # The built-in vehicle's axes are flags of their own (--alpha, --beta, --v0).
        flags += [f"--{name}", _values_text(values)] if model.reference is None else \
            ["--axis", f"{name}={_values_text(values)}"]
    flags += ["--eps", _values_text(eps), "--t", _values_text(t)]
    if mode is not None:
        flags += ["--mode", mode]
    flags += _s0_flags(s0)
    for flag, value in (("--rtol", rtol), ("--atol", atol)):
        if value is not None:
            flags += [flag, repr(float(value))]
    if client is None:
        if parquet is not None:
            _table([_sweep_rows(flags)], True).to_parquet(parquet, index=False)
            return parquet
        return _table([_sweep_rows(flags)], as_frame)
    count = shards if shards is not None else 4 * max(1, sum(client.nthreads().values()))
    if count < 1:
        raise ValueError(f"shards = {count}: need at least one")
    if parquet is not None:
        os.makedirs(parquet, exist_ok=True)
        futures = [
            client.submit(_sweep_parquet, flags, f"{k}/{count}", os.path.join(parquet, f"part-{k:05d}.parquet"),
                          pure=False)
            for k in range(1, count + 1)
        ]
    else:
        futures = [client.submit(_sweep_rows, flags, f"{k}/{count}", pure=False) for k in range(1, count + 1)]
    if progress is not None:
        from dask.distributed import as_completed

        for done, _ in enumerate(as_completed(futures), start=1):
            progress(done, count)
    if parquet is not None:
        client.gather(futures)
        return parquet
    return _table(client.gather(futures), as_frame)
