"""Plan verification: symbolic execution of a CPL plan against a DEC environment.

Every `perform` at plan step t becomes `Happens(E, t)` (nothing else happens at
t), the horizon grows to t+1 in one incremental `Session`, and the safety
properties are checked over 0..t+1; at the end of a path the goals are checked
with End = the last timepoint. Branches on symbolic values are decided by the
solver: each side is followed only if path condition & environment have a model.

The session's scopes mirror the current path: one scope per decision and per
timepoint. A new run replays the shared prefix of the previous one without
touching the solver, pops back to where it diverges, and continues from there.
"""

from __future__ import annotations

import gc
import time as _time
from dataclasses import replace
from typing import Any

from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.expand import expand_program
from seecer.cpl.reader import read_text
from seecer.dec import ir
from seecer.dec.cnf import GF, Node, mk_or
from seecer.dec.domain import Domain, Sentence
from seecer.dec.model import DecModel
from seecer.dec.session import Session
from seecer.errors import SeecerError
from seecer.source import read_source
from seecer.stopping import Budget, Interrupted
from seecer.symex.engine import NOT_HANDLED, SymbolicError, SymbolicInterpreter
from seecer.symex.externals import ExternalCut
from seecer.symex.knowledge import Knowledge
from seecer.symex.search import (
    Decider,
    Exploration,
    Infeasible,
    Limits,
    PathEnd,
    PathRecord,
    explore,
    mark_interrupted,
)
from seecer.symex.values import FALSE, TRUE, Failed, SymBool, SymChoice, atom, conj, disj
from seecer.verify import parallel
from seecer.verify.binding import Binding, Mapper
from seecer.verify.counterexample import Counterexample, Violation, evaluate, find_instance
from seecer.verify.plan_result import (
    BUILTINS,
    NO_RUNTIME_ERROR,
    NO_UNCAUGHT_FAILURE,
    Aborted,
    PathStep,
    PlanCounterexample,
    PlanOptions,
    PlanResult,
    Unsupported,
)
from seecer.verify.properties import select_properties
from seecer.verify.sequence import Verdict
from seecer.verify.slices import SafetySlices


class _Stop(Exception):
    def __init__(self, end: PathEnd, detail: Any = None) -> None:
        self.end = end
        self.detail = detail


