"""The CPL front end: a Common Lisp reader, an expand-and-check pass to a small core
language, and a concrete interpreter of that core (a test oracle).

    forms = read_file("plan.lisp")        # reader.py: forms with spans
    program = expand_program(forms)       # expand.py: core.Program, located CplErrors
    trace = run(program, "entry", [], world)  # interp.py: performs, prints, result

Nothing here knows about solvers. The special forms see the expander through the
`context.ExpansionContext` protocol; the forms allowed only at top level are listed
once, in `toplevel`.

May import: `seecer.errors`, `seecer.source`, `seecer.stopping` and itself. Nothing
from `seecer.dec`, `seecer.symex`, `seecer.verify`, `seecer.report`, `seecer.api` or
`seecer.cli` (tests/test_layers.py checks it).
"""

from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.expand import expand_program
from seecer.cpl.interp import CplFailure, Trace, World, run
from seecer.cpl.reader import read_file, read_text

__all__ = [
    "CplError",
    "CplFailure",
    "StepLimit",
    "Trace",
    "World",
    "expand_program",
    "read_file",
    "read_text",
    "run",
]
