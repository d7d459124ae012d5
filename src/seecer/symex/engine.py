"""The symbolic interpreter: the concrete CPL interpreter with symbolic decision points.

Values the environment returns are symbolic (`SymBool`, `SymChoice`). They flow
through variables, lists and user functions unchanged; where the plan needs a
concrete value (a branch, a loop test, a native function, a designator that is
performed) the `Oracle` decides it, splitting the path on the feasible
outcomes. A few natives understand symbolic values directly so they do not
split needlessly (`not`, `null`, `eq`/`eql`/`equal` against a constant, and the
list functions that only move values around).

This module knows nothing of SAT or DEC: the oracle and the world do.
"""

from __future__ import annotations

from typing import Any, Protocol

from seecer.cpl import core as c
from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.interp import POLL_STEPS, CplFailure, Env, Interpreter, Performed
from seecer.cpl.lispnatives import PASS_THROUGH
from seecer.cpl.values import DesignatorValue, Pose, Vec3
from seecer.errors import Span
from seecer.symex import externals, merge, padding
from seecer.symex.hot import hot_names, written_names
from seecer.symex.lifting import (
    _STRUCTURAL,
    NOT_HANDLED,
    Lifting,
    _choice,
    designator_options,
    leaves,
)
from seecer.symex.values import (
    FALSE,
    Expr,
    Failed,
    SymBool,
    SymChoice,
    conj,
    disj,
    is_symbolic,
    negation,
)


class Oracle(Protocol):
    def truth(self, value: SymBool, span: Span | None) -> bool: ...

    def choose(self, value: SymChoice, span: Span | None) -> Any: ...


class SymWorld(Protocol):
    def perform(self, designator: dict[str, Any], step: int, span: Span | None) -> Any: ...

    def perform_options(
        self, options: list[tuple[dict[str, Any], Expr]], step: int, span: Span | None
    ) -> Any:
        """Perform the designator whose condition holds (NOT_HANDLED: split instead).
        An option may be a `Failed`: the designator cannot be built there."""
        ...

    def call_function(self, name: str, args: list[Any], span: Span | None) -> Any: ...

    def performed_value(self, step: int) -> Any:
        """What a perform at `step` returns (it depends on the step only)."""
        ...

    def perform_steps(self, pendings: list[padding.PendingPerform]) -> bool:
        """The timepoints of a merged branch whose sides perform (`padding`); False
        when they cannot be taken as they are (nothing is done: the branch splits)."""
        ...


class SymbolicError(CplError):
    """A run-time error the plan raises on some values of a symbolic argument
    (`values`: the arguments that raise it), on the path whose condition makes
    those values the actual ones."""

    def __init__(self, message: str, span: Span | None, values: tuple = ()) -> None:
        super().__init__(message, span)
        self.values = values


_MISS = object()
_UNBOUND = object()  # a variable a speculative side bound that was not bound before
MERGES = "merges"  # the key of the merges of a search in the shared cache


def _opaque(*values: Any) -> bool:
    """Does one of the values hold an external's opaque value?"""
    return externals.find_opaque(values) is not None


def merge_count(cache: dict) -> int:
    """The branches merged in a search (distinct in the search tree), from the cache
    its runs share (`SymbolicInterpreter(cache=...)`)."""
    return len(cache.get(MERGES, ()))


# Natives that only move values around: symbolic arguments pass through.


MAX_LIST_LENGTH = 1_000_000  # longer lists end the path as cut (`ValueLimit`)
CACHE_SIZE = 1_000  # arguments bigger than this (in list nodes) are not cached
FAIL_SPANS = 4_096  # failures whose `cpl:fail` location a run remembers


class ValueLimit(StepLimit):
    """A native built a list longer than MAX_LIST_LENGTH (`(setf x (append x x))` in
    a loop): the path is cut before memory runs out."""

    cut = (f"where a list grew past {MAX_LIST_LENGTH} elements", None)


