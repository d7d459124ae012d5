"""The state of one path of the search, by name.

A run of the plan follows one path: the decisions it takes (`Decider`), what
those decisions let it know without a solver (`Knowledge`), the memo of
branches already decided on it (a value is decided once per path), the
actions of each timepoint built so far, the timepoint still open (performs of
one `cpl:par` share it until the next decision closes it) and the horizon up to
which safety has been checked. The verifier starts a fresh `PathState` for
every run; nothing else holds per-path state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from seecer.symex.knowledge import Knowledge
from seecer.symex.search import Decider, Decision, PathEnd
from seecer.symex.values import Expr, SymChoice


class PathStop(Exception):
    """The path ends here: how (`end`) and what its record keeps (`detail`)."""

    def __init__(self, end: PathEnd, detail: Any = None) -> None:
        super().__init__(end.value)
        self.end = end
        self.detail = detail


@dataclass
class OpenTimepoint:
    """The timepoint being built: its events with their conditions, for each
    perform the condition under which one of its options happens, and the
    conditions under which no event happens (a merged branch's padding)."""

    step: int
    entries: list[tuple[Any, Expr]]
    defined: list[Expr]
    empty: list[Expr] = field(default_factory=list)


@dataclass
class PathState:
    """Everything one run knows about the path it follows."""

    decider: Decider
    safe_through: int  # safety is refuted on this path up to this horizon
    decided: dict[Any, Any] = field(default_factory=dict)  # branch -> outcome on this path
    chosen: dict[SymChoice, tuple] = field(default_factory=dict)  # choice -> (value,)
    knowledge: Knowledge = field(default_factory=Knowledge)
    actions: dict[int, list[tuple[Any, Expr]]] = field(default_factory=dict)  # closed timepoints
    action_spans: dict[int, list[Any]] = field(default_factory=dict)  # the performs' spans
    open_timepoint: OpenTimepoint | None = None
    # Branches and symbolic performs merged on this path instead of splitting:
    # (kind "branch" or "perform", span, timepoint or None, [(what, condition)]).
    merges: list[tuple[str, Any, int | None, list[tuple[str, Expr]]]] = field(default_factory=list)

    @property
    def taken(self) -> list[Decision]:
        """The decisions taken so far, in order."""
        return self.decider.taken

    def choices(self) -> tuple[int, ...]:
        """The path so far as the option chosen at each decision (a cache key)."""
        return tuple(d.chosen for d in self.decider.taken)

    def last_step(self) -> int:
        """The last timepoint with actions (0 before any)."""
        return max(self.actions, default=0)
