"""The two SAT recipes seecer uses on any back end: unsat cores over clause
groups, and model enumeration with blocking clauses.

Both the one-shot reasoner (`seecer dec`), the incremental session and the
sequence verifier go through these, so a core or a model count means the same
thing everywhere.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Sequence
from typing import Protocol, TypeVar

from seecer.dec.backends import Backend

G = TypeVar("G", bound=Hashable)


class Enumerable(Protocol):
    """What the enumeration loop needs: a `Backend`, or a `Session` (whose blocking
    clauses go into its current scope)."""

    def solve(self, assumptions: Sequence[int] = ()) -> bool | None: ...

    def true_vars(self) -> set[int]: ...

    def add_clause(self, clause: Sequence[int]) -> None: ...


def unsat_core(backend: Backend, tagged: Iterable[tuple[Sequence[int], G]], top: int) -> list[G]:
    """The groups of an unsatisfiable core of the tagged clauses ([] if satisfiable).

    Each group gets a fresh selector variable (after `top`, the largest variable of
    the clauses) added negated to its clauses; one solve assuming all selectors
    and the solver's core over them name the groups. `backend` should be fresh:
    the clauses and selectors are added to it. Groups come back sorted.
    """
    pairs = list(tagged)
    groups = sorted({g for _, g in pairs})  # type: ignore[type-var]
    selector = {g: top + 1 + i for i, g in enumerate(groups)}
    backend.add_clauses([*c, -selector[g]] for c, g in pairs)
    if backend.solve(list(selector.values())) is not False:
        return []
    back = {v: g for g, v in selector.items()}
    return sorted(back[v] for v in set(backend.core()) if v in back)  # type: ignore[type-var]


def enumerate_models(
    target: Enumerable,
    over: Sequence[int],
    limit: int,
    on_model: Callable[[set[int]], None],
) -> bool:
    """Find models one by one, each distinct from the earlier ones on `over`.

    `on_model` gets each model's true variables; after it, a clause blocking that
    assignment of `over` is added. Stops after `limit` models (0: no limit).
    Returns True when every model was found (exhausted), False when the limit was
    reached or a call was not decided.
    """
    found = 0
    while True:
        if limit and found >= limit:
            return False
        result = target.solve()
        if result is None:
            return False
        if not result:
            return True
        true = target.true_vars()
        on_model(true)
        found += 1
        block = [-v if v in true else v for v in over]
        if not block:
            return True
        target.add_clause(block)