class _Replay:
    """The session's scope stack as a list of operations shared between runs."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.applied: list[tuple] = []
        self.horizons: list[int] = []
        self.pos = 0

    def start(self) -> None:
        self.pos = 0

    def forget_last(self) -> None:
        """The last operation's check found a violation: the next run applies it
        again (and checks it again) instead of reusing it as checked."""
        if self.pos:
            self.applied[self.pos - 1] = ("violated", self.pos)

    def op(self, key: tuple, apply, horizon_after: int | None = None) -> bool:
        """Apply an operation in a new scope, or reuse it from the previous run (False)."""
        s = self.session
        if self.pos < len(self.applied) and self.applied[self.pos] == key:
            self.pos += 1
            return False
        self.sync()
        s.push()
        apply()
        self.applied.append(key)
        self.horizons.append(horizon_after if horizon_after is not None else self.horizon())
        self.pos += 1
        return True

    def horizon(self) -> int:
        return self.horizons[self.pos - 1] if self.pos else self.session.tmin

    def sync(self) -> None:
        """Drop the scopes of the previous run beyond the current position."""
        s = self.session
        while len(self.applied) > self.pos:
            s.pop()
            self.applied.pop()
            self.horizons.pop()
        if s.horizon != self.horizon():
            s.set_horizon(self.horizon())


class PlanVerifier:
    """Everything one `seecer verify` run needs, built once."""

    def __init__(
        self, program, dom: Domain, binding: Binding, options: PlanOptions, domain_path: str = ""
    ) -> None:
        self.program = program
        self.dom = dom
        self.options = options
        self.mapper = Mapper(dom, binding)
        self.properties, self.builtins = _selected(dom, options)
        self.safety = [p for p in self.properties if p.kind == "safety"]
        self.goals = [p for p in self.properties if p.kind == "goal"]
        if "time" in dom.ranges:
            dom.set_range("time", dom.ranges["time"][0], dom.ranges["time"][0])
        else:
            dom.set_range("time", 0, 0)
        self._drop_happens_completion()
        self.session = Session(dom, backend=options.backend, solver=options.solver)
        self.replay = _Replay(self.session)
        self.returnval = dom.symbols.get("ReturnVal")
        self._safe_through = self.session.tmin
        self._viol_cache: dict[tuple, GF] = {}
        self._slices: dict[frozenset, SafetySlices] = {}
        # The properties without a counterexample yet (environment and built-in):
        # the search checks only these, and stops when none is left (not with --all).
        self.open: set[str] = {p.name or "?" for p in self.properties} | set(self.builtins)
        self._closed = False  # the last violation closed a property still open
        self._options_cache: dict[tuple, list] = {}
        self._perform_checks: dict[tuple, bool] = {}
        self._native_cache: dict = {}
        self.counterexamples: list[PlanCounterexample] = []
        self.reasons: list[str] = []
        self.inconsistency: Any = None
        self.domain_path = domain_path
        self._check_entry()

    # ------------------------------------------------------------ set-up

    def _drop_happens_completion(self) -> None:
        """The plan decides what happens; an environment's `completion Happens` would
        make every event false, so it is set aside (as `seecer sequence` does)."""
        self.dom.completions = [c for c in self.dom.completions if c.pred != "Happens"]

    def _check_entry(self) -> None:
        name = self.options.entry.upper()
        fn = self.program.functions.get(name)
        if fn is None:
            raise SeecerError(f"the plan has no function {self.options.entry} (use --entry)")
        params = fn.params
        given = {k.upper(): v for k, v in self.options.inputs.items()}
        for p in params.required:
            if p not in given:
                raise SeecerError(
                    f"entry function {self.options.entry} needs --input {p.lower()}=SORT or VALUE",
                    fn.span,
                )
        for k in given:
            if k not in params.required and k not in [n for n, _ in params.optional]:
                raise SeecerError(
                    f"--input {k.lower()}: {self.options.entry} has no such parameter"
                )

    def _inputs(self) -> list[Any]:
        fn = self.program.functions[self.options.entry.upper()]
        given = {k.upper(): v for k, v in self.options.inputs.items()}
        names = list(fn.params.required) + [n for n, _ in fn.params.optional if n in given]
        values = [self._input_value(n, given[n]) for n in names]
        # An input over a sort is decided first, one path per value: its options'
        # conditions are all TRUE (nothing in the environment tells them apart), so
        # lifted over (`(eq a :b)`), it would be every value at once.
        return [self.choose(v, fn.span) if isinstance(v, SymChoice) else v for v in values]

    def _input_value(self, name: str, spec: str) -> Any:
        dom = self.dom
        if spec in dom.sorts:
            values = dom.domain(spec)
            if not values:
                raise SeecerError(f"--input {name.lower()}={spec}: the sort has no values")
            return SymChoice(
                spec,
                tuple((self.mapper.to_plan(v), TRUE) for v in values),
                f"input {name.lower()}",
            )
        try:
            return int(spec)
        except ValueError:
            pass
        from seecer.verify.binding import camel

        const = spec if spec in dom.constants else camel(spec)
        if const not in dom.constants:
            raise SeecerError(f"--input {name.lower()}={spec}: neither a sort nor a constant")
        return self.mapper.to_plan(const)

    # ------------------------------------------------------------ the search

    progress = None  # a callable(paths, depth, solver_calls), set by a front end
    # Explores the whole tree in place of this process (`seecer.verify.cluster`):
    # a callable(verifier, limits, stop) -> Exploration, merged with `adopt`.
    explorer = None

    def _progress_hook(self, ex: Exploration, record: PathRecord) -> None:
        if self.progress is not None:
            self.progress(ex.paths, len(record.decisions), self.session.stats.solver_calls)

    def run(self) -> PlanResult:
        """Verify the plan (the garbage collector's young generations are made
        larger meanwhile: the run keeps every ground formula alive, and with the
        default thresholds the collector's passes over them made each timepoint of
        a deep path cost more than the one before; measured in
        benchmarks/deep_path.py)."""
        previous = gc.get_threshold()
        gc.set_threshold(max(previous[0], 100_000), max(previous[1], 50), max(previous[2], 100))
        try:
            return self._run()
        finally:
            gc.set_threshold(*previous)

    def _run(self) -> PlanResult:
        start = _time.perf_counter()
        self.budget = Budget(self.options.timeout, start=self.options.started or start)
        self.session.backend.budget = self.budget
        limits = Limits(self.options.max_paths, self.options.timeout, budget=self.budget)
        try:
            self._initial_check()
        except Interrupted as stop:
            return self._result(mark_interrupted(Exploration(), stop.reason, None), start)
        except _Stop as stop:  # a safety property fails at timepoint 0, whatever the plan does
            # No path was run: the other properties are not checked (never shown to hold).
            cut = Exploration([PathRecord(stop.end, [], stop.detail)], complete=False)
            cut.stop_reason = "stopped at a safety violation at timepoint 0, before any action"
            return self._result(cut, start)

        stop = self._stop = self.stops

        self._worker_stats = [0, 0.0, 0.0]  # solver calls, ground s, solve s in workers
        if self.explorer is not None:
            # an outside explorer (--cluster) merges its tasks as --first does
            if not self.options.all:
                self.options = replace(self.options, first=True)
            exploration = self.explorer(self, limits, stop)
        elif self.options.jobs > 1 and parallel.can_fork():
            exploration = self._explore_split(limits, stop)
        else:
            exploration = explore(
                self._run_path,
                limits,
                stop,
                self._progress_hook,
                again=self._again,
                strategy=self.options.search,
            )
        return self._result(exploration, start)

    def _shrinking(self) -> bool:
        """Does the search drop a property once it has a counterexample (the default)?"""
        return not self.options.all and not self.options.first

    def _again(self, record: PathRecord) -> bool:
        """Follow a violated path past its violation: the properties still open
        must be checked on the rest of it too."""
        if record.end is not PathEnd.VIOLATED or not self._shrinking() or not self.open:
            return False
        closed, self._closed = self._closed, False
        if not closed:  # no progress (cannot happen: checks ask only open properties)
            note = "a violated path was not followed past its violation"
            if note not in self.reasons:
                self.reasons.append(note)  # so no property is shown to hold
        return closed

    def _failed(self, names: list[str]) -> None:
        """Properties that now have a counterexample: later checks leave them out."""
        if self._shrinking():
            self._closed = bool(self.open.intersection(names))
            self.open.difference_update(names)

    def _searched_all(self, ex: Exploration) -> bool:
        """Was every property checked on every path until it had a counterexample?"""
        if not ex.complete or ex.interrupted or self.reasons or self.options.first:
            return False
        if self.options.all and self.counterexamples:
            return False  # each violated path stopped at its violation
        return not _cut_reasons(ex) and not ex.count(PathEnd.UNKNOWN)

    def _result(self, exploration: Exploration, start: float) -> PlanResult:
        st = self.session.stats
        total = _time.perf_counter() - start
        searched_all = self._searched_all(exploration)
        verdict = self._verdict(exploration)
        calls, ground, solve = getattr(self, "_worker_stats", (0, 0.0, 0.0))
        return PlanResult(
            verdict,
            exploration,
            self.counterexamples,
            self.properties,
            self.reasons,
            st.solver_calls + int(calls),
            st.ground_seconds + ground,
            st.solve_seconds + solve,
            total,
            self.inconsistency,
            list(self.builtins),
            _notes(exploration, self.builtins),
            searched_all,
        )

    def _explore_split(self, limits: Limits, stop) -> Exploration:
        """The search on `jobs` processes: the top of the tree here, the subtrees
        below `split_at` branchings in forked workers, merged in depth-first order
        (see `seecer.verify.parallel`): the same answer as one process gives."""
        jobs = self.options.jobs
        deadline = parallel.deadline_after(limits.timeout)
        split_at = self.options.split_at
        if split_at is None:
            split_at = 4 + max(1, (jobs - 1).bit_length())
        everything = set(self.open)
        top = explore(
            self._run_path,
            limits,
            stop,
            self._progress_hook,
            split_at=split_at,
            again=self._again,
            strategy=parallel.task_strategy(self.options.search),
        )
        if not top.tasks:
            return top
        st = self.session.stats
        # Each task checks the properties the top had left open where it begins:
        # a superset of what the sequential search has open there (see _merge_open).
        open_at = {tuple(p): everything - _failing(top.records[:pos]) for pos, p in top.tasks}

        def run_task(prefix: list[int], deadline: float | None) -> tuple:
            self.counterexamples, self.reasons, self.inconsistency = [], [], None
            self.open = set(open_at[tuple(prefix)])
            before = (st.solver_calls, st.ground_seconds, st.solve_seconds)
            left = None if deadline is None else max(0.0, deadline - _time.perf_counter())
            self.budget = Budget(left, parallel.cancelled)
            self.session.backend.budget = self.budget
            task_limits = Limits(limits.max_paths, left, parallel.cancelled, self.budget)
            ex = explore(
                self._run_path,
                task_limits,
                stop,
                root=prefix,
                again=self._again,
                strategy=parallel.task_strategy(self.options.search),
            )
            for r in ex.records:
                if r.end is PathEnd.DONE and not isinstance(r.detail, Aborted):
                    r.detail = None  # the concrete trace: not needed by the parent
            after = (st.solver_calls, st.ground_seconds, st.solve_seconds)
            delta = tuple(a - b for a, b in zip(after, before, strict=True))
            return ex, self.reasons, delta, set(self.open)

        def stops(result: tuple) -> bool:
            records = result[0].records
            if not records:
                return False
            last = records[-1]
            if last.end is PathEnd.VIOLATED and self._shrinking():
                return not result[3]  # the task's own open properties: none left
            return stop(last)

        results = parallel.run_tasks([p for _, p in top.tasks], run_task, jobs, deadline, stops)
        used: list[int] = []
        parts = [r[0] if r else None for r in results]
        if self._shrinking():
            merged = self._merge_open(top, parts, everything, limits, used)
        else:
            merged = parallel.merge(top, parts, stop, used)
        return self.adopt(merged, [results[k] for k in used], limits)  # type: ignore[misc]

    def stops(self, record: PathRecord) -> bool:
        """Does the search end with this path? At an inconsistency; at a
        counterexample with --first, or once every property has one (never with
        --all, which collects them all)."""
        if record.end is PathEnd.INCONSISTENT:
            return True
        if record.end is not PathEnd.VIOLATED or self.options.all:
            return False
        return self.options.first or not self.open

    def run_subtree(self, prefix: list[int], limits: Limits) -> tuple:
        """One task of a search split by an outside explorer (`--cluster`, which runs
        with `first`: the open properties never shrink): the paths below `prefix`,
        depth-first. Returns the exploration (concrete traces dropped), the reasons
        for Unknown met, and the (solver calls, grounding s, solving s) it took, for
        `adopt` to merge."""
        st = self.session.stats
        self.counterexamples, self.reasons, self.inconsistency = [], [], None
        before = (st.solver_calls, st.ground_seconds, st.solve_seconds)
        self.budget = Budget(limits.timeout, limits.cancelled)
        self.session.backend.budget = self.budget
        limits = replace(limits, budget=self.budget)
        ex = explore(
            self._run_path,
            limits,
            self.stops,
            root=prefix,
            again=self._again,
            strategy=parallel.task_strategy(self.options.search),
        )
        for r in ex.records:
            if r.end is PathEnd.DONE and not isinstance(r.detail, Aborted):
                r.detail = None  # the concrete trace (a built-in's abort is kept)
        after = (st.solver_calls, st.ground_seconds, st.solve_seconds)
        return ex, self.reasons, tuple(a - b for a, b in zip(after, before, strict=True))

    def adopt(self, merged: Exploration, used: list[tuple], limits: Limits) -> Exploration:
        """Take a merged split search as this run's: the reasons and costs of the
        tasks that took part (`used`: their results, each starting with the
        exploration, the reasons and the costs), the counterexamples and the
        inconsistency of the merged records, and the path limit."""
        for part in used:
            reasons, delta = part[1], part[2]
            self.reasons.extend(reasons)
            for i, d in enumerate(delta):
                self._worker_stats[i] += d
        self.counterexamples = [r.detail for r in merged.records if r.end is PathEnd.VIOLATED]
        bad = [r.detail for r in merged.records if r.end is PathEnd.INCONSISTENT]
        self.inconsistency = bad[0] if bad else None
        why = self.budget.reason()
        if why is not None and not merged.complete:
            merged.interrupted, merged.stop_reason = True, why  # the parent's deadline, Ctrl-C
        if merged.complete and merged.paths > limits.max_paths:
            merged.complete = False
            merged.stop_reason = f"path limit reached ({limits.max_paths} paths)"
        if self.progress is not None:
            calls = self.session.stats.solver_calls + int(self._worker_stats[0])
            self.progress(merged.paths, 0, calls)
        return merged

    def _merge_open(
        self,
        top: Exploration,
        parts: list[Exploration | None],
        everything: set[str],
        limits: Limits,
        used: list[int],
    ) -> Exploration:
        """The sequential search's exploration from the split one, when the search
        drops a property once it has a counterexample.

        The parts are walked in depth-first order with the properties the
        sequential search would have open at each record. A part checked a
        superset of them, so its records are those of the sequential search except
        where it stopped a path at a violation of properties only (those already
        failing earlier in depth-first order): the sequential search would have
        gone on along that path. From there on, the search is finished here,
        sequentially, from that path (the tasks after it are not used)."""
        out = Exploration(runs=top.runs)
        open_ = set(everything)
        items = parallel.depth_first_items(top)
        for n, (_pos, is_task, item) in enumerate(items):
            last_item = n == len(items) - 1
            if is_task:
                part = parts[item]
                if part is None:
                    out.complete, out.stop_reason = False, "a task was not run"
                    return out
                used.append(item)
                out.runs += part.runs
                records, done = part.records, part.complete
            else:
                records, done = [item], top.complete
            for j, r in enumerate(records):
                if r.end is PathEnd.VIOLATED:
                    names = {v.property for v in r.detail.counterexample.violations}
                    if not names & open_:
                        return self._continue_from(out, r, open_, limits)
                    open_ -= names
                out.records.append(r)
                final = r.end is PathEnd.INCONSISTENT or (r.end is PathEnd.VIOLATED and not open_)
                if final:
                    return parallel.stopped(out, last_item and done and j == len(records) - 1)
            if is_task and not done:
                out.complete, out.stop_reason = False, part.stop_reason
                out.interrupted = part.interrupted
                return out
        if not top.complete:
            out.complete, out.stop_reason = False, top.stop_reason
            out.interrupted = top.interrupted
        return out

    def _continue_from(
        self, out: Exploration, record: PathRecord, open_: set[str], limits: Limits
    ) -> Exploration:
        """`out` followed by the sequential search from `record`'s path on, here,
        with the properties `open_` (see `_merge_open`)."""
        self.open = set(open_)
        left = Limits(max(0, limits.max_paths - out.paths), None, budget=self.budget)
        rest = explore(
            self._run_path,
            left,
            self._stop,
            start=[d.chosen for d in record.decisions],
            again=self._again,
            strategy=parallel.task_strategy(self.options.search),
        )
        out.records.extend(rest.records)
        out.runs += rest.runs
        out.complete, out.stop_reason = rest.complete, rest.stop_reason
        out.interrupted, out.stopped_at = rest.interrupted, rest.stopped_at
        return out

    def _verdict(self, ex: Exploration) -> Verdict:
        if self.counterexamples:
            return Verdict.UNSAFE
        reasons = self.reasons
        if ex.interrupted:
            reasons.append(f"{ex.stop_reason} ({_explored(ex)})")
        elif not ex.complete:
            reasons.append(ex.stop_reason)
        reasons.extend(_cut_reasons(ex))
        n = ex.count(PathEnd.UNKNOWN)
        if n:
            reasons.append(f"{n} solver calls without an answer")
        if reasons:
            return Verdict.UNKNOWN
        if ex.paths == 0:
            self.reasons.append("no feasible path")
            return Verdict.UNKNOWN
        return Verdict.SAFE

    def _initial_check(self) -> None:
        s = self.session
        if s.solve() is False:
            raise SeecerError(
                "the environment has no model at timepoint 0: it contradicts itself "
                "(run `seecer dec` on it to see an unsatisfiable core)"
            )
        self._fresh_path()
        self._check(self.safety, "safety", [])

    def _fresh_path(self) -> None:
        """The state of a path before its first action."""
        self._decided: dict[tuple, bool] = {}
        self._chosen: dict[SymChoice, tuple] = {}
        self.knowledge = Knowledge()
        self._safe_through = self.session.tmin  # safety refuted up to this horizon
        self.actions: dict[int, list[tuple]] = {}  # (event, condition) per timepoint
        self.action_spans: dict[int, list[Any]] = {}  # the performs' spans per timepoint
        self.pending: tuple[int, list[tuple], list] | None = None

    def _run_path(self, decider: Decider) -> tuple[PathEnd, Any]:
        self.replay.start()
        self.decider = decider
        self._fresh_path()
        world = _World(self)
        interp = SymbolicInterpreter(
            self.program, world, _Oracle(self), self.options.max_steps, self._native_cache
        )
        interp.merge_branches = self.options.merge
        interp.poll = self.budget.check
        try:
            try:
                trace = interp.run(self.options.entry, self._inputs())
            except (StepLimit, Unsupported):
                raise
            except CplError as exc:  # a run-time error: the run ends here
                self._commit()
                aborted = Aborted(NO_RUNTIME_ERROR, _error_text(exc))
            else:
                self._commit()
                aborted = None
                if trace.failure is not None:
                    text = _failure_text(trace.failure, interp.failure_span(trace.failure))
                    aborted = Aborted(NO_UNCAUGHT_FAILURE, text)
            if (
                aborted is not None
                and aborted.builtin in self.builtins
                and self._is_open(aborted.builtin)
            ):
                self._builtin_violation(aborted.builtin, aborted.text, decider.taken)
            self._check(self.goals, "goal", decider.taken)
            self._ensure_consistent()
        except _Stop as stop:
            return stop.end, stop.detail
        except ExternalCut as exc:
            if exc.message not in self.reasons:
                self.reasons.append(exc.message)
            return PathEnd.CUT, None
        except StepLimit as exc:
            steps = (f"after {self.options.max_steps} evaluation steps", "--max-steps")
            return PathEnd.CUT, exc.cut or steps
        return PathEnd.DONE, aborted or trace

    def _builtin_violation(self, name: str, detail: str, taken) -> None:
        """The path reached a run-time error or an uncaught failure: a counterexample
        of the built-in property, with a model of the path (initial state, actions)."""
        self.replay.sync()
        s = self.session
        result = s.solve()
        if result is None:
            raise _Stop(PathEnd.UNKNOWN)
        if result is False:
            self._inconsistent(max(self.actions, default=0))
        true = s.backend.true_vars()
        model = s.model()
        violation = Violation(name, "built-in", {}, s.horizon, None, detail=detail)
        self._failed([name])
        cx = PlanCounterexample(
            Counterexample(model, [violation]),
            self._inputs_text(model, taken),
            self._path(taken),
            self._actions_text(true),
        )
        self.counterexamples.append(cx)
        raise _Stop(PathEnd.VIOLATED, cx)

    # ------------------------------------------------------------ timepoints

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
        the paths a split on the designator's values would follow (see `_commit`).

        That needs, on this path: no option is a failure, and no two options hold
        together (or two events would happen at once where a split has one);
        otherwise the path splits (NOT_HANDLED)."""
        if self.session.rebuild:
            return NOT_HANDLED  # conditions are over one grounding's variables
        failing = disj(cond for plain, cond in options if isinstance(plain, Failed))
        events = []
        for plain, cond in options:
            if isinstance(plain, Failed):
                continue
            try:
                events.append((self.mapper.event_for(plain, "perform"), cond))
            except SeecerError:
                return NOT_HANDLED  # split: report the error only where it can happen
        entries = _by_event(events)
        conds = [c for _, c in entries]
        both = [conj((a, b)) for i, a in enumerate(conds) for b in conds[i + 1 :]]
        refute = disj([failing, *both])
        if refute is not FALSE and self.knowledge.value(refute) is not False:
            if self.pending is not None and self.pending[0] == step:
                return NOT_HANDLED  # a PAR sibling: no solver call inside the timepoint
            self._commit()
            key = (tuple(d.chosen for d in self.decider.taken), "perform", step)
            ok = self._perform_checks.get(key)
            if ok is None:
                ok = self._perform_checks[key] = self._feasible(SymBool(refute)) is False
            if not ok:
                return NOT_HANDLED
        self._pend(step, entries, disj(conds), span)
        return self._return_value(step)

    def _pend(self, step: int, entries: list[tuple], defined: Any, span) -> None:
        """Add events to the timepoint being built (performs of one PAR share it)."""
        if self.pending is not None and self.pending[0] == step:
            self.pending[1].extend(entries)
            self.pending[2].append(defined)
            self.action_spans.setdefault(step, []).append(span)
            return
        if self.pending is not None and step <= self.pending[0]:
            raise Unsupported("a perform inside PAR after a decision on a sibling", span)
        self._commit()
        if step >= self.options.max_depth:
            raise _Stop(PathEnd.CUT, (f"at depth {self.options.max_depth}", "--max-depth"))
        self.pending = (step, list(entries), [defined])
        self.action_spans[step] = [span]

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

    def _commit(self) -> None:
        """Close the pending timepoint: its events happen, nothing else; check safety.

        Events of symbolic performs happen exactly when their conditions hold, and
        some option of each such perform holds (the paths a split would follow).
        Each option that has a model before the events must still have one after,
        or the environment contradicts that option's action: reported as an
        inconsistency, as on the path a split would have made for it.
        """
        if self.pending is None:
            return
        step, entries, defined = self.pending
        self.pending = None
        defined = [d for d in defined if d is not TRUE]
        conditional = bool(defined) or any(c is not TRUE for _, c in entries)
        if conditional:
            entries = self._feasible_entries(step, _by_event(entries))
            if not entries:
                raise Infeasible()  # no option of the perform has a model: not a path
        self.actions[step] = entries
        chosen = tuple(sorted(entries, key=lambda x: repr(x[0])))
        s = self.session

        def apply() -> None:
            s.set_horizon(step + 1)
            if all(c is TRUE for _, c in chosen):
                s.happens_exactly(step, [e for e, _ in chosen])
            else:
                s.happens_when(step, [(e, SymBool(c).build(s)) for e, c in chosen])
            for d in defined:
                s.add(SymBool(d).build(s))

        for d in defined:
            self.knowledge.learn(d)
        if not self.replay.op(("time", step, chosen, tuple(defined)), apply, step + 1):
            self._safe_through = step + 1
            return  # checked when this prefix was first explored
        if conditional and len(entries) > 1:
            self._options_survive(step, entries)
        # No separate consistency call here: a violation found below is a model, and
        # a path that never meets a model again is checked at its end (or at its next
        # decision), so an inconsistent path is always reported, never counted as safe.
        self._check(self.safety, "safety", self.decider.taken)
        self._safe_through = step + 1

    def _feasible_entries(self, step: int, entries: list[tuple]) -> list[tuple]:
        """The events of a symbolic perform whose condition has a model before it."""
        index = list(range(len(entries)))
        conds = {i: SymBool(entries[i][1]) for i in index}
        feasible = self._feasible_options(f"perform at {step}", index, conds)
        return [entries[i] for i in feasible]

    def _options_survive(self, step: int, entries: list[tuple]) -> None:
        """Every option of a symbolic perform still has a model once its event
        happened (at most one solver call per option)."""
        built = {i: SymBool(c).build(self.session) for i, (_, c) in enumerate(entries)}
        survivors = self._with_models(built, list(built))
        lost = [i for i in built if i not in survivors]
        if lost:
            self.actions[step] = [(entries[lost[0]][0], TRUE)]
            self._inconsistent(step)

    def _ensure_consistent(self) -> None:
        """The path so far has a model, or it is reported as an inconsistency."""
        self.replay.sync()
        result = self.session.solve()
        if result is None:
            raise _Stop(PathEnd.UNKNOWN)
        if result is False:
            self._inconsistent(max(self.actions, default=0))

    def _inconsistent(self, step: int) -> None:
        clash, first = self._clash()
        self.inconsistency = {
            "time": first if first is not None else step,
            "actions": {str(t): a for t, a in self._actions_text().items()},
            "path": [p.to_json() for p in self._path(self.decider.taken)],
            "core": clash,
        }
        raise _Stop(PathEnd.INCONSISTENT, self.inconsistency)

    def _clash(self) -> tuple[list[str], int | None]:
        """The clashing source sentences and the first impossible timepoint, from a
        one-shot encoding of the path's actions."""
        from seecer.dec.reasoner import load_domain
        from seecer.verify.sequence import InconsistentSequence, verify_sequence

        steps = [self.actions.get(t, []) for t in range(max(self.actions, default=-1) + 1)]
        if not self.domain_path or any(len(evs) != 1 or evs[0][1] is not TRUE for evs in steps):
            return [], None
        texts = [ir.format_value(evs[0][0]) for evs in steps]
        try:
            verify_sequence(load_domain(self.domain_path), texts)
        except InconsistentSequence as exc:
            return list(exc.core), exc.time
        except SeecerError:
            return [], None
        return [], None

    # ------------------------------------------------------------ properties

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
                g = mk_or(_disjuncts(self._violation(p) for p in props))
                self._viol_cache[key] = g
            return g
        incremental = self._safe_through == h - 1 and h > s.tmin and s.grows_from(h - 1)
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

    def _is_open(self, name: str | None) -> bool:
        return (name or "?") in self.open or not self._shrinking()

    def _check(self, props: list[Sentence], kind: str, taken) -> None:
        props = [p for p in props if self._is_open(p.name)]
        if not props:
            return
        self.replay.sync()
        s = self.session
        any_viol = self._to_refute(kind, props)
        if any_viol is False:
            return
        lit = s.lit(any_viol)
        result = s.solve([lit])
        if result is None:
            raise _Stop(PathEnd.UNKNOWN)
        if not result:
            return
        if kind == "safety":
            self.replay.forget_last()  # not checked for the properties still open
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
        cx = PlanCounterexample(
            Counterexample(model, violations),
            self._inputs_text(model, taken),
            self._path(taken),
            self._actions_text(true),
            {t: list(spans) for t, spans in self.action_spans.items() if t in self.actions},
        )
        self.counterexamples.append(cx)
        self._failed([v.property for v in violations])
        raise _Stop(PathEnd.VIOLATED, cx)

    def _actions_text(self, true=None) -> dict[int, list[str]]:
        """The events of each timepoint: in a model, those whose condition holds
        there; without one, every event a symbolic perform may stand for."""
        out = {}
        for t, entries in sorted(self.actions.items()):
            out[t] = [
                ir.format_value(e)
                for e, c in entries
                if c is TRUE or true is None or evaluate(SymBool(c).build(self.session), true)
            ]
        return out

    def _inputs_text(self, model: DecModel, taken) -> dict[str, str]:
        out = {}
        for d in taken:
            if d.label.startswith("input "):
                out[d.label[len("input ") :]] = d.text
        return out

    def _path(self, taken) -> list[PathStep]:
        steps = []
        for d in taken:
            span = d.span
            steps.append(
                PathStep(
                    span.file if span else "?",
                    span.line if span else 0,
                    span.column if span else 0,
                    f"{d.label}: {d.text}",
                    _source_line(span),
                )
            )
        return steps

    # ------------------------------------------------------------ decisions

    def truth(self, value: SymBool, span) -> bool:
        memo = self._decided.get(value.expr)
        if memo is not None:
            return memo
        self._commit()
        cond = {True: value, False: value.negate()}
        known = self.knowledge.value(value.expr)
        if known is not None:
            options = [known]  # the path's assumptions already decide it
        else:
            options = self._feasible_options(value.origin, [True, False], cond)
        i = self.decider.choose(
            value.origin or "branch", options, _always, span, lambda o: "true" if o else "false"
        )
        chosen = options[i]
        self._assume(cond[chosen])
        self._decided[value.expr] = chosen
        self._decided[value.negate().expr] = not chosen
        return chosen

    def branch_external(self, value: Any, span) -> bool:
        """A branch on an external's value: both sides, no condition on the environment
        (the external may return anything); decided once per value and path."""
        key = ("external", value.serial)
        memo = self._decided.get(key)
        if memo is not None:
            return memo
        self._commit()
        label = f"external {value.name.lower()}"
        i = self.decider.choose(label, [True, False], _always, span, lambda o: f"{o}".lower())
        self._decided[key] = (True, False)[i]
        return (True, False)[i]

    def choose(self, value: SymChoice, span) -> Any:
        memo = self._chosen.get(value)
        if memo is not None:
            return memo[0]
        self._commit()
        conds = {v: SymBool(e, value.origin) for v, e in value.options}
        forced = self._forced(conds)
        if forced is not None:
            options = [forced]
        else:
            options = self._feasible_options(value.origin, [v for v, _ in value.options], conds)
        label = value.origin or f"value of sort {value.sort}"
        i = self.decider.choose(label, options, _always, span, _show_plan_value)
        chosen = options[i]
        self._assume(conds[chosen])
        self._chosen[value] = (chosen,)
        return chosen

    def _feasible_options(self, label: str, options: list, conds: dict) -> list:
        """The options whose condition the path allows, computed once per decision node.

        Found by model enumeration: find a model in which some option not found yet
        holds, note every option it makes true, repeat; so k feasible options cost
        at most k+1 solver calls, and an option never explored is never an
        infeasible run. Asking each time for a model of the open options (rather
        than excluding the found ones) matters when the environment allows a model
        with none of a choice's values: such a model is not an execution of the
        plan (the action returned nothing) and must not end the enumeration.
        """
        key = (tuple(d.chosen for d in self.decider.taken), label)
        cached = self._options_cache.get(key)
        if cached is not None:
            return cached
        fixed = [o for o in options if conds[o].expr is TRUE]
        if fixed:
            result = fixed if len(fixed) == len(options) else None
            if result is not None:
                self._options_cache[key] = result
                return result
        self.replay.sync()
        s = self.session
        known = self.knowledge
        built = {o: conds[o].build(s) for o in options}
        open_ = [
            o for o in options if built[o] is not False and known.value(conds[o].expr) is not False
        ]
        found = self._with_models(built, open_)
        result = [o for o in options if o in found]
        if not result:
            self._ensure_consistent()  # no option at all: is the path itself possible?
        self._options_cache[key] = result
        return result

    def _with_models(self, built: dict[Any, GF], candidates: list) -> list:
        """The candidates whose formula has a model in the current scope: ask for a
        model of some candidate not found yet, note all it satisfies, repeat (at
        most one solver call per candidate, plus one that finds no model)."""
        s = self.session
        found: list = []
        open_ = list(candidates)
        while open_:
            some = mk_or(built[o] for o in open_)
            result = s.solve([] if some is True else [s.lit(some)])
            if result is None:
                raise _Stop(PathEnd.UNKNOWN)
            if not result:
                break
            true = s.backend.model_view()
            hit = [o for o in open_ if evaluate(built[o], true)]
            found.extend(hit)
            open_ = [o for o in open_ if o not in hit]
        return found

    def _forced(self, conds: dict) -> Any:
        """The one option of a choice the path's known literals leave, if they make it
        true (options known false are out; a known-true one holds in every model)."""
        known = self.knowledge
        left = [(o, known.value(c.expr)) for o, c in conds.items()]
        left = [(o, v) for o, v in left if v is not False]
        if len(left) == 1 and left[0][1] is True:
            return left[0][0]
        return None

    def _feasible(self, cond: SymBool) -> bool | None:
        if cond.expr is TRUE:
            return True
        if cond.expr is FALSE:
            return False
        self.replay.sync()
        s = self.session
        g = cond.build(s)
        if g is True:
            return True
        if g is False:
            return False
        return s.solve([s.lit(g)])

    def _assume(self, cond: SymBool) -> None:
        if cond.expr is TRUE:
            return
        if self.knowledge.value(cond.expr) is True:
            return  # implied by conditions already assumed on this path
        self.knowledge.learn(cond.expr)
        s = self.session
        self.replay.op(("assume", cond.expr), lambda: s.add(cond.build(s)))

    external_specs: dict = {}  # canonical external name -> ExternalSpec (the binding's)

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
        memo_key = ("external value", value.serial, sort)
        if memo_key in self._decided:
            return self._decided[memo_key]
        self._commit()
        options = [self.mapper.to_plan(v) for v in self.dom.domain(sort)]
        label = f"external {value.name.lower()} as {key.lower()}"
        i = self.decider.choose(label, options, _always, span, _show_plan_value)
        self._decided[memo_key] = options[i]
        return options[i]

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


