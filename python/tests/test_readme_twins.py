"""Every command line example of the README has a Python twin that gives the same numbers.

The README's examples are read from README.md itself (each ``cargo run --release -- ...`` line
of its shell blocks), so an example added there without a twin here fails
``test_every_readme_example_has_a_twin``, and a twin whose example left the README fails it too.
Each twin calls the package's API (never ``twistcar.run`` with the same flags) and compares what
it returns with what the command line prints for the example, run as its own process: the JSON
where the command has one (the same numbers the example prints as text), else the text or the
files themselves. Paths under the README's scratch directory /tmp/twistcar go to a temporary
directory, one for each side.

The command line runs concurrently with the Python call (the engine releases the GIL), so a
twin costs about one run of its example on a two-core machine.
"""

import filecmp
import json
import math
import os
import re
import shlex
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import twistcar

BIN = os.environ["TWISTCAR_BIN"]  # no binary, no test: a KeyError fails the run
ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRATCH = "/tmp/twistcar"


def readme_examples():
    """The README's command line examples: each shell block's `cargo run --release -- ARGS`
    line, its trailing comment removed."""
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    examples = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            found = re.match(r"cargo run --release -- (.*)", line.strip())
            if found:
                examples.append(re.sub(r"\s+#.*$", "", found.group(1)).strip())
    return examples


class CommandLine:
    """The example run as its own process, started at once, in `directory` (its scratch paths
    moved there); `.stdout()` waits for it."""

    def __init__(self, example, directory, extra=()):
        os.makedirs(directory, exist_ok=True)
        self.dir = directory
        words = shlex.split(example.replace(SCRATCH, directory))
        self.redirect = None
        if ">" in words:
            at = words.index(">")
            words, self.redirect = words[:at], words[at + 1]
        self.process = subprocess.Popen([BIN, *words, *extra], cwd=directory, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)

    def stdout(self):
        out, err = self.process.communicate()
        assert self.process.returncode == 0, err
        return out

    def json(self):
        return json.loads(self.stdout())


TWINS = {}


def twin(example, json_flag=False):
    """Registers the decorated function as the twin of `example`: called as f(cli, py) with the
    command line started (with `--format json` added where `json_flag`) and a scratch
    directory of Python's own."""

    def register(f):
        TWINS[example] = (f, json_flag)
        return f

    return register


def same_json(python, command_line):
    assert python == command_line.json()


def csv_columns(text):
    header, _, body = text.partition("\n")
    data = np.loadtxt(body.splitlines(), delimiter=",", ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header.split(","))}


def same_samples(run, columns):
    """The arrays equal the command line's columns exactly (the CSV and JSON numbers are
    shortest round-trip texts of the same doubles)."""
    assert list(run) == list(columns)
    for name, values in columns.items():
        np.testing.assert_array_equal(run[name], np.asarray(values, dtype=float), err_msg=name)


def same_simulation(run, command_line):
    document = command_line.json()
    samples = document["samples"]
    assert set(run) == set(samples[0])  # a JSON object's keys come sorted; the arrays in the CSV's order
    same_samples(run, {name: [s[name] for s in samples] for name in run})
    assert run.summary == document["summary"]


def same_files(python_dir, cli_dir):
    """The same files with the same contents, each side's own directory (which a generated
    module's header names) read as one."""
    names = sorted(os.listdir(cli_dir))
    assert names and names == sorted(os.listdir(python_dir))
    py_root, cli_root = (os.path.dirname(d).encode() for d in (python_dir, cli_dir))
    for name in names:
        python = open(os.path.join(python_dir, name), "rb").read().replace(py_root, b"DIR")
        command_line = open(os.path.join(cli_dir, name), "rb").read().replace(cli_root, b"DIR")
        assert python == command_line, name


def same_table(frame, path):
    columns = csv_columns(open(path, encoding="utf-8").read())
    assert list(frame.columns) == list(columns)
    for name, values in columns.items():
        np.testing.assert_array_equal(frame[name].to_numpy(), values, err_msg=name)


