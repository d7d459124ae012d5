"""The world as a plan under verification sees it: performs build timepoints,
function calls read DEC functions, externals are overridden by the binding.

Every `perform` at plan step t becomes `Happens(E, t)` (nothing else happens at
t) and the horizon grows to t+1; the performs of one `cpl:par` share their
timepoint. A timepoint stays open until the path's next decision or its end
closes it (`close_timepoint`): then its events happen and safety is checked.
"""

from __future__ import annotations

from typing import Any

from seecer.cpl.values import from_plain, lisp_text
from seecer.dec.domain import Domain, Sentence
from seecer.dec.ir import format_value
from seecer.errors import SeecerError
from seecer.symex.decide import Brancher
from seecer.symex.engine import NOT_HANDLED
from seecer.symex.padding import PendingPerform
from seecer.symex.path import OpenTimepoint, PathState, PathStop
from seecer.symex.search import Infeasible, PathEnd
from seecer.symex.values import (
    FALSE,
    TRUE,
    Expr,
    Failed,
    SymBool,
    SymChoice,
    atom,
    conj,
    disj,
    negation,
)
from seecer.verify.binding import Mapper
from seecer.verify.checks import PropertyChecker
from seecer.verify.plan_result import Unsupported
from seecer.verify.store import SessionStore

_EMPTY = "empty"  # the option of a merged branch's timepoint where nothing happens