class _Shapes:
    """Per run: whether a list holds a symbolic value at some depth, and its size in
    list nodes (capped), computed once per list object. Lists are immutable and
    usually built from lists seen before, so a plan that nests a value 10,000 deep
    costs linear time, not quadratic (each native call once walked its whole
    argument). The memo keeps the lists it has seen alive for the run."""

    def __init__(self) -> None:
        self.memo: dict[int, tuple[tuple, bool, int]] = {}

    def of(self, value: Any) -> tuple[bool, int]:
        if not isinstance(value, tuple):
            return is_symbolic(value), 1
        hit = self.memo.get(id(value))
        if hit is not None and hit[0] is value:
            return hit[1], hit[2]
        symbolic, size = False, 1
        for v in value:
            sym, n = self.of(v)
            symbolic = symbolic or sym
            size = min(size + n, 1 << 30)
        self.memo[id(value)] = (value, symbolic, size)
        return symbolic, size


def _value_of(options: list[tuple[Any, Expr]], origin: str) -> Any:
    """A merged value: a Boolean when every option is T/NIL, else a choice; a plain
    value when every option gives the same one (the options cover every model)."""
    values = {v for v, c in options if c is not FALSE}
    if len(values) == 1:
        return next(iter(values))
    if all(v is None or v is True or v is False for v in values):
        return SymBool(disj(c for v, c in options if v is not None and v is not False), origin)
    return _choice(options, origin)