BUILTIN = twistcar.Model.builtin()
TC = {"alpha": "1/5", "beta": "1/2"}
SLEIGH = {"ib": "1/12", "mp": "1/4", "b": "1/2", "r": "1/4"}


# --- the paper's vehicle: simulations (SI units), figures ---

@twin("figures --out figures")
def _(cli, py):
    paths = twistcar.figures(os.path.join(py, "figures"))
    cli.stdout()
    assert len(paths) == 17 and all(p.endswith(".svg") for p in paths)
    same_files(os.path.join(py, "figures"), os.path.join(cli.dir, "figures"))


@twin("simulate --t-end 20 > /tmp/twistcar/fig2.csv")
def _(cli, py):
    same_samples(BUILTIN.simulate(t_end=20), csv_columns(cli.stdout()))


@twin("simulate --format json --at-times 1,5,10")
def _(cli, py):
    same_simulation(BUILTIN.simulate(times=[1, 5, 10]), cli)


@twin("simulate --offset 3.141592653589793 --l3 0.6 --format json --at-times 20")
def _(cli, py):
    same_simulation(BUILTIN.simulate(offset=math.pi, vehicle={"l3": 0.6}, times=[20]), cli)


@twin("simulate --input torque --phi-initial 3.141592653589793 --t-end 60")
def _(cli, py):
    same_samples(BUILTIN.simulate(input="torque", phi_initial=math.pi, t_end=60), csv_columns(cli.stdout()))


@twin("simulate --waveform triangle --amplitude 0.925")
def _(cli, py):
    same_samples(BUILTIN.simulate(waveform="triangle", eps=0.925), csv_columns(cli.stdout()))


# What Python calls each flag of `simulate` (the others keep their names, - as _).
SIMULATE_RENAMED = {
    "model": "Model.load / Model.builtin",
    "amplitude": "eps",
    "at-times": "times",
    "format": "the returned arrays and .summary",
    # --param and --vx0 are the command line's aliases of --at.
    "param": "at",
    "vx0": "at",
}


@twin("simulate --help")
def _(cli, py):
    """Every flag of `simulate` has its keyword in Model.simulate (help(Model.simulate) says
    what each does), or a named stand-in."""
    import inspect

    flags = re.findall(r"^\s+--([a-z0-9-]+)", cli.stdout(), re.M)
    assert len(flags) > 20
    keywords = set(inspect.signature(twistcar.Model.simulate).parameters)
    doc = twistcar.Model.simulate.__doc__
    for flag in flags:
        if flag == "help":
            continue
        name = flag.replace("-", "_")
        if flag in SIMULATE_RENAMED:
            stand_in = SIMULATE_RENAMED[flag]
            assert stand_in in keywords or not stand_in.isidentifier(), flag
        elif name in twistcar._VEHICLE_FLAGS:
            assert f"``{name}``" in doc, f"--{flag}: the docstring names it under vehicle"
        else:
            assert name in keywords, f"--{flag} has no keyword in Model.simulate"
            assert f"``{name}``" in doc, f"--{flag}: Model.simulate's docstring does not say what {name} does"


# --- the symbolic engine on the paper's vehicle ---

@twin("reduce --format markdown")
def _(cli, py):
    assert BUILTIN.reduce("markdown") == cli.stdout()


@twin("expand --input angle --phi0 0 --order 6 --format json")
def _(cli, py):
    same_json(BUILTIN.expand(order=6, input="angle", s0={"phi": "0"}).json, cli)


@twin("expand --phi0 pi --order 4 --at alpha=1/5,beta=1/2,v0=1 --format latex")
def _(cli, py):
    assert BUILTIN.expand(order=4, s0={"phi": "pi"}, at={**TC, "v0": 1}).to_latex() == cli.stdout()


@twin("analyze --input angle", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.analyze(input="angle"), cli)


@twin("verify --input angle --svg /tmp/twistcar/verify.svg", json_flag=True)
def _(cli, py):
    python = BUILTIN.verify(orders=None, input="angle", svg=os.path.join(py, "verify.svg"))
    same_json(python, cli)
    assert filecmp.cmp(os.path.join(py, "verify.svg"), os.path.join(cli.dir, "verify.svg"), shallow=False)