_LINES: dict[str, list[str]] = {}


def _selected(dom: Domain, options: PlanOptions) -> tuple[list[Sentence], list[str]]:
    """The environment's properties and the built-in ones to check: `--only` names
    either kind (only built-ins named: no environment property); `--allow-failure`
    turns the built-ins off."""
    only = options.only
    if not only:
        return select_properties(dom, None), [] if options.allow_failure else list(BUILTINS)
    named = [n for n in only if n in BUILTINS]
    others = [n for n in only if n not in BUILTINS]
    props = select_properties(dom, others) if others or not named else []
    builtins = [] if options.allow_failure else [n for n in BUILTINS if n in named]
    return props, builtins


def _failing(records: list[PathRecord]) -> set[str]:
    """The properties the violated records show failing."""
    return {
        v.property
        for r in records
        if r.end is PathEnd.VIOLATED
        for v in r.detail.counterexample.violations
    }


def _notes(ex: Exploration, checked: list[str]) -> list[str]:
    """Paths that ended in a run-time error or an uncaught failure nobody checked:
    not a verdict, but the user should know the plan aborts there. (A path run
    again past a built-in's counterexample ends there too: that one is checked.)"""
    ended: dict[str, list[Aborted]] = {}
    for r in ex.records:
        aborted = r.detail if isinstance(r.detail, Aborted) else None
        if r.end is PathEnd.DONE and aborted is not None and aborted.builtin not in checked:
            ended.setdefault(r.detail.builtin, []).append(r.detail)
    out = []
    for builtin, items in ended.items():
        what = "a run-time error" if builtin == NO_RUNTIME_ERROR else "an uncaught failure"
        n = len(items)
        out.append(
            f"{n} path{'s' if n != 1 else ''} ended in {what} ({builtin} not checked), "
            f"the first: {items[0].text}"
        )
    return out


