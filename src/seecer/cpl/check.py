"""`seecer check`: read, expand and check plan files without an environment; and the
same loading for `seecer verify` (problems and externals printed, entry resolved).

Text output: every problem as `file:line:col: message` (warnings say `warning:`), then
every external as `file:line:col: note: external function NAME`, then one summary line.
JSON output: `{"ok", "errors": [{"file","line","col","message"}],
"externals": [{"name","file","line","col"}], "functions", "supported"}`.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Sequence
from typing import TextIO

from seecer.cpl import core as c
from seecer.cpl.errors import CplError
from seecer.cpl.load import External, Loaded, load_plan_files
from seecer.cpl.reader import features_with
from seecer.errors import SeecerError


def plan_features(add: Iterable[str] = (), remove: Iterable[str] = ()) -> frozenset[str]:
    """The reader features for `--feature` / `--no-feature`."""
    return features_with(add, remove)


def check_plan(
    paths: Sequence[str],
    entry: str | None = None,
    features: Iterable[str] | None = None,
    strict: bool = False,
) -> tuple[Loaded, bool]:
    """Run `seecer check`: the loaded files and whether the code is supported (the
    report package writes them: `report.text.check`, `report.json.check`)."""
    loaded = load_plan_files(paths, features, entry, strict)
    known = loaded.entry in loaded.program.functions or loaded.entry in loaded.failed
    if entry is not None and not known:
        loaded.errors.append(CplError(f"the plan has no function {entry} (use --entry)"))
    return loaded, not loaded.errors


def external_note(x: External) -> str:
    """`file:line:col: note: external function NAME` (first use)."""
    return f"{x.span}: note: external {x.kind} {x.shown.lower()}"


def summary(loaded: Loaded) -> str:
    n_err, n_warn, n_ext = len(loaded.errors), len(loaded.warnings), len(loaded.externals)
    verdict = "supported" if not n_err else "not supported"
    return (
        f"{verdict}: {loaded.supported} of {loaded.functions} functions expand, "
        f"{n_err} error{'s' * (n_err != 1)}, {n_warn} warning{'s' * (n_warn != 1)}, "
        f"{n_ext} external{'s' * (n_ext != 1)}"
    )


def load_for_verify(
    paths: Sequence[str],
    entry: str,
    features: Iterable[str] | None,
    strict: bool,
    err: TextIO | None = None,
) -> tuple[c.Program, str, list[External]]:
    """Load plan files for `seecer verify`: problems and externals go to `err`; any
    error is raised (exit 2) after all are printed.  Returns the program, the entry's
    canonical name and the externals."""
    err = err or sys.stderr
    loaded = load_plan_files(paths, features, entry, strict)
    for w in loaded.warnings:
        print(f"{w.span}: warning: {w.message}", file=err)
    for x in loaded.externals:
        print(external_note(x), file=err)
    if loaded.errors:
        for e in loaded.errors[:-1]:
            print(str(e), file=err)
        last = loaded.errors[-1]
        raise SeecerError(last.message, last.span)
    assert loaded.entry is not None
    return loaded.program, loaded.entry, loaded.externals
