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

import io
import json
import os
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from ._twistcar import TwistcarError, __version__
from ._twistcar import model_info as _model_info
from ._twistcar import run as _run
from ._twistcar import shipped as _shipped

__all__ = [
    "Model",
    "Expansion",
    "Term",
    "Simulation",
    "TwistcarError",
    "SeriesRangeWarning",
    "RANGE_TOLERANCE",
    "shipped_models",
    "sweep",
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
class Term:
    """One term ``coeff * eps**eps_power * t**t_power * trig(harmonic*t) * exp(rate*t)``.

    ``coeff`` and ``rate`` are exact: Fractions at a point, rational-function texts otherwise.
    """

    coeff: Union[Fraction, str]
    eps_power: int
    t_power: int
    harmonic: int
    trig: str
    rate: Union[Fraction, str] = Fraction(0)

    @classmethod
    def _of(cls, d: Mapping[str, Any]) -> "Term":
        return cls(
            coeff=_fraction_or_text(d["coeff"]),
            eps_power=int(d["eps"]),
            t_power=int(d["t"]),
            harmonic=int(d["harmonic"]),
            trig=d["trig"],
            rate=_fraction_or_text(d.get("exp_rate", "0")),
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
            self._series[quantity] = [Term._of(t) for t in terms]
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
        out: Dict[str, np.ndarray] = {}
        for name in quantities if quantities is not None else self.quantities:
            # Each order's part eps^k c_k(t): their sum, and the range estimate from them.
            parts: Dict[int, np.ndarray] = {}
            for term in self.terms(name):
                value = float(term.coeff) * eps_a**term.eps_power
                if term.t_power:
                    value = value * t_a**term.t_power
                if term.harmonic or term.trig == "sin":
                    trig = np.sin if term.trig == "sin" else np.cos
                    value = value * trig(term.harmonic * t_a)
                if term.rate != 0:
                    value = value * np.exp(float(term.rate) * t_a)
                parts[term.eps_power] = parts.get(term.eps_power, np.zeros(eps_a.shape)) + value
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
        exact = _sympy_reader({})
        total = sympy.Integer(0)
        for term in self.terms(quantity):
            trig = sympy.sin if term.trig == "sin" else sympy.cos
            total += (
                exact(str(term.coeff))
                * eps**term.eps_power
                * t**term.t_power
                * trig(term.harmonic * t)
                * sympy.exp(exact(str(term.rate)) * t)
            )
        return total


class Simulation(dict):
    """A simulation of the full constrained equations: each sample column as a NumPy array
    (``t``, the pose, the shapes, the velocities, the torques, the constraint residual), and
    ``summary`` (the command line's summary numbers)."""

    summary: Dict[str, Any]


class Model:
    """A vehicle: a shipped model or a model file (docs/models.md), as ``--model`` names it.

    Attributes: ``name``, ``description``, ``parameters``, ``shapes``, ``defaults`` (exact),
    ``domains`` (their texts), ``speed`` (what a point calls the initial speed: ``vx0``, or the
    paper's ``v0`` for a model of its form).
    """

    def __init__(self, reference: str, info: Mapping[str, Any]):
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

    def __repr__(self) -> str:
        return f"<Model {self.name}: parameters {', '.join(self.parameters)}; shapes {', '.join(self.shapes)}>"

    def reduce(self, format: str = "text") -> Union[str, Dict[str, Any]]:
        """The reduced equations: text, "latex", "markdown", or "json" (parsed)."""
        out = run("reduce", "--model", self.reference, "--format", format)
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
        """
        flags = ["expand", *self._problem_flags(at, input, mode, s0, gait, torque), "--order", str(order)]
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
        flags = ["--model", self.reference, "--input", input]
        if at:
            flags += ["--at", _point_flag(at)]
        if mode is not None:
            flags += ["--mode", mode]
        for shape, angle in (s0 or {}).items():
            flags += ["--s0", f"{shape}={angle}"]
        for flag, waves in (("--gait", gait), ("--torque", torque)):
            for w in [waves] if isinstance(waves, str) else (waves or []):
                flags += [flag, w]
        return flags

    def verify(
        self,
        orders: Sequence[int] = (1, 2, 3, 4),
        at: Optional[Union[Point, Sequence[Point]]] = None,
        input: str = "angle",
        mode: Optional[str] = None,
        eps: Optional[Sequence[float]] = None,
        t_end: Optional[float] = None,
        gait: Optional[Union[str, Sequence[str]]] = None,
        torque: Optional[Union[str, Sequence[str]]] = None,
    ) -> Dict[str, Any]:
        """The series against the full equations' integration (the command line's ``verify``):
        the errors (``rows``), the fitted error slopes against eps with what each order predicts
        (``fits``, each with ``agrees``), notes. ``at`` one point or a list of points."""
        points = [at] if isinstance(at, Mapping) else list(at or [])
        flags = ["verify", *self._problem_flags(None, input, mode, None, gait, torque)]
        flags += ["--orders", ",".join(str(n) for n in orders)]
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
        """
        flags = ["gait", "--model", self.reference, "--harmonics", str(harmonics), "--input", input,
                 "--objective", objective]
        if at:
            flags += ["--at", _point_flag(at)]
        for shape, angle in (s0 or {}).items():
            flags += ["--s0", f"{shape}={angle}"]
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
        flags = ["geometry", "--model", self.reference, "--eps", repr(float(eps))]
        if at:
            flags += ["--at", _point_flag(at)]
        for shape, angle in (s0 or {}).items():
            flags += ["--s0", f"{shape}={angle}"]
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
        t_end: float,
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
    ) -> Simulation:
        """Integrates the model's full constrained equations (the command line's ``simulate``).

        ``at`` gives the parameters and the initial speed (``vx0``); ``eps`` the input's
        amplitude; ``gait``/``torque`` waveforms; samples every ``dt`` or at ``times``;
        ``offset`` the first shape's operating angle (a number, or ``"pi/2"``, ``"atan2(4, 3)"``).
        Returns the columns as NumPy arrays, the summary as ``.summary``.
        """
        flags = ["simulate", "--model", self.reference, "--t-end", repr(float(t_end)), "--input", input]
        if at:
            flags += ["--at", _point_flag(at)]
        if eps is not None:
            flags += ["--amplitude", repr(float(eps))]
        for flag, waves in (("--gait", gait), ("--torque", torque)):
            for w in [waves] if isinstance(waves, str) else (waves or []):
                flags += [flag, w]
        if dt is not None:
            flags += ["--dt", repr(float(dt))]
        if times is not None:
            flags += ["--at-times", ",".join(repr(float(x)) for x in times)]
        for flag, v in (("--rtol", rtol), ("--atol", atol)):
            if v is not None:
                flags += [flag, repr(float(v))]
        if offset is not None:
            flags += ["--offset", offset if isinstance(offset, str) else repr(float(offset))]
        document = json.loads(run(*flags, "--format", "json"))
        samples = document.pop("samples")
        result = Simulation()
        columns = list(samples[0]) if samples else []
        for c in columns:
            result[c] = np.fromiter((s[c] for s in samples), dtype=float, count=len(samples))
        result.summary = document.get("summary", {})
        return result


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


