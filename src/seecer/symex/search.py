"""Exploration of a program's paths by re-execution.

A path is the sequence of choices made at its decision points (a branch on a
symbolic Boolean, the value of a symbolic choice). Each run replays a prefix of
choices and explores beyond it, recording the options at every new decision;
a `Strategy` (`seecer.symex.strategy`) then picks the untried prefix to run
next: by default the deepest decision with an untried option (depth-first).
Re-execution keeps the interpreter simple (no state copying); the solver side
replays cheaply because its scopes are kept for the shared prefix (see
`seecer.verify.plan`).

How each run ended is data (`PathEnd`), and limits are checked here: a path
cut by a limit, a solver that gives up, or a search stopped early makes the
result incomplete, which the verdict reports as Unknown, never as Safe.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from seecer.stopping import Budget, Interrupted
from seecer.symex.strategy import DepthFirst, StrategyLike, make
from seecer.symex.strategy import untried as untried  # re-exported (depth-first task roots)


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


class Split(Exception):
    """The run reached the branching depth where the search is split into tasks."""


@dataclass
class Decision:
    label: str
    options: int
    chosen: int
    span: Any = None
    text: str = ""


@dataclass
class Decider:
    """Makes the choices of one run: replays `prefix`, then takes first feasible options
    (`feasible` None: every option is; the plan verifier filters its options before)."""

    prefix: Sequence[int]
    taken: list[Decision] = field(default_factory=list)
    split_at: int | None = None  # raise Split before the path branches once more than this
    branchings: int = 0

    def choose(
        self,
        label: str,
        options: Sequence[Any],
        feasible: Callable[[Any], bool | None] | None = None,
        span: Any = None,
        describe: Callable[[Any], str] = str,
    ) -> int:
        if feasible is None:
            feasible = _always
        k = len(self.taken)
        if not options:
            raise Infeasible()
        if k < len(self.prefix):
            i = self.prefix[k]
            if len(options) > 1:
                self.branchings += 1
            if k == len(self.prefix) - 1 and feasible(options[i]) is False:
                # The new branch point of this run: its option may have no model.
                self.taken.append(Decision(label, len(options), i, span, describe(options[i])))
                raise Infeasible()
            self.taken.append(Decision(label, len(options), i, span, describe(options[i])))
            return i
        if self.split_at is not None and len(options) > 1:
            if self.branchings >= self.split_at:
                raise Split()
            self.branchings += 1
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
    # The same path was run again after this record (a violation while other
    # properties were still open): the record is part of one path, not a path.
    continued: bool = False


@dataclass
class Limits:
    max_paths: int = 10_000
    timeout: float | None = None
    cancelled: Callable[[], bool] | None = None  # polled before every run
    # The run's budget, also checked inside paths (by whoever runs them): by
    # default one made from `timeout` and `cancelled` when the search starts.
    budget: Budget | None = None
    # Polled after every run that leaves work in the subtree: True ends the
    # exploration and leaves that work as tasks (`Exploration.tasks`), one per
    # untried sibling, in depth-first order (dynamic splitting on a cluster).
    hand_back: Callable[[], bool] | None = None


@dataclass
class Exploration:
    records: list[PathRecord] = field(default_factory=list)
    complete: bool = True
    stop_reason: str = ""
    runs: int = 0
    interrupted: bool = False  # stopped by a deadline or Ctrl-C (inside a path, maybe)
    stopped_at: int | None = None  # decisions made on the path the stop interrupted
    # Subtrees left to other explorations (split_at): (how many records came
    # before it in depth-first order, the prefix of choices that roots it).
    tasks: list[tuple[int, list[int]]] = field(default_factory=list)

    def count(self, end: PathEnd) -> int:
        return sum(1 for r in self.records if r.end is end)

    def count_infeasible(self) -> int:
        return self.count(PathEnd.INFEASIBLE)

    @property
    def paths(self) -> int:
        """Feasible paths explored (infeasible branches are not paths)."""
        return sum(1 for r in self.records if r.end is not PathEnd.INFEASIBLE and not r.continued)


def explore(
    run_path: Callable[[Decider], tuple[PathEnd, Any]],
    limits: Limits,
    stop_on: Callable[[PathRecord], bool] = lambda r: False,
    on_record: Callable[[Exploration, PathRecord], None] | None = None,
    root: Sequence[int] = (),
    split_at: int | None = None,
    again: Callable[[PathRecord], bool] = lambda r: False,
    start: Sequence[int] | None = None,
    strategy: StrategyLike = DepthFirst,
) -> Exploration:
    """Run every path, in the order of `strategy` (a `Strategy`, a factory of one, or
    a `--search` value; default depth-first); `stop_on(record)` ends the search
    early; `on_record` is told of every finished run (for progress displays).

    With `root`, only the paths that begin with those choices are explored (one
    task of a split search). With `split_at`, a run that would branch a
    `split_at`+1-th time is not followed: its subtree becomes a task in
    `Exploration.tasks`, positioned in the order of the search's records, for
    another exploration; the records plus the tasks' explorations cover exactly
    the paths of the whole (merged in depth-first order by `seecer.verify.parallel`,
    which therefore needs the depth-first strategy).

    `again(record)` runs the record's path once more (its decisions as the
    prefix) instead of moving on: a path that stopped at a violation is then
    followed past it, to check the properties that are still open there. With
    `start` (a path's choices), the search begins at that path and goes on
    through the rest of the tree (depth-first: the paths after it).
    """
    out = Exploration()
    floor = len(root)
    search = make(strategy)
    search.begin(list(root) if start is None else list(start), floor, rest=start is not None)
    budget = limits.budget or Budget(limits.timeout, limits.cancelled)
    while True:
        if out.paths >= limits.max_paths:
            out.complete = False
            out.stop_reason = f"path limit reached ({limits.max_paths} paths)"
            return out
        why = budget.reason()
        if why is not None:
            return mark_interrupted(out, why, None)
        prefix = search.next()
        if prefix is None:  # (not reached: the search returns once nothing is pending)
            return out
        decider = Decider(prefix, split_at=split_at)
        out.runs += 1
        try:
            end, detail = run_path(decider)
        except Interrupted as stop:
            return mark_interrupted(out, stop.reason, len(decider.taken))
        except Infeasible:
            end, detail = PathEnd.INFEASIBLE, None
        except Split:
            out.tasks.append((len(out.records), [d.chosen for d in decider.taken]))
            search.finished(decider.taken, None)
            if not search.pending():
                return out
            continue
        record = PathRecord(end, list(decider.taken), detail)
        out.records.append(record)
        if on_record is not None:
            on_record(out, record)
        if stop_on(record):
            search.finished(decider.taken, record)
            out.complete = not search.pending()
            if not out.complete:
                out.stop_reason = "stopped at the first counterexample"
            return out
        if again(record):
            record.continued = True
            search.again(decider.taken, record)
            continue
        search.finished(decider.taken, record)
        if not search.pending():
            return out
        if limits.hand_back is not None and limits.hand_back():
            out.tasks.extend((len(out.records), p) for p in search.left())
            return out


def mark_interrupted(out: Exploration, reason: str, decisions: int | None) -> Exploration:
    """`out`, marked as stopped by a deadline or Ctrl-C (`reason`) on a path after
    `decisions` decisions (None: between paths)."""
    out.complete = False
    out.interrupted = True
    out.stop_reason = reason
    out.stopped_at = decisions
    return out


def _always(_: Any) -> bool:
    return True
