"""The Python package against the command line and the generated modules.

The command line runs as its own process (``TWISTCAR_BIN``, the binary `cargo test` built; the
Rust test `tests/python_package.rs` sets it): what Python gets in process must be what the
command line prints. Generated Python modules evaluate the same series by their own code
(compensated Horner, shared factors), an independent check of ``Expansion.evaluate``.
"""

import importlib.util
import json
import math
import os
import signal
import subprocess
import sys
import time
from fractions import Fraction

import numpy as np
import pytest

import twistcar

BIN = os.environ["TWISTCAR_BIN"]  # no binary, no test: a KeyError fails the run


def cli(*args):
    done = subprocess.run([BIN, *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def load_module(path):
    spec = importlib.util.spec_from_file_location(os.path.basename(path)[:-3], path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


TWISTCAR_POINT = {"alpha": "1/5", "beta": "1/2", "v0": 1}
SLEIGH_POINT = {"ib": "1/12", "mp": "1/4", "b": "1/2", "r": "1/4", "vx0": 1}


def test_models_load_with_their_declarations():
    assert twistcar.shipped_models()[0] == "twistcar"
    m = twistcar.Model.load("twistcar")
    assert (m.parameters, m.shapes, m.speed) == (["alpha", "beta"], ["phi"], "v0")
    assert m.defaults == {"alpha": Fraction(1, 5), "beta": Fraction(1, 2)}
    assert m.domains == ["0 < alpha < 1", "0 < beta <= 1"]
    sleigh = twistcar.Model.load("sleigh-oscillator")
    assert (sleigh.shapes, sleigh.speed) == (["psi"], "vx0")
    here = os.path.dirname(__file__)
    by_path = twistcar.Model.load(os.path.join(here, "..", "..", "models", "snakeboard.toml"))
    assert by_path.shapes == ["psi", "phi"]


@pytest.mark.parametrize(
    "model, args",
    [
        ("twistcar", dict(order=4, at=TWISTCAR_POINT)),
        ("twistcar", dict(order=3, at=TWISTCAR_POINT, input="torque", mode="full")),
        ("sleigh-oscillator", dict(order=3, at=SLEIGH_POINT, input="torque", mode="full")),
        ("sleigh-oscillator", dict(order=2)),
    ],
)
def test_exact_coefficients_are_the_command_lines_json(model, args):
    e = twistcar.Model.load(model).expand(**args)
    flags = ["expand", "--model", model, "--input", args.get("input", "angle")]
    if "at" in args:
        flags += ["--at", ",".join(f"{k}={v}" for k, v in args["at"].items())]
    if "mode" in args:
        flags += ["--mode", args["mode"]]
    flags += ["--order", str(args["order"])]
    document = json.loads(cli(*flags, "--format", "json"))
    assert e.json == document
    assert e.quantities == list(document["series"])
    for name, terms in document["series"].items():
        ours = e.terms(name)
        assert len(ours) == len(terms)
        for t, d in zip(ours, terms):
            assert str(t.coeff) == d["coeff"] and (t.eps_power, t.t_power, t.harmonic, t.trig) == (
                d["eps"], d["t"], d["harmonic"], d["trig"])
            assert isinstance(t.coeff, Fraction) or "at" not in args, "exact numbers at a point"
    if "at" in args:
        assert e.at == {k: Fraction(str(v)) for k, v in args["at"].items()}
    else:
        assert e.at is None and e.conditions, "a symbolic sleigh series divides by vx0 and says so"


def test_evaluate_agrees_with_the_generated_python_modules(tmp_path):
    eps = np.array([0.05, 0.1, 0.2])[:, None]
    t = np.linspace(0.0, 12.0, 25)[None, :]
    # The paper's twistcar under the angle (its generated module takes the point as arguments).
    twistcar.run("codegen", "--lang", "python", "--input", "angle", "--order", "6", "--out", str(tmp_path))
    module = load_module(str(tmp_path / "angle_tc.py")).coefficients(0.2, 0.5, 1.0)
    e = twistcar.Model.load("twistcar").expand(order=6, at=TWISTCAR_POINT)
    values = e.evaluate(eps, t)
    for q in ["v", "u", "theta", "vx", "vy", "phi", "tau"]:
        theirs = np.vectorize(getattr(module, q))(eps, t)
        assert np.max(np.abs(values[q] - theirs)) < 1e-13 * max(1.0, np.max(np.abs(theirs))), q
    # A model with three transient-rate products (the sleigh from its base state under torque).
    out = tmp_path / "sleigh"
    at = ",".join(f"{k}={v}" for k, v in SLEIGH_POINT.items())
    twistcar.run("codegen", "--model", "sleigh-oscillator", "--lang", "python", "--input", "torque", "--mode", "full",
                 "--order", "3", "--at", at, "--out", str(out))
    module = load_module(str(out / "sleigh_oscillator_torque_full.py")).coefficients()
    e = twistcar.Model.load("sleigh-oscillator").expand(order=3, at=SLEIGH_POINT, input="torque", mode="full")
    values = e.evaluate(eps, t)
    for q in ["vx", "vy", "theta", "psi", "tau"]:
        theirs = np.vectorize(getattr(module, q))(eps, t)
        # To 1e-13 of the quantity's scale (theta grows to 10^4 over the window).
        assert np.max(np.abs(values[q] - theirs)) < 1e-13 * max(1.0, np.max(np.abs(theirs))), q
        assert np.max(np.abs(theirs)) > 0 or q == "vy", f"{q}: something was compared"


def test_simulate_returns_the_command_lines_samples_as_arrays():
    m = twistcar.Model.load("sleigh-oscillator")
    run = m.simulate(t_end=4.0, eps=0.3, dt=0.5, at={"mp": "1/4", "vx0": 1})
    document = json.loads(cli("simulate", "--model", "sleigh-oscillator", "--t-end", "4.0", "--amplitude", "0.3",
                              "--dt", "0.5", "--at", "mp=1/4,vx0=1", "--format", "json"))
    header = cli("simulate", "--model", "sleigh-oscillator", "--t-end", "4.0", "--amplitude", "0.3", "--dt", "0.5",
                 "--at", "mp=1/4,vx0=1").splitlines()[0]
    assert list(run) == header.split(",")  # the CSV's order (a JSON sample's keys come sorted)
    assert set(run) == set(document["samples"][0])
    for column in run:
        assert isinstance(run[column], np.ndarray)
        assert run[column].tolist() == [s[column] for s in document["samples"]], column
    assert run["t"].tolist() == [0.5 * k for k in range(9)]
    assert run.summary == document["summary"]
    assert run["vx"][0] == 1.0 and run["psi"].max() > 0.2


def test_errors_are_exceptions_with_the_engines_message_and_code():
    m = twistcar.Model.load("twistcar")
    with pytest.raises(twistcar.TwistcarError) as bad:
        m.expand(order=2, at={"gamma": 1})
    assert str(bad.value).startswith("--at: unknown name 'gamma'") and bad.value.code == 2
    with pytest.raises(twistcar.TwistcarError) as missing:
        twistcar.Model.load("no/such/model.toml")
    assert "not a shipped model" in str(missing.value) and missing.value.code == 2
    done = subprocess.run([BIN, "expand", "--order", "2", "--at", "gamma=1"], capture_output=True, text=True)
    assert done.stderr.strip() == f"error: {bad.value}", "the command line's message, word for word"
    symbolic = m.expand(order=2)
    with pytest.raises(twistcar.TwistcarError):
        symbolic.evaluate(0.1, 1.0)


def test_symbolic_series_convert_to_sympy_and_render_as_latex():
    import sympy

    e = twistcar.Model.load("twistcar").expand(order=2)
    vx = e.to_sympy("vx")
    alpha, beta, v0, eps, t = sympy.symbols("alpha beta v0 eps t")
    # At the point, SymPy's value is the exact expansion's there.
    at_point = twistcar.Model.load("twistcar").expand(order=2, at=TWISTCAR_POINT)
    value = vx.subs({alpha: sympy.Rational(1, 5), beta: sympy.Rational(1, 2), v0: 1, eps: sympy.Rational(1, 10),
                     t: 3})
    ours = at_point.evaluate(0.1, 3.0)["vx"]
    assert abs(float(value) - float(ours)) < 1e-14
    flags = ["expand", "--model", "twistcar", "--input", "angle", "--order", "2"]
    assert e.to_latex() == cli(*flags, "--format", "latex") and "\\alpha" in e.to_latex()
    assert e.text() == cli(*flags) and e.text().startswith("#")


def test_verify_gait_and_codegen_give_the_command_lines_results(tmp_path):
    sleigh = twistcar.Model.load("sleigh-oscillator")
    report = sleigh.verify(orders=[1, 2], at=SLEIGH_POINT)
    document = json.loads(cli("verify", "--model", "sleigh-oscillator", "--input", "angle", "--orders", "1,2", "--at",
                              "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1", "--format", "json"))
    assert report == document
    assert report["fits"] and all(f["agrees"] for f in report["fits"])
    best = sleigh.gait(harmonics=2, at=SLEIGH_POINT)
    assert best == json.loads(cli("gait", "--model", "sleigh-oscillator", "--harmonics", "2", "--input", "angle",
                                  "--at", "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1", "--format", "json"))
    paths = sleigh.codegen("python", tmp_path, order=2, at=SLEIGH_POINT)
    assert paths == [str(tmp_path / "sleigh_oscillator_angle.py")]
    assert sleigh.codegen("python", tmp_path, order=2, at=SLEIGH_POINT) == paths, "unchanged, same path"
    module = load_module(paths[0]).coefficients()
    e = sleigh.expand(order=2, at=SLEIGH_POINT)
    assert abs(module.vx(0.1, 2.0) - e.evaluate(0.1, 2.0)["vx"]) < 1e-13


def test_a_kinematic_vehicles_geometry_is_the_command_lines_and_its_cycle_moves_it(tmp_path):
    snake = twistcar.Model.load("wheeled-snake")
    gait = ["s1 = cos(t)", "s2 = sin(t)"]
    doc = snake.geometry(s0={"s1": "pi/2"}, gait=gait, out=tmp_path)
    assert doc == json.loads(cli("geometry", "--model", "wheeled-snake", "--eps", "0.5", "--s0", "s1=pi/2", "--gait",
                                 gait[0], "--gait", gait[1], "--out", str(tmp_path), "--format", "json"))
    assert doc["connection"]["y"] == {"s1": "0", "s2": "0"}
    per_cycle = Fraction(doc["displacement_per_cycle_over_eps2_pi"]["x"])
    assert per_cycle == 1
    assert (tmp_path / "curvature_x.svg").exists() and (tmp_path / "connection.csv").exists()
    # One period of the simulation at eps = 0.05 moves the snake by pi eps^2 within 0.1 %.
    eps = 0.05
    run = snake.simulate(t_end=2 * math.pi, eps=eps, gait=gait, offset="pi/2", times=[2 * math.pi], rtol=1e-12,
                         atol=1e-14)
    assert abs(run["x"][-1] - math.pi * eps * eps * float(per_cycle)) < 1e-3 * math.pi * eps * eps


def test_ctrl_c_interrupts_long_work_at_once():
    # A symbolic expansion through eps^30 takes seconds; SIGINT a second in must end it at once.
    script = "import twistcar\ntry:\n    twistcar.Model.load('twistcar').expand(order=30)\n" \
             "except KeyboardInterrupt:\n    print('interrupted')\n"
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             text=True)
    time.sleep(1.0)
    assert child.poll() is None, "still working when interrupted"
    sent = time.time()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert out.strip() == "interrupted"
    assert time.time() - sent < 1.0, "KeyboardInterrupt came at once, not when the work ended"


def test_the_reduced_equations_as_sympy_are_the_command_lines():
    import sympy

    snake = twistcar.Model.load("wheeled-snake").reduce_sympy()
    s1, s2, s1dot, s2dot = sympy.symbols("s1 s2 s1dot s2dot")
    assert snake["vy"] == 0
    # The connection at (pi/2, 0) is what the expansion's first order moves by there: under
    # s1 = pi/2 + eps sin t, s2 = eps cos t, v_x,1 = cos t + sin t / 2 and theta_1 = (1 - cos t)/2.
    at = {s1: sympy.pi / 2, s2: 0}
    assert sympy.simplify(snake["vx"].subs(at) - (s1dot - s2dot / 2)) == 0
    assert sympy.simplify(snake["thetadot"].subs(at) + s2dot / 2) == 0
    e = twistcar.Model.load("wheeled-snake").expand(order=1, at={"j": "1/3"}, s0={"s1": "pi/2"},
                                                    gait=["s1 = sin(t)", "s2 = cos(t)"])
    t = sympy.Symbol("t")
    assert sympy.simplify(e.to_sympy("vx").coeff(sympy.Symbol("eps"), 1) - (sympy.cos(t) + sympy.sin(t) / 2)) == 0
    paper = twistcar.Model.load("twistcar").reduce_sympy()
    phi, alpha, beta = sympy.symbols("phi alpha beta")
    assert sympy.simplify(paper["w_v"][0] - (sympy.cos(phi) - alpha)) == 0
    assert sympy.simplify(paper["determinant"] - alpha**2 * beta**2) == 0


def _vx_error_slope(m, e, at, vx0):
    """The slope of log max|series - simulation| of v_x against log eps (eps = 0.05, 0.2; t in
    [0, 4]), the simulation at the point with the forward speed vx0 = (1 - alpha) v0."""
    simulated_at = {**{k: v for k, v in at.items() if k != "v0"}, "vx0": vx0}
    t = np.linspace(0.0, 4.0, 41)
    errors = []
    for eps in (0.05, 0.2):
        run = m.simulate(t_end=4.0, eps=eps, times=t, at=simulated_at, input="torque")
        errors.append(np.max(np.abs(e.evaluate(eps, t)["vx"] - run["vx"])))
    return math.log(errors[1] / errors[0]) / math.log(4.0), errors


def test_irrational_rates_come_as_surds_and_converge_to_the_simulation():
    """Issue 33: the inertia twistcar's full torque series where its rates are irrational: exact
    in Q(sqrt(D)), conjugate pairs, and through eps^4 its error falls like eps^6."""
    m = twistcar.Model.load("twistcar-inertia")
    at = {"alpha": "1/4", "beta": "2/3", "ib": "1/2", "mu": "1/2", "jf": "1/3", "v0": 2}
    e = m.expand(order=4, at=at, input="torque", mode="full")
    assert e.sqrt_of == Fraction(1164681, 850084)
    pairs = [t for t in e.terms("phi") if isinstance(t.rate, twistcar.Surd)]
    assert pairs and all(
        any(u.rate == t.rate.conjugate() and u.coeff == t.coeff.conjugate() and u.harmonic == t.harmonic
            and u.eps_power == t.eps_power for u in pairs)
        for t in pairs if isinstance(t.coeff, twistcar.Surd))
    slope, errors = _vx_error_slope(m, e, at, "3/2")
    assert 5.5 < slope < 6.5, (errors, slope)
    x = e.to_sympy("phi").subs({"eps": 0.1, "t": 1.3})
    assert abs(float(x) - float(e.evaluate(0.1, 1.3)["phi"])) < 1e-15


def test_complex_rates_evaluate_in_complex_arithmetic_and_converge_to_the_simulation():
    """Issue 33: where the inertia twistcar's rates are complex (D < 0) the exact terms, summed
    with sqrtD = i*sqrt(-D), are real, equal the engine's real forms (the JSON's real_forms), and
    converge like eps^6."""
    m = twistcar.Model.load("twistcar-inertia")
    at = {"alpha": "1/3", "beta": "1/2", "ib": "1/10", "mu": "1/10", "jf": "1/10", "v0": 1}
    e = m.expand(order=4, at=at, input="torque", mode="full")
    assert e.sqrt_of == Fraction(-1084, 2601)
    surd = next(t.coeff for t in e.terms("phi") if isinstance(t.coeff, twistcar.Surd))
    with pytest.raises(TypeError, match="complex"):
        float(surd)
    omega = e.json["complex_rates"]["omega_value"]
    for eps, t in ((0.1, 1.3), (0.2, 3.5)):
        real_form = sum(
            float(Fraction(u["coeff"])) * (omega if u["times_omega"] else 1.0) * eps ** u["eps"] * t ** u["t"]
            * (math.sin if u["trig"] == "sin" else math.cos)(u["harmonic"] * t)
            * math.exp(float(Fraction(u.get("exp_rate", "0"))) * t)
            * (math.sin if u["oscillation_trig"] == "sin" else math.cos)(u["oscillation"] * omega * t)
            for u in e.json["real_forms"]["phi"])
        assert abs(real_form - float(e.evaluate(eps, t)["phi"])) < 1e-13, (eps, t)
    slope, errors = _vx_error_slope(m, e, at, "2/3")
    assert 5.5 < slope < 6.5, (errors, slope)
    x = complex(e.to_sympy("phi").subs({"eps": 0.1, "t": 1.3}).evalf(30))
    assert abs(x.imag) < 1e-14 and abs(x.real - float(e.evaluate(0.1, 1.3)["phi"])) < 1e-14


EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def test_the_quickstart_verifies_its_expansion_and_draws_it(tmp_path):
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, "quickstart.py"), str(tmp_path)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    slope = float(done.stdout.split("; slope ")[1].split()[0])
    assert slope > 5.5, "order 4 leaves eps^6 out (odd orders vanish): the error falls faster than eps^5"
    with open(tmp_path / "quickstart.png", "rb") as png:
        assert png.read(8) == b"\x89PNG\r\n\x1a\n"


def test_the_quickstart_notebook_is_the_script_rendered_and_runs(tmp_path, monkeypatch):
    """Its cells are the script's (render_notebook.py --check), and run in order in one
    namespace, as a kernel runs them, they verify the expansion and draw the figure."""
    check = subprocess.run([sys.executable, os.path.join(EXAMPLES, "render_notebook.py"), "--check"],
                           capture_output=True, text=True)
    assert check.returncode == 0, check.stderr
    notebook = json.load(open(os.path.join(EXAMPLES, "quickstart.ipynb"), encoding="utf-8"))
    code = ["".join(c["source"]) for c in notebook["cells"] if c["cell_type"] == "code"]
    assert len(code) >= 4 and any(o["output_type"] == "display_data" for c in notebook["cells"]
                                  for o in c.get("outputs", [])), "rendered with its figure"
    monkeypatch.setenv("QUICKSTART_OUT", str(tmp_path))
    namespace = {"__name__": "quickstart"}
    for i, source in enumerate(code):
        exec(compile(source, f"quickstart.ipynb code cell {i}", "exec"), namespace)
    assert namespace["slope"] > 5.5 and namespace["errors"][0.1] < 1e-9
    assert namespace["figure"] == str(tmp_path / "quickstart.png") and os.path.getsize(namespace["figure"]) > 10**4


def test_the_readme_python_example_runs():
    here = os.path.dirname(__file__)
    readme = open(os.path.join(here, "..", "..", "README.md"), encoding="utf-8").read()
    start = readme.index("```python\n") + len("```python\n")
    code = readme[start:readme.index("```", start)]
    assert "twistcar.Model.load" in code
    namespace = {"__name__": "__main__"}
    exec(compile(code, "README.md", "exec"), namespace)
    assert 1e-12 < namespace["agreement"] < 1e-9, "the README's series and simulation agree as it says (1.0e-10)"
    assert len(namespace["rows"]) == 9 * 2 * 2 * 201, "the Dask sweep ran"


if __name__ == "__main__":
    sys.exit(pytest.main([__file__]))


def test_evaluate_warns_once_where_the_generated_module_does(tmp_path):
    """Expansion.evaluate and a generated module judge the series' range by the same estimate."""
    import warnings

    twistcar.run("codegen", "--lang", "python", "--input", "torque", "--mode", "full", "--order", "3",
                 "--out", str(tmp_path))
    module = load_module(str(tmp_path / "torque_full_tc.py"))
    k = module.coefficients(0.2, 0.5, 1.0)
    e = twistcar.Model.load("twistcar").expand(order=3, at=TWISTCAR_POINT, input="torque", mode="full")
    quantities = ["vx", "vy", "theta", "phi"]
    for eps, t, out in [(0.1, 1e6, True), (0.3, 5.0, True), (0.05, 2.0, False), (0.01, 0.5, False)]:
        module._range_warned = twistcar._range_warned = False
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            for q in quantities:
                getattr(k, q)(eps, t)
            e.evaluate(eps, t, quantities)
        assert [w.category.__name__ for w in caught] == (["SeriesRangeWarning"] * 2 if out else []), (eps, t)
        if out:
            assert f"at eps = {eps:g}, t = {t:g}" in str(caught[1].message), str(caught[1].message)
    # Once per process: after one warning, none.
    twistcar._range_warned = False
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        e.evaluate(np.array([0.3, 0.01]), 5.0)
        e.evaluate(0.3, 5.0)
    assert len(caught) == 1 and "at eps = 0.3, t = 5" in str(caught[0].message)
    twistcar._range_warned = False
    twistcar.RANGE_WARNINGS = False
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            e.evaluate(0.3, 5.0)
        assert caught == []
    finally:
        twistcar.RANGE_WARNINGS = True


def test_the_finite_amplitude_gait_is_the_command_lines():
    snake = twistcar.Model.load("wheeled-snake")
    doc = snake.gait(harmonics=1, s0={"s1": "pi/2"}, amplitude=0.5, search="simulation")
    cli = json.loads(subprocess.run(
        [BIN, "gait", "--model", "wheeled-snake", "--harmonics", "1", "--s0", "s1=pi/2", "--amplitude", "0.5",
         "--search", "simulation", "--format", "json"], capture_output=True, text=True, check=True).stdout)
    assert doc["finite_amplitude"] == cli["finite_amplitude"]
    found = doc["finite_amplitude"]
    assert found["best"]["simulated"] > 1.1 * found["eps2_optimum"]["simulated"]