def _explored(ex: Exploration) -> str:
    """What a stopped search explored: "3 paths explored, stopped inside path 4
    after 12 decisions"."""
    paths = f"{ex.paths} path{'s' if ex.paths != 1 else ''} explored"
    if ex.stopped_at is not None:
        return f"{paths}, stopped inside path {ex.paths + 1} after {ex.stopped_at} decisions"
    return paths


def _cut_reasons(ex: Exploration) -> list[str]:
    """One reason per limit that cut paths, naming the limit and its flag:
    "1 path cut at depth 1000 (--max-depth)"."""
    cuts: dict[Any, int] = {}
    for r in ex.records:
        if r.end is PathEnd.CUT:
            cuts[r.detail] = cuts.get(r.detail, 0) + 1
    out = []
    for detail, n in cuts.items():
        paths = f"{n} path{'s' if n != 1 else ''} cut"
        if isinstance(detail, tuple) and len(detail) == 2:
            where, flag = detail
            out.append(f"{paths} {where}" + (f" ({flag})" if flag else ""))
        else:
            out.append(f"{paths} by a limit")
    return out


def _error_text(exc: CplError) -> str:
    """A run-time error as reported: where, what, and on which values."""
    text = str(exc)
    values = getattr(exc, "values", ()) if isinstance(exc, SymbolicError) else ()
    if values:
        from seecer.cpl.values import lisp_text

        text += " (arguments: " + ", ".join(lisp_text(v) for v in values) + ")"
    return "run-time error: " + text


