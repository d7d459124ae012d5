"""What a plan verification is asked (`PlanOptions`) and what it answers
(`PlanResult`, with its counterexamples and the path steps they show)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from seecer.cpl.errors import CplError
from seecer.dec.domain import Sentence
from seecer.symex.search import Exploration
from seecer.verify.counterexample import Counterexample
from seecer.verify.verdict import Verdict


@dataclass
class PlanOptions:
    entry: str = "main"
    inputs: dict[str, str] = field(default_factory=dict)
    only: list[str] | None = None
    all: bool = False  # collect every counterexample (each path stops at its violation)
    # Stop at the first counterexample (the paper's Table 1); by default the search
    # goes on until every property that can fail has a counterexample.
    first: bool = False
    max_steps: int = 100_000
    max_paths: int = 10_000
    max_depth: int = 1000
    timeout: float | None = None
    backend: str = "pysat"
    solver: str = "cadical153"
    jobs: int = 1  # worker processes for the path search (1: search in this process)
    split_at: int | None = None  # branchings searched before splitting (None: by jobs)
    merge: bool = True  # merge pure branches and symbolic performs instead of splitting
    # also merge branches whose sides assign variables (guarded values) or perform
    # (the shorter side padded with empty timepoints, where that is exact), unless
    # the plan decides on a written variable later (`seecer.symex.hot`)
    merge_assignments: bool = True
    merge_all: bool = False  # merge those branches even where the heuristic splits
    allow_failure: bool = False  # turn the built-in properties (BUILTINS) off
    # The order paths are explored in (`seecer.symex.strategy.parse_search`): dfs, bfs,
    # random[:SEED]; a split search (jobs > 1, a cluster) is depth-first only.
    search: str = "dfs"
    started: float | None = None  # perf_counter() when the run began (the timeout counts from it)


# Built-in properties of every plan, on by default (`--only` may name them,
# `--allow-failure` turns them off): a run-time error (a type error, a wrong
# arity, ...) is never reached, and no plan failure escapes the entry function.
NO_RUNTIME_ERROR = "NoRuntimeError"
NO_UNCAUGHT_FAILURE = "NoUncaughtFailure"
BUILTINS = (NO_RUNTIME_ERROR, NO_UNCAUGHT_FAILURE)


@dataclass(frozen=True)
class Aborted:
    """How a path ended that reached a run-time error or an uncaught failure while
    the built-in property for it was not checked (`--allow-failure`, `--only`)."""

    builtin: str  # NO_RUNTIME_ERROR or NO_UNCAUGHT_FAILURE
    text: str


class Unsupported(CplError):
    """A plan the verifier cannot execute symbolically (a located limitation, exit 2)."""


@dataclass
class PathStep:
    """One decision on a path: where, what was decided."""

    file: str
    line: int
    column: int
    what: str
    source: str = ""

    def to_json(self) -> dict:
        return {
            "file": self.file,
            "line": self.line,
            "column": self.column,
            "outcome": self.what,
            "source": self.source,
        }


@dataclass
class MergedStep:
    """A branch or a symbolic perform the path merged instead of splitting on it,
    and which side held in the counterexample's model.

    A branch on a symbolic test whose sides only compute a value is merged into
    one value (veritesting, `seecer.symex.merge`); a perform of a symbolic
    designator performs every designator it stands for, each under its condition
    (`perform_options`). The path has no decision there; the model picks a side:
    `taken` is `then` or `else` for a `branch` (the truth of the test written on
    that line), and the designator performed (as Lisp prints it) for a `perform`."""

    file: str
    line: int
    column: int
    kind: str  # "branch", "joined" (its sides assigned or performed) or "perform"
    taken: str
    source: str = ""  # the plan line, as for a PathStep
    time: int | None = None  # a perform: the timepoint of its event


@dataclass
class PlanCounterexample:
    counterexample: Counterexample
    inputs: dict[str, str]
    path: list[PathStep]
    actions: dict[int, list[str]]
    # Where each timepoint's performs are in the plan (for reports that link an
    # action to its plan line; several for the performs of one `cpl:par`).
    action_spans: dict[int, list[Any]] = field(default_factory=dict)
    # The branches and performs the path merged, with the side the model took, in
    # the order the run met them (reports show them with the decisions).
    merged: list[MergedStep] = field(default_factory=list)


@dataclass
class PlanResult:
    verdict: Verdict
    exploration: Exploration
    counterexamples: list[PlanCounterexample]
    properties: list[Sentence]
    reasons: list[str]
    solver_calls: int
    ground_seconds: float
    solve_seconds: float
    total_seconds: float
    inconsistency: Any = None
    builtins: list[str] = field(default_factory=list)  # the built-in properties checked
    notes: list[str] = field(default_factory=list)  # paths that ended in an unchecked error
    # Every property was checked on every path until it had a counterexample (the
    # search was neither stopped early nor cut): a property without one holds.
    searched_all: bool = False

    @property
    def paths(self) -> int:
        return self.exploration.paths

    @property
    def counterexample(self) -> PlanCounterexample | None:
        return self.counterexamples[0] if self.counterexamples else None