class SymbolicInterpreter(Lifting, Interpreter):
    """One run of a plan along the path the oracle's choices determine."""

    def __init__(
        self,
        program: c.Program,
        world: SymWorld,
        oracle: Oracle,
        max_steps: int = 100_000,
        cache: dict | None = None,
    ) -> None:
        super().__init__(program, world, max_steps)  # type: ignore[arg-type]
        self.oracle = oracle
        self.sym_world = world
        # Symbolic natives are pure functions of their arguments: their results are
        # shared by every run of a search (runs replay the same computations).
        self.cache: dict = cache if cache is not None else {}
        self.speculating = 0  # inside a branch evaluated for merging: no decisions
        self.opaque_calls = 0  # calls of externals so far in this run (numbers their values)
        self.merge_branches = True
        self.merge_assignments = True  # also branches whose sides assign variables
        self.merge_performs = False  # also sides that perform (the world must allow it)
        self.merge_heuristic = True  # not branches that write a variable decided on later
        # While speculating: the failures met in the branch being evaluated, each
        # with its condition; settled where the merged branch ends (`_merged_if`).
        self._spec_failures: list[tuple[Failed, Expr]] = []
        # While speculating: one undo log per side being evaluated (`_write`).
        self._writes: list[dict[tuple[int, str], tuple[dict, str, Any]]] = []
        # While speculating: one log of performs per side being evaluated (`padding`).
        self._performs: list[list[padding.PendingPerform]] = []
        self.merges = 0  # branches merged in this run (`merge_count`: in the search)
        self._fail_spans: dict[int, tuple[Any, Span | None]] = {}  # where failures were raised
        self._shapes = _Shapes()

    # ------------------------------------------------------------ concretization

    def concrete(self, value: Any, span: Span | None) -> Any:
        """A concrete value: symbolic parts are decided by the oracle (deeply)."""
        if isinstance(value, externals.Opaque):
            raise externals.cut(value, "its value is needed", span)
        if self.speculating and is_symbolic(value):
            raise merge.Unmergeable()
        if isinstance(value, SymBool):
            return True if self.oracle.truth(value, span) else None
        if isinstance(value, SymChoice):
            chosen = self.oracle.choose(value, span)
            if isinstance(chosen, Failed):
                raise chosen.error
            # an option may itself hold symbolic values (a list of detected places)
            return self.concrete(chosen, span)
        if isinstance(value, Failed):
            raise value.error
        if isinstance(value, tuple):
            return tuple(self.concrete(v, span) for v in value)
        if isinstance(value, DesignatorValue):
            return DesignatorValue(
                value.kind, tuple((k, self.concrete(v, span)) for k, v in value.props)
            )
        if isinstance(value, Vec3):
            return Vec3(*(self.concrete(x, span) for x in (value.x, value.y, value.z)))
        if isinstance(value, Pose):
            return Pose(
                self.concrete(value.origin, span),
                value.orientation,
                value.frame,
                value.stamp,
            )
        return value

    def settle(self, value: Any, span: Span | None) -> Any:
        """A native's symbolic result with its failures settled, as the concrete
        interpreter raises at the call: the options that fail end the path with
        their error (when the path allows them), the others go on.

        While speculating (a branch evaluated for merging) no decision is made:
        the failures are noted with their conditions and settled where the
        merged branch ends; nothing observable happens in between (the branch
        only computes a value)."""
        if isinstance(value, Failed):
            if self.speculating:
                raise merge.Unmergeable()
            self._raise(value, span)
        if not isinstance(value, SymChoice):
            return value
        failed = [(v, cond) for v, cond in value.options if isinstance(v, Failed)]
        if not failed:
            return value
        rest = [(v, cond) for v, cond in value.options if not isinstance(v, Failed)]
        if not rest:
            if self.speculating:
                raise merge.Unmergeable()
            self._raise(self._which_failure(failed, value.origin, span), span)
        if self.speculating:
            self._note_failures(failed)
        else:
            self._settle_failures(failed, value.origin, span)
        return _value_of(rest, value.origin)

    def _note_failures(self, failed: list[tuple[Failed, Expr]]) -> None:
        """Note failures met while speculating, each only where no failure noted
        before it in the side happens (the first one met is the one raised)."""
        if self._spec_failures:
            earlier = negation(disj(cond for _, cond in self._spec_failures))
            failed = [(v, conj((cond, earlier))) for v, cond in failed]
        self._spec_failures.extend((v, cond) for v, cond in failed if cond is not FALSE)

    def _settle_failures(
        self, failed: list[tuple[Failed, Expr]], origin: str, span: Span | None
    ) -> None:
        """Decide whether the path takes one of the failures (it then ends with its
        error); otherwise the path goes on with the failures' conditions false."""
        fails = SymBool(disj(cond for _, cond in failed), f"{origin} fails")
        if self.oracle.truth(fails, span):
            self._raise(self._which_failure(failed, origin, span), span)

    def _which_failure(
        self, failed: list[tuple[Failed, Expr]], origin: str, span: Span | None
    ) -> Failed:
        if len(failed) == 1:
            return failed[0][0]
        return self.oracle.choose(SymChoice("error", tuple(failed), f"{origin} fails"), span)

    @staticmethod
    def _raise(failed: Failed, span: Span | None) -> None:
        error = failed.error
        if isinstance(error, CplError):
            raise SymbolicError(error.message, error.span or span, failed.values) from None
        raise error

    def _truthy(self, value: Any, span: Span | None) -> bool:
        if isinstance(value, externals.Opaque):
            if self.speculating:
                raise merge.Unmergeable()
            branch = getattr(self.oracle, "branch_external", None)
            if branch is None:
                raise externals.cut(value, "the plan branches on it", span)
            return branch(value, span)
        if self.speculating and is_symbolic(value):
            raise merge.Unmergeable()
        if isinstance(value, SymBool):
            return self.oracle.truth(value, span)
        if isinstance(value, SymChoice):
            failed = [cond for v, cond in value.options if isinstance(v, Failed)]
            if failed:
                if self.oracle.truth(SymBool(disj(failed), value.origin), span):
                    return bool(self.concrete(value, span))
                value = SymChoice(
                    value.sort,
                    tuple((v, c) for v, c in value.options if not isinstance(v, Failed)),
                    value.origin,
                )
            truthy = [cond for v, cond in value.options if v is not None and v is not False]
            if len(truthy) == len(value.options):
                return True
            if not truthy:
                return False
            return self.oracle.truth(SymBool(disj(truthy), value.origin), span)
        return value is not None and value is not False

    # ------------------------------------------------------------ overridden forms

    def _fail(self, e: c.Fail, env: Env) -> Any:
        try:
            return super()._fail(e, env)
        except CplFailure as f:
            if len(self._fail_spans) >= FAIL_SPANS:
                self._fail_spans.clear()  # a retry loop: only recent failures matter
            self._fail_spans[id(f.failure)] = (f.failure, e.span)
            raise

    def failure_span(self, failure: Any) -> Span | None:
        """Where the plan raised this failure (`cpl:fail`), when it did."""
        entry = self._fail_spans.get(id(failure))
        return entry[1] if entry is not None and entry[0] is failure else None

    def _if(self, e: c.If, env: Env) -> Any:
        test = self.eval(e.test, env)
        if is_symbolic(test) and self.merge_branches:
            value = self._merged_if(test, e, env)
            if value is not _MISS:
                return value
        branch = e.then if self._truthy(test, e.test.span) else e.else_
        return self.eval(branch, env)

    def _merged_if(self, test: Any, e: c.If, env: Env) -> Any:
        """Both sides of a branch on a symbolic test as one path, when both only
        compute values, assign variables and (where the world allows it) perform,
        and need no decision (see `seecer.symex.merge`). Each side runs
        speculatively with an undo log of its writes (`_set`) and a log of its
        performs; the environment is restored after each, then every variable a
        side wrote gets its guarded value (`merge.joined`) and the performs become
        timepoints, the shorter side padded with empty ones (`padding.joined`)."""
        if not self._may_merge(e):
            return _MISS
        outer = self._spec_failures
        merges, steps, clock = self.merges, self.trace.steps, self.clock
        self.speculating += 1
        try:
            then_value, then_writes, then_failed, then_log = self._side(e.then, env)
            else_value, else_writes, else_failed, else_log = self._side(e.else_, env)
            if externals.find_opaque((then_value, else_value)) is not None:
                raise merge.Unmergeable()  # an external's value may be NIL: never an option
            if (then_log or else_log) and (then_failed or else_failed or merge.failures_of(test)):
                raise merge.Unmergeable()  # a failure between performs, or in the test: split
            value = _value_of(merge.merged(test, then_value, else_value), "(if ...)")
            writes = self._joined(test, then_writes, else_writes)
            if self.merge_heuristic and any(name in self._hot() for _, name, _ in writes):
                raise merge.Unmergeable()  # decided on later anyway: split here (`hot`)
        except StepLimit:  # a side that loops (or grows a list) too far: split, as if
            self.merges, self.trace.steps = merges, steps  # the side never ran
            self._check_at = min(self._check_at, steps + POLL_STEPS)  # poll on time
            return _MISS
        except Exception:  # noqa: BLE001 - a side needs a decision or fails: split instead
            self.merges = merges
            return _MISS
        finally:
            self.speculating -= 1
            self._spec_failures = outer
            self.clock = clock
        if (then_log or else_log) and not self._merged_performs(test, then_log, else_log):
            self.merges = merges
            return _MISS
        for target, name, joined in writes:
            self._write(target, name, joined)
        self.merges += 1
        if not self.speculating:
            self._count_merges(merges)
        failed = merge.guarded(test, then_failed, else_failed)
        if failed:
            if self.speculating:
                self._note_failures(failed)
            else:
                self._settle_failures(failed, "(if ...)", e.span)
        note = getattr(self.sym_world, "merged_branch", None)
        if note is not None and not self.speculating:  # for reports: which side a model takes
            kind = "joined" if writes or then_log or else_log else "branch"
            note(e.span, merge.when_true(test), kind)
        return value

    def _hot(self) -> frozenset[str]:
        hot = self.cache.get("hot")
        if hot is None:
            hot = self.cache["hot"] = hot_names(self.program)
        return hot

    def _may_merge(self, e: c.If) -> bool:
        """Do the sides qualify statically (pure; else assigning; else performing)?"""
        sides = (e.then, e.else_)
        if all(merge.pure(x, self.program, self.cache.setdefault("pure", {})) for x in sides):
            return True
        if not self.merge_assignments:
            return False
        memo = self.cache.setdefault("mergeable", {})
        if not all(merge.mergeable(x, self.program, memo) for x in sides):
            memo = self.cache.setdefault("performing", {})
            if not self.merge_performs:
                return False
            if not all(merge.performing(x, self.program, memo) for x in sides):
                return False
        return not self.merge_heuristic or not self._writes_hot(e)

    def _writes_hot(self, e: c.If) -> bool:
        """May a side write a variable the plan decides on later (`hot`)? Then the
        branch splits without running its sides (the join would refuse it anyway)."""
        known = self.cache.setdefault("writes hot", {})
        found = known.get(id(e))
        if found is None:
            memo = self.cache.setdefault("written", {})
            names = written_names(e.then, self.program, memo)
            names |= written_names(e.else_, self.program, memo)
            found = known[id(e)] = bool(names & self._hot())
        return found

    def _merged_performs(
        self, test: Any, then_log: list[padding.PendingPerform], else_log: list
    ) -> bool:
        """The sides' performs as the merged branch's timepoints: handed to the
        enclosing side when speculating, else to the world (False: it refused)."""
        start = self.clock
        pendings = padding.joined(
            start, merge.when_true(test), merge.when_false(test), then_log, else_log
        )
        if self.speculating:
            self._performs[-1].extend(pendings)
        elif self.sym_world.perform_steps(pendings):
            for p in pendings:
                shown = p.options[0][0] if p.options else {}
                self.trace.performs.append(Performed(shown, p.step))
        else:
            return False
        self.clock = start + len(pendings)
        return True

    def _side(
        self, branch: c.Expr, env: Env
    ) -> tuple[Any, dict, list[tuple[Failed, Expr]], list[padding.PendingPerform]]:
        """Evaluate one side speculatively: its value, what it wrote (key -> (target,
        name, value before, value after)), its failures and its performs; the writes
        are undone and the clock is set back."""
        log: dict[tuple[int, str], tuple[dict, str, Any]] = {}
        performs: list[padding.PendingPerform] = []
        self._writes.append(log)
        self._performs.append(performs)
        self._spec_failures = []
        clock = self.clock
        try:
            value = self.eval(branch, env)
            after = {
                key: (target, name, old, target.get(name, _UNBOUND))
                for key, (target, name, old) in log.items()
            }
        finally:
            self._writes.pop()
            self._performs.pop()
            self.clock = clock
            for target, name, old in log.values():
                if old is _UNBOUND:
                    target.pop(name, None)
                else:
                    target[name] = old
        return value, after, self._spec_failures, performs

    def _joined(
        self, test: Any, then_writes: dict, else_writes: dict
    ) -> list[tuple[dict, str, Any]]:
        """Every variable either side wrote, with its guarded value after the branch."""
        out = []
        for key in {**then_writes, **else_writes}:
            target, name, old, _ = then_writes.get(key) or else_writes[key]
            then_v = then_writes[key][3] if key in then_writes else old
            else_v = else_writes[key][3] if key in else_writes else old
            if then_v is old and else_v is old:
                continue
            if then_v is _UNBOUND or else_v is _UNBOUND or _opaque(then_v, else_v):
                raise merge.Unmergeable()  # bound on one side only; or opaque
            out.append((target, name, _value_of(merge.joined(test, then_v, else_v), name)))
        return out

    def _set(self, e: c.SetVar, env: Env) -> Any:
        value = self.eval(e.expr, env)
        frame = env.find(e.name)
        self._write(frame.vars if frame is not None else self.globals, e.name, value)
        return value

    def _write(self, target: dict, name: str, value: Any) -> None:
        """Assign a variable; inside a speculative side the value it had is logged
        first (once per side), so the side can be undone."""
        if self._writes:
            log = self._writes[-1]
            key = (id(target), name)
            if key not in log:
                log[key] = (target, name, target.get(name, _UNBOUND))
        target[name] = value

    def _count_merges(self, before: int) -> None:
        """Note the branches merged since `before` in the search-wide set of merges,
        each named by the path's decisions so far and its rank in the run (a run
        replays its path's prefix: a merge there is counted once)."""
        path = getattr(self.oracle, "path", None)
        prefix = path.choices() if path is not None else ()
        seen = self.cache.setdefault(MERGES, set())
        for rank in range(before + 1, self.merges + 1):
            seen.add((prefix, rank))

    def _loop(self, e: c.Loop, env: Env) -> Any:
        while self._truthy(self.eval(e.test, env), e.test.span):
            self.eval(e.body, env)
            self.eval(e.step, env)
        return None

    def apply(self, fn: Any, args: list[Any], span: Span | None) -> Any:
        name = fn.name if hasattr(fn, "name") and not isinstance(fn, str) else fn
        if isinstance(name, str) and name in self.program.externals:
            return self._external(name, args, span)
        if isinstance(fn, externals.Opaque):
            raise externals.cut(fn, "it is called as a function", span)
        keep = PASS_THROUGH.get(name) if isinstance(name, str) else None
        if keep is not None and name not in self.program.functions:  # mutable data
            args = [self.concrete(a, span) if i in keep else a for i, a in enumerate(args)]
            return super().apply(fn, args, span)
        if isinstance(name, str) and name not in self.program.functions:
            derived = externals.derive(name, args, self.opaque_calls + 1)
            if derived is not None:  # a pure built-in on an external's value
                self.opaque_calls += 1
                assumed = externals.assumed_type(name, derived.source or derived, span)
                note = getattr(self.sym_world, "assumed", None)
                if assumed is not None and note is not None:
                    note(assumed)  # no Safe verdict rests on it
                return derived
            externals.check_native_args(name, args, span)
            shapes = [self._shapes.of(a) for a in args]
            symbolic = any(sym for sym, _ in shapes)
            if symbolic:
                key: tuple | None = (name, tuple(args))
                if sum(n for _, n in shapes) > CACHE_SIZE:
                    key = None  # hashing it on every call would cost its size
                try:
                    handled = self.cache.get(key, _MISS) if key is not None else _MISS
                except TypeError:
                    key, handled = None, _MISS
                if handled is _MISS:
                    handled = self._symbolic_native(name, args)
                    if (
                        handled is NOT_HANDLED
                        and name not in _STRUCTURAL
                        and any(is_symbolic(a) for a in args)
                    ):
                        handled = self._lift(fn, name, args, span)
                    if key is not None:
                        self.cache[key] = handled
                if handled is not NOT_HANDLED:
                    return self.settle(handled, span)
            if name not in _STRUCTURAL and any(is_symbolic(a) for a in args):
                args = [self.concrete(a, span) for a in args]
            elif name not in _STRUCTURAL:
                args = [self.concrete(a, span) for a in args]
            elif any(is_symbolic(a) for a in args):
                # A list function on a symbolic list (not just a symbolic element).
                try:
                    return self._call_native(fn, name, args, span)
                except StepLimit:
                    raise
                except Exception:  # noqa: BLE001 - e.g. CONS onto a symbolic list
                    lifted = self._lift(fn, name, args, span)
                    if lifted is not NOT_HANDLED:
                        return self.settle(lifted, span)
                    args = [self.concrete(a, span) for a in args]
            return self._call_native(fn, name, args, span)
        return super().apply(fn, args, span)

    def _external(self, name: str, args: list[Any], span: Span | None) -> Any:
        """A call of an external: the binding's override, else an opaque value."""
        assumed = self.program.assumed_macros.get(name)
        note = getattr(self.sym_world, "assumed", None)
        if assumed is not None and note is not None:
            note(assumed)
        find = getattr(self.sym_world, "external_spec", None)
        spec = find(name) if find is not None else None
        if spec is None:
            self.opaque_calls += 1
            return externals.Opaque(self.program.externals[name], span, self.opaque_calls)
        if spec.has_value:
            return spec.value
        args = [self.concrete(a, span) for a in args]
        result = self.sym_world.external_call(spec, args, span)  # type: ignore[attr-defined]
        if isinstance(result, DesignatorValue):  # an event: performed here
            return self.eval(c.Perform(c.Const(result, span), span), Env())  # type: ignore[arg-type]
        return result

    def _pin_externals(self, desig: Any, span: Span | None) -> Any:
        """An external's value as a property of a performed designator: the world lets it
        range over the sort of the event argument it fills (a choice on the path)."""
        choose = getattr(self.sym_world, "choose_external_value", None)
        if choose is None or not isinstance(desig, DesignatorValue):
            return desig
        if not any(isinstance(v, externals.Opaque) for _, v in desig.props):
            return desig
        props = tuple(
            (k, choose(desig, k, v, span) if isinstance(v, externals.Opaque) else v)
            for k, v in desig.props
        )
        return DesignatorValue(desig.kind, props)

    def _call_native(self, fn: Any, name: str, args: list[Any], span: Span | None) -> Any:
        externals.check_native_args(name, args, span)
        value = self.sym_world.call_function(name, args, span)
        if value is not NOT_HANDLED:
            return value
        value = super().apply(fn, args, span)
        if isinstance(value, tuple) and len(value) > MAX_LIST_LENGTH:
            raise ValueLimit(f"a list of {len(value)} elements", span)
        return value

    def _perform_watched(self, e: c.Perform, env: Env) -> Any:
        if self.speculating and self._monitors:
            raise merge.Unmergeable()  # a monitor's body could run: split
        return super()._perform_watched(e, env)

    def _speculative_perform(self, e: c.Perform, env: Env) -> Any:
        """A perform inside a side evaluated for merging: logged, not performed; only
        a concrete designator qualifies (the options of a timepoint never overlap)."""
        desig = self.eval(e.designator, env)
        if not isinstance(desig, DesignatorValue) or leaves(desig) or not self._performs:
            raise merge.Unmergeable()
        if externals.find_opaque(desig) is not None:
            raise merge.Unmergeable()
        step = self.clock
        self.clock += 1
        self._performs[-1].append(padding.single(desig.to_plain(), step, e.span))
        return self.sym_world.performed_value(step)

    def _perform(self, e: c.Perform, env: Env) -> Any:
        if self.speculating:
            return self._speculative_perform(e, env)
        desig = self._pin_externals(self.eval(e.designator, env), e.span)
        found = leaves(desig) if self.merge_branches else []
        if found:
            options = designator_options(desig, found)
            if options is not None:
                plains = [(d if isinstance(d, Failed) else d.to_plain(), c) for d, c in options]
                step = self.clock
                result = self.sym_world.perform_options(plains, step, e.span)
                if result is not NOT_HANDLED:
                    shown = next(p for p, _ in plains if not isinstance(p, Failed))
                    self.trace.performs.append(Performed(shown, step))
                    self.clock += 1
                    return result
        desig = self.concrete(desig, e.span)
        if not isinstance(desig, DesignatorValue):
            from seecer.cpl.errors import CplError
            from seecer.cpl.values import lisp_text

            raise CplError(f"PERFORM of a non-designator {lisp_text(desig)}", e.span)
        plain = desig.to_plain()
        step = self.clock
        self.trace.performs.append(Performed(plain, step))
        self.clock += 1
        return self.sym_world.perform(plain, step, e.span)
