"""Checking the properties on a path: safety after every timepoint, the goals and
the built-in properties at its end; a failure is a counterexample.

A check asks the session for a model of the path in which some property
instance is violated; such a model is the counterexample (initial state,
actions, inputs, path), and the path stops there (`PathStop`).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from seecer.dec.cnf import GF, Node, mk_or
from seecer.dec.domain import Domain, Sentence
from seecer.symex.path import PathState, PathStop
from seecer.symex.search import PathEnd
from seecer.verify.counterexample import Counterexample, Violation, evaluate, find_instance
from seecer.verify.path_report import actions_text, inputs_text, merged_steps, path_steps
from seecer.verify.plan_result import PlanCounterexample
from seecer.verify.slices import SafetySlices
from seecer.verify.store import SessionStore


class OpenProperties:
    """The properties without a counterexample yet (environment and built-in).

    With `shrinking` (the default search), a property with a counterexample is no
    longer checked, and the search stops once none is left; otherwise (`--all`,
    `--first`) every property stays open."""

    def __init__(self, names: Iterable[str], shrinking: bool) -> None:
        self.names: set[str] = set(names)
        self.shrinking = shrinking
        self.closed = False  # the last violation closed a property still open

    def is_open(self, name: str | None) -> bool:
        return (name or "?") in self.names or not self.shrinking

    def failed(self, names: list[str]) -> None:
        """Properties that now have a counterexample: later checks leave them out."""
        if self.shrinking:
            self.closed = bool(self.names.intersection(names))
            self.names.difference_update(names)


class PropertyChecker:
    """Checks properties on the current path of `store`'s session."""

    def __init__(self, dom: Domain, store: SessionStore, open_: OpenProperties) -> None:
        self.dom = dom
        self.store = store
        self.session = store.session
        self.open = open_
        self.counterexamples: list[PlanCounterexample] = []
        self._viol_cache: dict[tuple, GF] = {}
        self._slices: dict[frozenset, SafetySlices] = {}
        self.path: PathState | None = None

    def start(self, path: PathState) -> None:
        self.path = path

    def check(self, props: list[Sentence], kind: str) -> None:
        """Refute every violation of `props` (of `kind`, "safety" or "goal") on the
        path at the session's horizon, or stop the path with a counterexample."""
        props = [p for p in props if self.open.is_open(p.name)]
        if not props:
            return
        self.store.replay.sync()
        s = self.session
        any_viol = self._to_refute(kind, props)
        if any_viol is False:
            return
        lit = s.lit(any_viol)
        result = s.solve([lit])
        if result is None:
            raise PathStop(PathEnd.UNKNOWN)
        if not result:
            return
        if kind == "safety":
            self.store.replay.forget_last()  # not checked for the properties still open
        true = s.backend.true_vars()
        model = s.model()  # read before grounding more: new clauses void the model
        viols = {p.name: self._violation(p) for p in props}  # which properties fail
        violations: list[Violation] = []
        for p in props:
            if evaluate(viols[p.name], true):
                v = find_instance(self.dom, s.g, p, true, s.horizon)
                if v is None:
                    v = Violation(p.name or "?", p.kind, {}, s.horizon, p)
                violations.append(v)
        path = self._path()
        cx = PlanCounterexample(
            Counterexample(model, violations),
            inputs_text(path.taken),
            path_steps(path.taken),
            actions_text(path, self._holds(true)),
            {t: list(spans) for t, spans in path.action_spans.items() if t in path.actions},
            merged=merged_steps(path, self._holds(true)),
        )
        self._fail(cx, [v.property for v in violations])

    def builtin_violation(self, name: str, detail: str) -> None:
        """The path reached a run-time error or an uncaught failure: a counterexample
        of the built-in property, with a model of the path (initial state, actions)."""
        self.store.replay.sync()
        s = self.session
        result = s.solve()
        if result is None:
            raise PathStop(PathEnd.UNKNOWN)
        if result is False:
            self.store.inconsistent()
        true = s.backend.true_vars()
        model = s.model()
        violation = Violation(name, "built-in", {}, s.horizon, None, detail=detail)
        path = self._path()
        cx = PlanCounterexample(
            Counterexample(model, [violation]),
            inputs_text(path.taken),
            path_steps(path.taken),
            actions_text(path, self._holds(true)),
            merged=merged_steps(path, self._holds(true)),
        )
        self._fail(cx, [name])

    def _fail(self, cx: PlanCounterexample, names: list[str]) -> None:
        self.counterexamples.append(cx)
        self.open.failed(names)
        raise PathStop(PathEnd.VIOLATED, cx)

    def _holds(self, true: Any):
        return lambda cond: evaluate(self.store.build(cond), true)

    def _to_refute(self, kind: str, props: list[Sentence]) -> GF:
        """What a check at this horizon must refute: every violating instance, or
        for safety, only the instances not refuted at the horizon before.

        Safety is checked at every horizon of a path, in order, with the scopes of
        the path so far; when the session's clauses only grow from one horizon to
        the next (`Session.grows_from`), an instance (an identical ground formula)
        refuted at h-1 has no model at h either. An instance whose ground form
        changes with the horizon (e.g. it quantifies over time) is a new formula,
        so it is checked again. The new instances come from `SafetySlices`, which
        grounds only the last timepoints' slices: O(1) per timepoint."""
        s = self.session
        h = s.horizon
        names = frozenset(p.name or "?" for p in props)
        if kind != "safety":
            key = ("to refute", kind, h, names)
            g = self._viol_cache.get(key)
            if g is None:
                g = mk_or(disjuncts(self._violation(p) for p in props))
                self._viol_cache[key] = g
            return g
        safe_through = self._path().safe_through
        incremental = safe_through == h - 1 and h > s.tmin and s.grows_from(h - 1)
        key = ("to refute", kind, h, incremental, names)
        g = self._viol_cache.get(key)
        if g is not None:
            return g
        slices = self._slices.get(names)
        if slices is None:  # one per set of properties checked (the set only shrinks)
            slices = self._slices[names] = SafetySlices(s, props)
        instances = None
        if incremental:
            try:
                instances = slices.new_instances()
            except KeyError:  # h-1 was not ground here (a worker that replayed it)
                instances = None
        if instances is None:
            instances = slices.instances()
        g = self._viol_cache[key] = mk_or(instances)
        return g

    def _violation(self, prop: Sentence) -> GF:
        key = (prop.name, self.session.horizon)
        g = self._viol_cache.get(key)
        if g is None:
            g = self.session.ground(prop.formula, False)
            self._viol_cache[key] = g
        return g

    def _path(self) -> PathState:
        assert self.path is not None, "PropertyChecker.start was not called"
        return self.path


def disjuncts(formulas) -> list:
    """The instances of a disjunction of violations (its top-level disjuncts)."""
    out = []
    for g in formulas:
        if g is False:
            continue
        if isinstance(g, Node) and g.op == "or":
            out.extend(g.kids)
        else:
            out.append(g)
    return out
