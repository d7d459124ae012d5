"""The output formats by name, and what a command hands them (`Output`).

A format is one module of `seecer.report` with a `render(out: Output) -> str | None`
function: the exact text it writes to stdout, or None when it has no document for
that kind of output (text has none for an input error: its message is on stderr).
The CLI picks the module by the format's name; adding a format is adding a module
and its name here.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TextIO

FORMATS = {
    "text": "seecer.report.text",
    "json": "seecer.report.json",
    "sarif": "seecer.report.sarif",
    "html": "seecer.report.html",
}

# The kinds of output: a result of `dec`, `sequence`, `verify` (plan), `check`
# (`result` is the pair (Loaded, ok)), an environment that contradicts a sequence
# or a plan, and an input error (`result` is the exception).
KINDS = (
    "dec",
    "sequence",
    "plan",
    "check",
    "sequence_inconsistency",
    "plan_inconsistency",
    "error",
)


@dataclass
class Output:
    """What a command produced, for the renderers."""

    kind: str
    result: Any
    exit_code: int = 0
    solver: str = ""  # `dec`: the SAT solver's name, which its reports print
    make_view: Callable[[], Any] | None = None  # the `ReportView` (HTML, SARIF)
    _view: Any = field(default=None, repr=False)

    def view(self) -> Any:
        """The neutral report view of the result, built once."""
        if self._view is None:
            if self.make_view is None:
                raise ValueError(f"no report view of a {self.kind} output")
            self._view = self.make_view()
        return self._view


def renderer(name: str) -> Callable[[Output], str | None]:
    """The `render` function of the format `name`."""
    return importlib.import_module(FORMATS[name]).render


def write(name: str, out: Output, stream: TextIO | None = None) -> bool:
    """Write `out` in the format `name` to `stream` (stdout); False when the format
    has no document for it."""
    doc = renderer(name)(out)
    if doc is None:
        return False
    (stream or sys.stdout).write(doc)
    return True
