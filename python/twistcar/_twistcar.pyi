"""The native half of the package (crates/python): the engine's command line, in process."""

from typing import Any, Dict, List, Tuple

__version__: str

class TwistcarError(Exception):
    """A failure the engine reports in one line: str(e) is the message."""

    code: int
    """2 for bad input, 1 for failed work (the command line's exit code)."""

def run(args: List[str]) -> str:
    """Runs `twistcar ARGS...` in this process (GIL released, Ctrl-C honoured); its standard output."""

def simulate_columns(args: List[str]) -> Tuple[List[str], bytearray, int, str]:
    """Runs `twistcar simulate ARGS...` in this process: (column names, the samples as
    native float64 bytes column after column, the number of samples, the JSON without samples)."""

def sweep_rows(args: List[str]) -> Tuple[List[str], bytearray]:
    """Runs `twistcar sweep ARGS...` in this process: (column names, the rows as native float64
    bytes, row after row)."""

def shipped() -> List[str]:
    """The names of the shipped models, the default vehicle first."""

def model_info(model: str) -> Dict[str, Any]:
    """What a model declares: name, description, parameters, shapes, defaults, domains, speed."""
