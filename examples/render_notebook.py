"""Renders examples/quickstart.py as the notebook examples/quickstart.ipynb.

    python3 examples/render_notebook.py           # run the cells, write the notebook with outputs
    python3 examples/render_notebook.py --check   # exit 1 if the notebook's cells are not the script's

The script's `# %%` lines start code cells and `# %% [markdown]` lines markdown cells (the
percent format Jupyter, VS Code and jupytext read). Rendering runs the code cells in order in
one namespace, as the kernel would, and keeps what each printed and the figure the last one
wrote, so the notebook reads with its results on GitHub. --check compares the cells only: the
outputs hold numbers and a PNG of this machine's Matplotlib.
"""

import base64
import contextlib
import io
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "quickstart.py")
NOTEBOOK = os.path.join(HERE, "quickstart.ipynb")


def cells(text):
    """(kind, source) of each cell of a percent-format script."""
    out = []
    for line in text.splitlines():
        if line.startswith("# %%"):
            out.append(["markdown" if "[markdown]" in line else "code", []])
        elif out:
            out[-1][1].append(line)
    result = []
    for kind, lines in out:
        while lines and not lines[-1].strip():
            lines.pop()
        while lines and not lines[0].strip():
            lines.pop(0)
        if kind == "markdown":
            lines = [line[2:] if line.startswith("# ") else line.lstrip("#") for line in lines]
        result.append((kind, "\n".join(lines)))
    return result


def notebook(script_cells, outputs=None):
    """The nbformat 4 document of `script_cells`, with `outputs[i]` for code cell i."""
    body = []
    for i, (kind, source) in enumerate(script_cells):
        lines = [line + "\n" for line in source.split("\n")]
        lines[-1] = lines[-1].rstrip("\n")
        cell = {"cell_type": kind, "id": f"cell-{i}", "metadata": {}, "source": lines}
        if kind == "code":
            cell["execution_count"] = None
            cell["outputs"] = (outputs or {}).get(i, [])
        body.append(cell)
    return {
        "cells": body,
        "metadata": {
            "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
            "language_info": {"name": "python"},
        },
        "nbformat": 4,
        "nbformat_minor": 5,
    }


def run_cells(script_cells, out_dir):
    """Runs the code cells in one namespace; each one's outputs (what it printed; the figure
    for the cell that wrote it)."""
    os.environ["QUICKSTART_OUT"] = out_dir
    namespace = {"__name__": "quickstart"}
    outputs = {}
    for i, (kind, source) in enumerate(script_cells):
        if kind != "code":
            continue
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            exec(compile(source, f"quickstart.py cell {i}", "exec"), namespace)
        cell = []
        if printed.getvalue():
            text = printed.getvalue().replace(out_dir + os.sep, "")
            cell.append({"name": "stdout", "output_type": "stream", "text": text.splitlines(keepends=True)})
        figure = namespace.get("figure")
        if figure and "savefig" in source:
            png = base64.b64encode(open(figure, "rb").read()).decode()
            cell.append({"data": {"image/png": png, "text/plain": ["<Figure>"]}, "metadata": {},
                         "output_type": "display_data"})
        outputs[i] = cell
    return namespace, outputs


def check():
    expected = notebook(cells(open(SCRIPT, encoding="utf-8").read()))
    actual = json.load(open(NOTEBOOK, encoding="utf-8"))
    strip = lambda nb: [(c["cell_type"], "".join(c["source"])) for c in nb["cells"]]
    if strip(expected) != strip(actual):
        print(f"{NOTEBOOK} is not {SCRIPT} rendered: run python3 examples/render_notebook.py", file=sys.stderr)
        return 1
    return 0


def main():
    if sys.argv[1:] == ["--check"]:
        return check()
    import tempfile

    script_cells = cells(open(SCRIPT, encoding="utf-8").read())
    with tempfile.TemporaryDirectory() as out_dir:
        _, outputs = run_cells(script_cells, out_dir)
    with open(NOTEBOOK, "w", encoding="utf-8") as f:
        json.dump(notebook(script_cells, outputs), f, indent=1, ensure_ascii=False)
        f.write("\n")
    print("wrote", NOTEBOOK)
    return 0


if __name__ == "__main__":
    sys.exit(main())