@twin("paper-check")
def _(cli, py):
    assert twistcar.paper_check() == cli.stdout()


@twin('simplify "1/(1-alpha) - 1/(1-alpha)^2" --format latex')
def _(cli, py):
    assert twistcar.simplify("1/(1-alpha) - 1/(1-alpha)^2", format="latex") == cli.stdout()


@twin("expand --input torque --mode steady --order 4 --format json")
def _(cli, py):
    same_json(BUILTIN.expand(order=4, input="torque", mode="steady").json, cli)


@twin("expand --input torque --mode full --order 6 --at alpha=1/5,beta=1/2,v0=3", json_flag=True)
def _(cli, py):
    python = BUILTIN.expand(order=6, input="torque", mode="full", at={**TC, "v0": 3})
    same_json(python.json, cli)
    assert python.coefficients("vx", 2) and all(isinstance(t.coeff, Fraction) for t in python.terms("vx"))


@twin("average --at alpha=1/5,beta=1/2 --eps 0.25 --vbar0 3", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.average(at=TC, eps=0.25, vbar0=3), cli)


@twin("verify --input torque", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.verify(orders=None, input="torque"), cli)


@twin("verify --input torque --mode steady", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.verify(orders=None, input="torque", mode="steady"), cli)


@twin("verify --input torque --phi0 pi", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.verify(orders=None, input="torque", s0={"phi": "pi"}), cli)


# --- code generation ---

@twin("codegen --lang c --input angle --phi0 0 --order 10 --out /tmp/twistcar/generated")
def _(cli, py):
    out = os.path.join(py, "generated")
    paths = BUILTIN.codegen("c", out, order=10, input="angle", s0={"phi": "0"})
    cli.stdout()
    assert [os.path.basename(p) for p in paths] == ["angle_tc.h"]
    same_files(out, os.path.join(cli.dir, "generated"))


@twin("codegen --lang python --input torque --mode full --order 3 --out /tmp/twistcar/generated")
def _(cli, py):
    out = os.path.join(py, "generated")
    paths = BUILTIN.codegen("python", out, order=3, input="torque", mode="full")
    cli.stdout()
    assert len(paths) == 1 and paths[0].endswith(".py")
    same_files(out, os.path.join(cli.dir, "generated"))


@twin("codegen --solutions")
def _(cli, py):
    """Written elsewhere (--out): the test leaves the repository's files alone; the modules
    are the checked-in ones (the next twin), so they equal those the command line writes."""
    cli.process.kill()  # the example as written would regenerate the repository in place
    cli.process.communicate()
    out_cli, out_py = os.path.join(cli.dir, "solutions"), os.path.join(py, "solutions")
    command_line = CommandLine("codegen --solutions --out " + out_cli, cli.dir)
    report = twistcar.codegen_solutions(out=out_py)
    command_line.stdout()
    assert report.count("wrote ") == 4
    same_files(out_py, out_cli)
    for name in os.listdir(out_py):
        assert filecmp.cmp(os.path.join(out_py, name), os.path.join(ROOT, "crates", "solutions", "src", name),
                           shallow=False), name


@twin("codegen --solutions --check")
def _(cli, py):
    here = os.getcwd()
    try:
        os.chdir(ROOT)
        report = twistcar.codegen_solutions(check=True)
    finally:
        os.chdir(here)
    cli.process.communicate()
    repo = subprocess.run([BIN, "codegen", "--solutions", "--check"], cwd=ROOT, capture_output=True, text=True)
    assert repo.returncode == 0 and report == repo.stdout and report.startswith("up to date: ")


# --- sweeps ---

