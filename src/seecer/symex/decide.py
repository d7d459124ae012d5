"""Branch decisions of a path: the oracle the symbolic interpreter asks.

A branch on a symbolic Boolean, the value of a symbolic choice, a branch on an
external's value: each is one decision of the path (`Decider`), taken among
the options the path allows. Which options those are comes first from what the
path already knows (`Knowledge`, no solver call), then from the environment
(`ConstraintStore`, model enumeration). A decision is taken once per path: the
same value asked again gets the same answer.

Before any decision, the timepoint the path has open is closed (`close_timepoint`,
given by whoever builds timepoints): the question is asked of the path with that
timepoint's events, and a decision never lands inside a timepoint.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Any

from seecer.symex.path import PathState
from seecer.symex.store import ConstraintStore
from seecer.symex.values import FALSE, TRUE, Expr, SymBool, SymChoice


class Brancher:
    """Takes the decisions of the current path (`start` begins a path)."""

    def __init__(
        self,
        store: ConstraintStore,
        close_timepoint: Callable[[], None],
        describe_value: Callable[[Any], str] = str,
    ) -> None:
        self.store = store
        self.close_timepoint = close_timepoint
        self.describe_value = describe_value
        # The feasible options of each decision node, shared by every run (a node
        # is the path's choices before it plus the decision's label).
        self.options_cache: dict[tuple, list] = {}
        self.path: PathState | None = None

    def start(self, path: PathState) -> None:
        self.path = path

    # ------------------------------------------------------------ the oracle

    def truth(self, value: SymBool, span: Any) -> bool:
        """Which side of a branch on `value` this path takes."""
        path = self._path()
        memo = path.decided.get(value.expr)
        if memo is not None:
            return memo
        self.close_timepoint()
        cond = {True: value.expr, False: value.negate().expr}
        known = path.knowledge.value(value.expr)
        if known is not None:
            options = [known]  # the path's assumptions already decide it
        else:
            options = self.feasible_options(value.origin, [True, False], cond)
        i = path.decider.choose(
            value.origin or "branch", options, _always, span, lambda o: "true" if o else "false"
        )
        chosen = options[i]
        self.assume(cond[chosen])
        path.decided[value.expr] = chosen
        path.decided[value.negate().expr] = not chosen
        return chosen

    def branch_external(self, value: Any, span: Any) -> bool:
        """A branch on an external's value: both sides, no condition on the
        environment (the external may return anything); once per value and path."""
        label = f"external {value.name.lower()}"
        return self.pick(("external", value.serial), label, [True, False], span, _lower)

    def choose(self, value: SymChoice, span: Any) -> Any:
        """Which value of a symbolic choice this path takes."""
        path = self._path()
        memo = path.chosen.get(value)
        if memo is not None:
            return memo[0]
        self.close_timepoint()
        conds = {v: SymBool(e, value.origin).expr for v, e in value.options}
        forced = self._forced(conds)
        if forced is not None:
            options = [forced]
        else:
            options = self.feasible_options(value.origin, [v for v, _ in value.options], conds)
        label = value.origin or f"value of sort {value.sort}"
        i = path.decider.choose(label, options, _always, span, self.describe_value)
        chosen = options[i]
        self.assume(conds[chosen])
        path.chosen[value] = (chosen,)
        return chosen

    def pick(
        self,
        key: Hashable,
        label: str,
        options: Sequence[Any],
        span: Any,
        describe: Callable[[Any], str] | None = None,
    ) -> Any:
        """A decision among options the environment does not constrain (every one
        is a path), taken once per `key` and path."""
        path = self._path()
        if key in path.decided:
            return path.decided[key]
        self.close_timepoint()
        i = path.decider.choose(label, options, _always, span, describe or self.describe_value)
        path.decided[key] = options[i]
        return options[i]

    # ------------------------------------------------------------ feasibility

    def feasible_options(self, label: str, options: list, conds: dict[Any, Expr]) -> list:
        """The options whose condition the path allows, computed once per decision node.

        Found by model enumeration (`ConstraintStore.with_models`): k feasible
        options cost at most k+1 solver calls, and an option never explored is
        never an infeasible run. With no option at all, the path itself must be
        possible, or it is an inconsistency (`ensure_consistent`)."""
        path = self._path()
        key = (path.choices(), label)
        cached = self.options_cache.get(key)
        if cached is not None:
            return cached
        fixed = [o for o in options if conds[o] is TRUE]
        if fixed and len(fixed) == len(options):
            self.options_cache[key] = fixed
            return fixed
        known = path.knowledge
        open_ = [o for o in options if known.value(conds[o]) is not False]
        found = self.store.with_models(conds, open_)
        result = [o for o in options if o in found]
        if not result:
            self.store.ensure_consistent()  # no option at all: is the path itself possible?
        self.options_cache[key] = result
        return result

    def satisfiable(self, cond: Expr) -> bool | None:
        """Has the path a model of `cond`? (Constants need no solver.)"""
        if cond is TRUE:
            return True
        if cond is FALSE:
            return False
        return self.store.satisfiable(cond)

    def assume(self, cond: Expr) -> None:
        """Add `cond` to the path (known literals first: implied ones add nothing)."""
        if cond is TRUE:
            return
        knowledge = self._path().knowledge
        if knowledge.value(cond) is True:
            return  # implied by conditions already assumed on this path
        knowledge.learn(cond)
        self.store.assume(cond)

    def _forced(self, conds: dict[Any, Expr]) -> Any:
        """The one option of a choice the path's known literals leave, if they make it
        true (options known false are out; a known-true one holds in every model)."""
        known = self._path().knowledge
        left = [(o, known.value(c)) for o, c in conds.items()]
        left = [(o, v) for o, v in left if v is not False]
        if len(left) == 1 and left[0][1] is True:
            return left[0][0]
        return None

    def _path(self) -> PathState:
        if self.path is None:
            raise RuntimeError("Brancher.start was not called")
        return self.path


def _always(_: Any) -> bool:
    return True  # every option offered is feasible (computed before the choice)


def _lower(o: Any) -> str:
    return f"{o}".lower()
