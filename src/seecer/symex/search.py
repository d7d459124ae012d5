"""Depth-first exploration of a program's paths by re-execution.

A path is the sequence of choices made at its decision points (a branch on a
symbolic Boolean, the value of a symbolic choice). Each run replays a prefix of
choices and explores beyond it, recording the options at every new decision;
the explorer then backtracks to the deepest decision with an untried option.
Re-execution keeps the interpreter simple (no state copying); the solver side
replays cheaply because its scopes are kept for the shared prefix (see
`seecer.verify.plan`).

How each run ended is data (`PathEnd`), and limits are checked here: a path
cut by a limit, a solver that gives up, or a search stopped early makes the
result incomplete, which the verdict reports as Unknown, never as Safe.
"""

from __future__ import annotations

import enum
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any


class PathEnd(enum.Enum):
    DONE = "done"  # ran to the end, properties checked
    VIOLATED = "violated"  # a property failed on this path
    INFEASIBLE = "infeasible"  # the chosen branch has no model (not a path)
    INCONSISTENT = "inconsistent"  # the environment contradicts the path's actions
    CUT = "cut"  # a limit (steps, depth) stopped the path
    UNKNOWN = "unknown"  # the solver could not decide
    ERROR = "error"  # the plan failed to run (a located error)


class Infeasible(Exception):
    """The option chosen on replay has no model: abandon the run."""


@dataclass
class Decision:
    label: str
    options: int
    chosen: int
    span: Any = None
    text: str = ""


@dataclass
class Decider:
    """Makes the choices of one run: replays `prefix`, then takes first feasible options."""

    prefix: Sequence[int]
    taken: list[Decision] = field(default_factory=list)

    def choose(
        self,
        label: str,
        options: Sequence[Any],
        feasible: Callable[[Any], bool | None],
        span: Any = None,
        describe: Callable[[Any], str] = str,
    ) -> int:
        k = len(self.taken)
        if not options:
            raise Infeasible()
        if k < len(self.prefix):
            i = self.prefix[k]
            if k == len(self.prefix) - 1 and feasible(options[i]) is False:
                # The new branch point of this run: its option may have no model.
                self.taken.append(Decision(label, len(options), i, span, describe(options[i])))
                raise Infeasible()
            self.taken.append(Decision(label, len(options), i, span, describe(options[i])))
            return i
        for i, opt in enumerate(options):
            if feasible(opt) is not False:
                self.taken.append(Decision(label, len(options), i, span, describe(opt)))
                return i
        raise Infeasible()


@dataclass
class PathRecord:
    end: PathEnd
    decisions: list[Decision]
    detail: Any = None


@dataclass
class Limits:
    max_paths: int = 10_000
    timeout: float | None = None


@dataclass
class Exploration:
    records: list[PathRecord] = field(default_factory=list)
    complete: bool = True
    stop_reason: str = ""
    runs: int = 0

    def count(self, end: PathEnd) -> int:
        return sum(1 for r in self.records if r.end is end)

    def count_infeasible(self) -> int:
        return self.count(PathEnd.INFEASIBLE)

    @property
    def paths(self) -> int:
        """Feasible paths explored (infeasible branches are not paths)."""
        return sum(1 for r in self.records if r.end is not PathEnd.INFEASIBLE)


def explore(
    run_path: Callable[[Decider], tuple[PathEnd, Any]],
    limits: Limits,
    stop_on: Callable[[PathRecord], bool] = lambda r: False,
    on_record: Callable[[Exploration, PathRecord], None] | None = None,
) -> Exploration:
    """Run every path depth-first; `stop_on(record)` ends the search early;
    `on_record` is told of every finished run (for progress displays)."""
    out = Exploration()
    prefix: list[int] = []
    start = _time.perf_counter()
    while True:
        if out.paths >= limits.max_paths:
            out.complete = False
            out.stop_reason = f"path limit reached ({limits.max_paths} paths)"
            return out
        if limits.timeout is not None and _time.perf_counter() - start > limits.timeout:
            out.complete = False
            out.stop_reason = f"timeout after {limits.timeout:g} s"
            return out
        decider = Decider(prefix)
        out.runs += 1
        try:
            end, detail = run_path(decider)
        except Infeasible:
            end, detail = PathEnd.INFEASIBLE, None
        record = PathRecord(end, list(decider.taken), detail)
        out.records.append(record)
        if on_record is not None:
            on_record(out, record)
        if stop_on(record):
            out.complete = _exhausted(decider.taken)
            if not out.complete:
                out.stop_reason = "stopped at the first counterexample"
            return out
        nxt = _backtrack(decider.taken)
        if nxt is None:
            return out
        prefix = nxt


def _backtrack(taken: list[Decision]) -> list[int] | None:
    for k in range(len(taken) - 1, -1, -1):
        d = taken[k]
        if d.chosen + 1 < d.options:
            return [x.chosen for x in taken[:k]] + [d.chosen + 1]
    return None


def _exhausted(taken: list[Decision]) -> bool:
    return _backtrack(taken) is None