@twin("sweep --alpha 0.05:0.5:100 --beta 0.2:0.9:100 --eps 0.05:0.5:10 --t 0:20:10 --out /tmp/twistcar/sweep.csv")
def _(cli, py):
    rows = twistcar.sweep(BUILTIN, {"alpha": "0.05:0.5:100", "beta": "0.2:0.9:100"}, eps="0.05:0.5:10", t="0:20:10")
    cli.stdout()
    assert len(rows) == 10**6
    same_table(rows, os.path.join(cli.dir, "sweep.csv"))


@twin("sweep --source simulation --alpha 0.1:0.5:25 --beta 0.3:0.8:20 --v0 0.5 --eps 0.1:0.6:20 --out /tmp/twistcar/runs.csv")
def _(cli, py):
    rows = twistcar.sweep(BUILTIN, {"alpha": "0.1:0.5:25", "beta": "0.3:0.8:20", "v0": 0.5}, eps="0.1:0.6:20",
                          t="0:20:201", source="simulation")
    cli.stdout()
    same_table(rows, os.path.join(cli.dir, "runs.csv"))


SLEIGH_AXES = {"mp": "0.1:0.5:20", "vx0": "0:1:5"}


@twin("sweep --model sleigh-oscillator --axis mp=0.1:0.5:20 --axis vx0=0:1:5 --eps 0.05:0.2:4 --t 0:20:201 --order 6 --out /tmp/twistcar/sleigh.csv")
def _(cli, py):
    rows = twistcar.sweep("sleigh-oscillator", SLEIGH_AXES, eps="0.05:0.2:4", t="0:20:201", order=6)
    cli.stdout()
    assert len(rows) == 80400
    same_table(rows, os.path.join(cli.dir, "sleigh.csv"))


@twin("sweep --model sleigh-oscillator --source simulation --axis mp=0.1:0.5:20 --axis vx0=0:1:5 --eps 0.05:0.2:4 --t 0:20:201 --out /tmp/twistcar/sleigh-runs.csv")
def _(cli, py):
    rows = twistcar.sweep("sleigh-oscillator", SLEIGH_AXES, eps="0.05:0.2:4", t="0:20:201", source="simulation")
    cli.stdout()
    same_table(rows, os.path.join(cli.dir, "sleigh-runs.csv"))


# --- model files ---

SLEIGH_MODEL = twistcar.Model.load("sleigh-oscillator")
INERTIA = twistcar.Model.load("twistcar-inertia")
INERTIA_POINT = {**TC, "ib": "1/20", "mu": "1/10", "jf": "1/200", "v0": 1}


@twin("reduce   --model sleigh-oscillator")
def _(cli, py):
    assert SLEIGH_MODEL.reduce() == cli.stdout()


@twin("expand   --model twistcar-inertia --order 4 --at alpha=1/5,beta=1/2,ib=1/20,mu=1/10,jf=1/200,v0=1",
      json_flag=True)
def _(cli, py):
    same_json(INERTIA.expand(order=4, at=INERTIA_POINT).json, cli)


@twin("expand   --model sleigh-oscillator --order 4 --at ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=0", json_flag=True)
def _(cli, py):
    same_json(SLEIGH_MODEL.expand(order=4, at={**SLEIGH, "vx0": 0}).json, cli)


@twin("expand   --model twistcar-dissipative --at vx0=0 --order 2", json_flag=True)
def _(cli, py):
    same_json(twistcar.Model.load("twistcar-dissipative").expand(order=2, at={"vx0": 0}).json, cli)


@twin("simulate --model twistcar-dissipative --t-end 100 --format json --at-times 100")
def _(cli, py):
    same_simulation(twistcar.Model.load("twistcar-dissipative").simulate(t_end=100, times=[100]), cli)


@twin("simulate --model sleigh-oscillator --at mp=1/3,vx0=1/2 --t-end 20")
def _(cli, py):
    run = SLEIGH_MODEL.simulate(at={"mp": "1/3", "vx0": "1/2"}, t_end=20)
    same_samples(run, csv_columns(cli.stdout()))


@twin("verify   --model sleigh-oscillator", json_flag=True)
def _(cli, py):
    same_json(SLEIGH_MODEL.verify(orders=None), cli)