class PlanWorld:
    """The `SymWorld` of the symbolic interpreter for one verification run."""

    def __init__(
        self,
        dom: Domain,
        mapper: Mapper,
        store: SessionStore,
        checker: PropertyChecker,
        safety: list[Sentence],
        max_depth: int,
        properties: list[Sentence] | None = None,
    ) -> None:
        self.dom = dom
        self.mapper = mapper
        self.store = store
        self.session = store.session
        self.checker = checker
        self.safety = safety
        self.max_depth = max_depth
        self.returnval = dom.symbols.get("ReturnVal")
        self.brancher: Brancher | None = None  # set by the verifier (it closes our timepoints)
        self.external_specs: dict = {}  # canonical external name -> ExternalSpec
        self._perform_checks: dict[tuple, bool] = {}
        self.path: PathState | None = None
        self.noted: list[str] = []  # assumptions a run rested on (taken by the verifier)
        self._properties = safety if properties is None else properties
        self._padding: list[str | None] = []  # why an empty timepoint may be seen (once)

    def start(self, path: PathState) -> None:
        self.path = path

    # ------------------------------------------------------------ performs

    def perform(self, plain: dict, step: int, span) -> Any:
        try:
            event = self.mapper.event_for(plain, "perform")
        except SeecerError as exc:
            raise SeecerError(exc.message, span) from None
        self._pend(step, [(event, TRUE)], TRUE, span)
        return self._return_value(step)

    def perform_options(self, options: list[tuple[dict, Any]], step: int, span) -> Any:
        """A perform whose designator is symbolic: the event of the option whose
        condition holds happens, so one path stands for every option, exactly as
        the paths a split on the designator's values would follow (see
        `close_timepoint`).

        That needs, on this path: no option is a failure, and no two options hold
        together (or two events would happen at once where a split has one);
        otherwise the path splits (NOT_HANDLED)."""
        if self.session.rebuild:
            return NOT_HANDLED  # conditions are over one grounding's variables
        path = self._path()
        failing = disj(cond for plain, cond in options if isinstance(plain, Failed))
        events = []
        for plain, cond in options:
            if isinstance(plain, Failed):
                continue
            try:
                events.append((self.mapper.event_for(plain, "perform"), cond))
            except SeecerError:
                return NOT_HANDLED  # split: report the error only where it can happen
        entries = by_event(events)
        conds = [c for _, c in entries]
        both = [conj((a, b)) for i, a in enumerate(conds) for b in conds[i + 1 :]]
        refute = disj([failing, *both])
        if refute is not FALSE and path.knowledge.value(refute) is not False:
            if path.open_timepoint is not None and path.open_timepoint.step == step:
                return NOT_HANDLED  # a PAR sibling: no solver call inside the timepoint
            self.close_timepoint()
            key = (path.choices(), "perform", step)
            ok = self._perform_checks.get(key)
            if ok is None:
                ok = self._perform_checks[key] = self._brancher().satisfiable(refute) is False
            if not ok:
                return NOT_HANDLED
        self._pend(step, entries, disj(conds), span)
        shown = [(lisp_text(from_plain(p)), c) for p, c in options if not isinstance(p, Failed)]
        path.merges.append(("perform", span, step, shown))
        return self._return_value(step)

    def pads(self) -> bool:
        """May a merged branch pad a side with empty timepoints? Only when neither
        the environment nor the checked properties can see one (`dec.stutter`)."""
        if not self._padding:
            from seecer.dec.stutter import empty_timepoint_visible

            self._padding.append(empty_timepoint_visible(self.dom, self._properties))
        return self._padding[0] is None and not self.session.rebuild

    def performed_value(self, step: int) -> Any:
        return self._return_value(step)

    def perform_steps(self, pendings: list[PendingPerform]) -> bool:
        """The timepoints of a merged branch whose sides perform (`symex.padding`):
        at each, an option's event happens exactly when its condition holds and
        nothing happens where the side that runs has no action there. False (and
        nothing done, so the branch splits) when padding is not exact here, a
        timepoint is past --max-depth, or an option maps to no event."""
        if not self.pads():
            return False
        mapped = []
        for p in pendings:
            if p.step >= self.max_depth:
                return False
            try:
                events = [(self.mapper.event_for(plain, "perform"), c) for plain, c in p.options]
            except SeecerError:
                return False  # split: report the error only where it can happen
            mapped.append((p, by_event(events)))
        path = self._path()
        for p, entries in mapped:
            self._pend(p.step, entries, TRUE, p.span, p.empty)
            shown = [(lisp_text(from_plain(plain)), c) for plain, c in p.options]
            if p.empty is not FALSE:
                shown.append(("(no action)", p.empty))
            path.merges.append(("perform", p.span, p.step, shown))
        return True

    def merged_branch(self, span: Any, when_true: Expr, kind: str = "branch") -> None:
        """A branch merged into one value, or (`joined`) one whose sides assigned or
        performed and went on as one path (for reports: which side a model takes)."""
        self._path().merges.append(
            (kind, span, None, [("then", when_true), ("else", negation(when_true))])
        )

    def _pend(
        self, step: int, entries: list[tuple], defined: Any, span, empty: Expr = FALSE
    ) -> None:
        """Add events to the timepoint being built (performs of one PAR share it);
        `empty`: when none of them happens (a merged branch's padding)."""
        path = self._path()
        tp = path.open_timepoint
        if tp is not None and tp.step == step:
            tp.entries.extend(entries)
            tp.defined.append(defined)
            if empty is not FALSE:
                tp.empty.append(empty)
            path.action_spans.setdefault(step, []).append(span)
            return
        if tp is not None and step <= tp.step:
            raise Unsupported("a perform inside PAR after a decision on a sibling", span)
        self.close_timepoint()
        if step >= self.max_depth:
            raise PathStop(PathEnd.CUT, (f"at depth {self.max_depth}", "--max-depth"))
        path.open_timepoint = OpenTimepoint(
            step, list(entries), [defined], [empty] if empty is not FALSE else []
        )
        path.action_spans[step] = [span]

    def _return_value(self, step: int) -> Any:
        rv = self.returnval
        t = step + 1
        if rv is None or rv.kind != "ctor" or rv.sort != "fluent":
            return True
        if not rv.arg_sorts:
            return SymBool.atom(("HoldsAt", (("ReturnVal",), t)), f"ReturnVal at {t}")
        if len(rv.arg_sorts) == 1:
            sort = rv.arg_sorts[0]
            return SymChoice(
                sort,
                tuple(
                    (self.mapper.to_plan(v), atom(("HoldsAt", (("ReturnVal", v), t))))
                    for v in self.dom.domain(sort)
                ),
                f"ReturnVal at {t}",
            )
        raise SeecerError("ReturnVal may take at most one argument")

    # ------------------------------------------------------------ timepoints

    def close_timepoint(self) -> None:
        """Close the open timepoint: its events happen, nothing else; check safety.

        Events of symbolic performs happen exactly when their conditions hold, and
        some option of each such perform holds (the paths a split would follow).
        Each option that has a model before the events must still have one after,
        or the environment contradicts that option's action: reported as an
        inconsistency, as on the path a split would have made for it.
        """
        path = self._path()
        tp = path.open_timepoint
        if tp is None:
            return
        path.open_timepoint = None
        step, entries = tp.step, tp.entries
        defined = [d for d in tp.defined if d is not TRUE]
        empty = disj(tp.empty) if tp.empty else FALSE
        conditional = bool(defined) or any(c is not TRUE for _, c in entries)
        may_be_empty = False
        if conditional:
            entries, may_be_empty = self._feasible_entries(step, by_event(entries), empty)
        path.actions[step] = entries
        chosen = tuple(sorted(entries, key=lambda x: repr(x[0])))
        s = self.session
        store = self.store

        def apply() -> None:
            s.set_horizon(step + 1)
            if all(c is TRUE for _, c in chosen):
                s.happens_exactly(step, [e for e, _ in chosen])
            else:
                s.happens_when(step, [(e, store.build(c)) for e, c in chosen])
            for d in defined:
                s.add(store.build(d))

        for d in defined:
            path.knowledge.learn(d)
        shown = ", ".join(sorted(format_value(e) for e, _ in chosen))
        which = "one of " if any(c is not TRUE for _, c in chosen) else ""
        if empty is not FALSE:
            shown = f"{shown} or none" if shown else "none"
        label = f"the plan's actions at timepoint {step}: {which}{shown} (and no other event)"
        key = ("time", step, chosen, tuple(defined))
        if not store.replay.op(key, apply, step + 1, label):
            path.safe_through = step + 1
            return  # checked when this prefix was first explored
        if conditional and (len(entries) > 1 or may_be_empty):
            self._options_survive(step, entries, empty if may_be_empty else FALSE)
        # No separate consistency call here: a violation found below is a model, and
        # a path that never meets a model again is checked at its end (or at its next
        # decision), so an inconsistent path is always reported, never counted as safe.
        self.checker.check(self.safety, "safety")
        path.safe_through = step + 1

    def _feasible_entries(
        self, step: int, entries: list[tuple], empty: Expr
    ) -> tuple[list[tuple], bool]:
        """The events of a symbolic perform whose condition has a model before it,
        and whether the timepoint may be empty there (a merged branch's padding)."""
        conds: dict[Any, Expr] = {i: entries[i][1] for i in range(len(entries))}
        if empty is not FALSE:
            conds[_EMPTY] = empty
        feasible = self._brancher().feasible_options(f"perform at {step}", list(conds), conds)
        if not feasible:
            raise Infeasible()  # no option of the perform has a model: not a path
        return [entries[i] for i in feasible if i is not _EMPTY], _EMPTY in feasible

    def _options_survive(self, step: int, entries: list[tuple], empty: Expr = FALSE) -> None:
        """Every option of a symbolic perform still has a model once its event
        happened (at most one solver call per option). An empty timepoint of a
        merged branch must keep its models too: padding was checked exact for this
        environment (`dec.stutter`), and if it lost them anyway the path stops as
        Unknown rather than drop those models."""
        built: dict[Any, Any] = {i: self.store.build(c) for i, (_, c) in enumerate(entries)}
        if empty is not FALSE:
            built[_EMPTY] = self.store.build(empty)
        survivors = self.store.with_models_built(built, list(built))
        lost = [i for i in built if i not in survivors and i is not _EMPTY]
        if lost:
            self._path().actions[step] = [(entries[lost[0]][0], TRUE)]
            self.store.inconsistent(step, built[lost[0]])
        if _EMPTY in built and _EMPTY not in survivors:
            why = f"the empty timepoint {step} of a merged branch has no model (padding not exact)"
            raise PathStop(PathEnd.CUT, (why, "--no-merge"))

    # ------------------------------------------------------------ functions, externals

    def assumed(self, text: str) -> None:
        """The run rests on an assumption about code seecer cannot see (an external
        taken for a macro): no Safe verdict may rest on it."""
        if text not in self.noted:
            self.noted.append(text)

    def external_spec(self, name: str) -> Any:
        return self.external_specs.get(name)

    def external_call(self, spec: Any, args: list[Any], span) -> Any:
        """A `[externals]` override that reads a DEC function or performs an event."""
        from seecer.cpl.forms import Keyword
        from seecer.cpl.values import DesignatorValue
        from seecer.verify.binding import FunctionBinding, kebab

        what = f"external {spec.key}"
        try:
            if spec.dec is not None:
                return self.mapper.call_function(FunctionBinding(spec.dec, spec.scale), args, what)
            sym = self.dom.symbols.get(spec.event)
            if sym is None or sym.sort != "event" or len(args) != len(sym.arg_sorts):
                n = len(sym.arg_sorts) if sym is not None else 0
                raise SeecerError(f"{what}: no event {spec.event} of {len(args)} arguments ({n})")
            keys = self.mapper.binding.events.get(spec.event) or list(sym.arg_sorts)
            props = [("TYPE", Keyword(kebab(spec.event)))]
            props += [(k.upper(), a) for k, a in zip(keys, args, strict=False)]
            return DesignatorValue("action", tuple(props))
        except SeecerError as exc:
            raise SeecerError(exc.message, span) from None

    def choose_external_value(self, desig: Any, key: str, value: Any, span) -> Any:
        """An external's value as the property `key` of a performed designator: any
        constant of the sort of the event argument it fills, chosen on the path (the
        same value of the same call everywhere on it)."""
        from seecer.symex.externals import cut

        sort = self.mapper.argument_sort(desig.to_plain(), key.lower())
        if sort is None or not self.dom.domain(sort):
            raise cut(value, f"it is the designator property {key.lower()}", span)
        options = [self.mapper.to_plan(v) for v in self.dom.domain(sort)]
        label = f"external {value.name.lower()} as {key.lower()}"
        return self._brancher().pick(("external value", value.serial, sort), label, options, span)

    def call_function(self, name: str, args: list[Any], span) -> Any:
        fb = self.mapper.function_for(name)
        if fb is None:
            return NOT_HANDLED
        from seecer.cpl.forms import Keyword

        if not any(isinstance(a, Keyword) for a in args):
            return NOT_HANDLED
        try:
            return self.mapper.call_function(fb, args, f"({name.lower()} ...)")
        except SeecerError as exc:
            raise SeecerError(exc.message, span) from None

    def _path(self) -> PathState:
        assert self.path is not None, "PlanWorld.start was not called"
        return self.path

    def _brancher(self) -> Brancher:
        assert self.brancher is not None, "PlanWorld.brancher was not set"
        return self.brancher


def by_event(entries: list[tuple]) -> list[tuple]:
    """(event, condition) pairs with one pair per event (conditions joined)."""
    conds: dict[Any, list] = {}
    for event, cond in entries:
        conds.setdefault(event, []).append(cond)
    return [(event, disj(cs)) for event, cs in conds.items()]
