"""The native half of the package (crates/python): the engine's command line, in process."""

from typing import Any, Dict, List

__version__: str

class TwistcarError(Exception):
    """A failure the engine reports in one line: str(e) is the message."""

    code: int
    """2 for bad input, 1 for failed work (the command line's exit code)."""

def run(args: List[str]) -> str:
    """Runs `twistcar ARGS...` in this process (GIL released, Ctrl-C honoured); its standard output."""

def shipped() -> List[str]:
    """The names of the shipped models, the default vehicle first."""

def model_info(model: str) -> Dict[str, Any]:
    """What a model declares: name, description, parameters, shapes, defaults, domains, speed."""