@twin("codegen  --model sleigh-oscillator --lang python --order 2 --mode full --out /tmp/twistcar/generated")
def _(cli, py):
    out = os.path.join(py, "generated")
    SLEIGH_MODEL.codegen("python", out, order=2, mode="full")
    cli.stdout()
    same_files(out, os.path.join(cli.dir, "generated"))


@twin("expand   --model sleigh-oscillator --mode full --order 3 --at ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1 --initial thetadot=eps/3",
      json_flag=True)
def _(cli, py):
    python = SLEIGH_MODEL.expand(order=3, mode="full", at={**SLEIGH, "vx0": 1}, initial={"thetadot": "eps/3"})
    same_json(python.json, cli)


@twin("verify   --model twistcar --at alpha=1/5,beta=1/2,vx0=4/5 --orders 1,2,3", json_flag=True)
def _(cli, py):
    same_json(twistcar.Model.load("twistcar").verify(orders=[1, 2, 3], at={**TC, "vx0": "4/5"}), cli)


@twin("expand   --model sleigh-oscillator --s0 psi=pi/2 --order 2", json_flag=True)
def _(cli, py):
    same_json(SLEIGH_MODEL.expand(order=2, s0={"psi": "pi/2"}).json, cli)


@twin("expand   --model twistcar-inertia --input torque --order 2 --at alpha=1/5,beta=1/2,ib=1/20,mu=1/10,jf=1/200,v0=1",
      json_flag=True)
def _(cli, py):
    same_json(INERTIA.expand(order=2, input="torque", at=INERTIA_POINT).json, cli)


@twin("verify   --model twistcar-inertia --input torque --mode steady --orders 1,2,3,4,5", json_flag=True)
def _(cli, py):
    same_json(INERTIA.verify(orders=[1, 2, 3, 4, 5], input="torque", mode="steady"), cli)


@twin("expand   --model twistcar-inertia --input torque --mode full --order 2 --at alpha=1/4,beta=2/3,ib=1/2,mu=1/2,jf=1/3,v0=2",
      json_flag=True)
def _(cli, py):
    at = {"alpha": "1/4", "beta": "2/3", "ib": "1/2", "mu": "1/2", "jf": "1/3", "v0": 2}
    python = INERTIA.expand(order=2, input="torque", mode="full", at=at)
    same_json(python.json, cli)
    assert python.sqrt_of == Fraction(1164681, 850084)
    assert any(isinstance(t.coeff, twistcar.Surd) for t in python.terms("vx"))


@twin("expand   --model sleigh-drag --input torque --mode full --order 2 --at ib=1/12,mp=1/4,b=1/2,r=1/4,cx=1/2,cw=5/2,c=1/5,vx0=0",
      json_flag=True)
def _(cli, py):
    at = {**SLEIGH, "cx": "1/2", "cw": "5/2", "c": "1/5", "vx0": 0}
    same_json(twistcar.Model.load("sleigh-drag").expand(order=2, input="torque", mode="full", at=at).json, cli)


# --- gaits ---

GAIT = "phi = sin(t) + 1/3*sin(3*t)"


@twin('expand   --gait "phi = sin(t) + 1/3*sin(3*t)" --order 4 --at alpha=1/5,beta=1/2,vx0=1', json_flag=True)
def _(cli, py):
    same_json(BUILTIN.expand(order=4, gait=GAIT, at={**TC, "vx0": 1}).json, cli)


@twin('simulate --gait "phi = sin(t) + 1/3*sin(3*t)" --amplitude 0.1')
def _(cli, py):
    same_samples(BUILTIN.simulate(gait=GAIT, eps=0.1), csv_columns(cli.stdout()))


@twin('verify   --model sleigh-oscillator --gait "psi = sin(t) + 1/2*cos(2*t)"', json_flag=True)
def _(cli, py):
    same_json(SLEIGH_MODEL.verify(orders=None, gait="psi = sin(t) + 1/2*cos(2*t)"), cli)


@twin("gait     --model sleigh-oscillator --harmonics 3", json_flag=True)
def _(cli, py):
    same_json(SLEIGH_MODEL.gait(harmonics=3), cli)