def _sweep_csv(flags: Sequence[str], shard: Optional[str] = None) -> str:
    """One sweep (or one shard of it) as CSV: what a Dask task runs on its worker."""
    extra = ["--shard", shard] if shard else []
    return run(*flags, *extra, "--format", "csv")


def _sweep_parquet(flags: Sequence[str], shard: str, path: str) -> int:
    """One shard written as Parquet where it ran (the JSON of a shard carries its columns, which
    the CSV of every shard after the first leaves out); its row count."""
    import pandas

    document = json.loads(run(*flags, "--shard", shard, "--format", "json"))
    rows = np.array(document["rows"], dtype=float).reshape(-1, len(document["columns"]))
    pandas.DataFrame(rows, columns=document["columns"]).to_parquet(path, index=False)
    return len(rows)


def _table(text: str, as_frame: bool) -> Any:
    header, _, body = text.partition("\n")
    columns = header.split(",")
    data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2) if body.strip() else np.zeros((0, len(columns)))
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
) -> Any:
    """A model's motion over a grid of its own parameters, amplitudes and times (the command
    line's ``sweep --model``), on all local cores or on a Dask cluster.

    - ``axes``: ``{"mp": [0.1, 0.2], "vx0": "0:1:5"}`` (a parameter not given takes the model's
      default, the speed 1); ``eps``, ``t`` alike.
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
    reference = model.reference if isinstance(model, Model) else str(model)
    flags = ["sweep", "--model", reference, "--source", source, "--order", str(order), "--input", input]
    for name, values in (axes or {}).items():
        flags += ["--axis", f"{name}={_values_text(values)}"]
    flags += ["--eps", _values_text(eps), "--t", _values_text(t)]
    if mode is not None:
        flags += ["--mode", mode]
    if client is None:
        if parquet is not None:
            _table(_sweep_csv(flags), True).to_parquet(parquet, index=False)
            return parquet
        return _table(_sweep_csv(flags), as_frame)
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
        futures = [client.submit(_sweep_csv, flags, f"{k}/{count}", pure=False) for k in range(1, count + 1)]
    if progress is not None:
        from dask.distributed import as_completed

        for done, _ in enumerate(as_completed(futures), start=1):
            progress(done, count)
    if parquet is not None:
        client.gather(futures)
        return parquet
    return _table("".join(client.gather(futures)), as_frame)