def _failure_text(failure, span) -> str:
    """An uncaught plan failure as reported (where it was raised, when known)."""
    where = f"{span}: " if span is not None else ""
    message = f" {failure.message}" if failure.message else ""
    return f"uncaught failure: {where}{failure.type}{message}"


def _source_line(span) -> str:
    """The text of the plan line a decision was made on (for reports)."""
    if span is None:
        return ""
    lines = _LINES.get(span.file)
    if lines is None:
        try:
            with open(span.file) as fh:
                lines = fh.read().splitlines()
        except OSError:
            lines = []
        _LINES[span.file] = lines
    return lines[span.line - 1].strip() if 0 < span.line <= len(lines) else ""


def _disjuncts(formulas) -> list:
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


def _by_event(entries: list[tuple]) -> list[tuple]:
    """(event, condition) pairs with one pair per event (conditions joined)."""
    conds: dict[Any, list] = {}
    for event, cond in entries:
        conds.setdefault(event, []).append(cond)
    return [(event, disj(cs)) for event, cs in conds.items()]


def _always(_: Any) -> bool:
    return True


def _show_plan_value(v: Any) -> str:
    from seecer.cpl.values import lisp_text

    return lisp_text(v)


class _World:
    def __init__(self, verifier: PlanVerifier) -> None:
        self.v = verifier

    def perform(self, designator: dict, step: int, span) -> Any:
        return self.v.perform(designator, step, span)

    def call_function(self, name: str, args: list[Any], span) -> Any:
        return self.v.call_function(name, args, span)

    def external_spec(self, name: str) -> Any:
        return self.v.external_spec(name)

    def choose_external_value(self, desig: Any, key: str, value: Any, span) -> Any:
        return self.v.choose_external_value(desig, key, value, span)

    def external_call(self, spec: Any, args: list[Any], span) -> Any:
        return self.v.external_call(spec, args, span)

    def perform_options(self, options: list, step: int, span) -> Any:
        return self.v.perform_options(options, step, span)


class _Oracle:
    def __init__(self, verifier: PlanVerifier) -> None:
        self.v = verifier

    def truth(self, value: SymBool, span) -> bool:
        return self.v.truth(value, span)

    def choose(self, value: SymChoice, span) -> Any:
        return self.v.choose(value, span)

    def branch_external(self, value: Any, span) -> bool:
        return self.v.branch_external(value, span)


def load_plan(path: str):
    """Read and expand a CPL plan file (located errors on bad input; `read_source`
    refuses special and huge files and locates invalid UTF-8)."""
    return expand_program(read_text(read_source(path, "the plan"), str(path)))


def verify_plan(
    plan_path: str,
    dom: Domain,
    binding: Binding | None = None,
    options: PlanOptions | None = None,
) -> PlanResult:
    """Verify the plan in `plan_path` against a loaded environment."""
    program = load_plan(plan_path)
    verifier = PlanVerifier(program, dom, binding or Binding(), options or PlanOptions())
    return verifier.run()