@twin("gait     --harmonics 2 --eps4", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.gait(harmonics=2, eps4=True), cli)


@twin("gait     --input torque --at alpha=1/5,beta=1/2,vx0=1", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.gait(input="torque", at={**TC, "vx0": 1}), cli)


@twin("gait     --harmonics 2 --at alpha=1/5,beta=1/2,vx0=1 --amplitude 0.5 --order 6", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.gait(harmonics=2, at={**TC, "vx0": 1}, amplitude=0.5, order=6), cli)


@twin('verify   --model snakeboard --gait "psi = sin(t)" --gait "phi = sin(t)"', json_flag=True)
def _(cli, py):
    same_json(twistcar.Model.load("snakeboard").verify(orders=None, gait=["psi = sin(t)", "phi = sin(t)"]), cli)


@twin('verify   --model snakeboard --input torque --torque "psi = sin(t)" --torque "phi = cos(t)" --at jb=1/3,jr=1/10,jw=1/100,vx0=1/2',
      json_flag=True)
def _(cli, py):
    board = twistcar.Model.load("snakeboard")
    at = {"jb": "1/3", "jr": "1/10", "jw": "1/100", "vx0": "1/2"}
    same_json(board.verify(orders=None, input="torque", torque=["psi = sin(t)", "phi = cos(t)"], at=at), cli)


@twin('expand   --phi0 "atan2(4, 3)" --order 4', json_flag=True)
def _(cli, py):
    same_json(BUILTIN.expand(order=4, s0={"phi": "atan2(4, 3)"}).json, cli)


@twin('verify   --phi0 "atan2(4, 3)" --at "alpha=1/5,beta=1/2,vx0=1;alpha=3/10,beta=7/10,vx0=1/2"', json_flag=True)
def _(cli, py):
    points = [{**TC, "vx0": 1}, {"alpha": "3/10", "beta": "7/10", "vx0": "1/2"}]
    same_json(BUILTIN.verify(orders=None, s0={"phi": "atan2(4, 3)"}, at=points), cli)


@twin("expand   --phi0 symbolic --order 2 --at alpha=1/5,beta=1/2,vx0=1", json_flag=True)
def _(cli, py):
    same_json(BUILTIN.expand(order=2, s0="symbolic", at={**TC, "vx0": 1}).json, cli)


@twin('geometry --model wheeled-snake --s0 s1=pi/2 --gait "s1 = cos(t)" --gait "s2 = sin(t)" --out /tmp/twistcar/geometry',
      json_flag=True)
def _(cli, py):
    snake = twistcar.Model.load("wheeled-snake")
    out = os.path.join(py, "geometry")
    python = snake.geometry(s0={"s1": "pi/2"}, gait=["s1 = cos(t)", "s2 = sin(t)"], out=out)
    document = cli.json()
    # The JSON names the directory it drew into: each side its own.
    assert json.dumps(python).replace(py, "DIR") == json.dumps(document).replace(cli.dir, "DIR")
    same_files(out, os.path.join(cli.dir, "geometry"))


def test_every_readme_example_has_a_twin():
    examples = readme_examples()
    assert len(examples) > 50
    assert sorted(set(examples) - set(TWINS)) == [], "README examples without a Python twin here"
    assert sorted(set(TWINS) - set(examples)) == [], "twins of examples the README no longer has"


@pytest.mark.parametrize("example", sorted(TWINS))
def test_the_python_twin_gives_the_command_lines_numbers(example, tmp_path):
    f, json_flag = TWINS[example]
    cli_dir, py = str(tmp_path / "cli"), str(tmp_path / "py")
    os.makedirs(py)
    command_line = CommandLine(example, cli_dir, ["--format", "json"] if json_flag else [])
    here = os.getcwd()
    os.chdir(py)  # where Python's side writes what the example writes to its current directory
    try:
        f(command_line, py)
    finally:
        os.chdir(here)
        if command_line.process.poll() is None:
            command_line.process.kill()
            command_line.process.communicate()
