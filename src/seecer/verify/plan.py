"""Plan verification: symbolic execution of a CPL plan against a DEC environment.

`PlanVerifier` sets a run up, runs the search and gives the verdict. The parts
it wires together, each in its own module:
- `seecer.symex.path.PathState`: the state of the path being run;
- `seecer.symex.decide.Brancher`: its branch decisions (the interpreter's oracle);
- `seecer.verify.store.SessionStore`: the environment those decisions ask, over
  one incremental DEC `Session` whose scopes mirror the path;
- `seecer.verify.world.PlanWorld`: performs as timepoints, functions, externals;
- `seecer.verify.checks.PropertyChecker`: the properties, and counterexamples;
- `seecer.verify.split`: the search split into tasks (`--jobs`, `--cluster`).

Every `perform` at plan step t becomes `Happens(E, t)` (nothing else happens at
t), the horizon grows to t+1, and the safety properties are checked over
0..t+1; at the end of a path the goals are checked with End = the last
timepoint. Branches on symbolic values are decided by the solver: each side is
followed only if path condition & environment have a model.
"""

from __future__ import annotations

import gc
import time as _time
from dataclasses import replace
from typing import Any

from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.expand import expand_program
from seecer.cpl.reader import read_text
from seecer.cpl.values import lisp_text
from seecer.dec.domain import Domain
from seecer.dec.session import Session
from seecer.errors import SeecerError
from seecer.source import read_source
from seecer.stopping import Budget, Interrupted
from seecer.symex.decide import Brancher
from seecer.symex.externals import ExternalCut
from seecer.symex.path import PathState, PathStop
from seecer.symex.search import (
    Decider,
    Exploration,
    Limits,
    PathEnd,
    PathRecord,
    explore,
    mark_interrupted,
)
from seecer.verify import parallel, split
from seecer.verify.binding import Binding, Mapper
from seecer.verify.checks import OpenProperties, PropertyChecker
from seecer.verify.outcome import (
    decide_verdict,
    error_text,
    failure_text,
    notes,
    searched_everything,
)
from seecer.verify.path_report import InconsistencyExplainer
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
from seecer.verify.plan_setup import check_entry, entry_inputs, interpreter, selected_properties
from seecer.verify.store import SessionStore
from seecer.verify.world import PlanWorld

__all__ = [
    "BUILTINS",
    "NO_RUNTIME_ERROR",
    "NO_UNCAUGHT_FAILURE",
    "Aborted",
    "PathStep",
    "PlanCounterexample",
    "PlanOptions",
    "PlanResult",
    "PlanVerifier",
    "Unsupported",
    "load_plan",
    "verify_plan",
]


class PlanVerifier:
    """Everything one `seecer verify` run needs, built once."""

    progress = None  # a callable(paths, depth, solver_calls), set by a front end
    # Explores the whole tree in place of this process (`seecer.verify.cluster`):
    # a callable(verifier, limits, stop) -> Exploration, merged with `adopt`.
    explorer = None

    def __init__(
        self, program, dom: Domain, binding: Binding, options: PlanOptions, domain_path: str = ""
    ) -> None:
        self.program = program
        self.dom = dom
        self.domain_path = domain_path  # where the environment was read (for front ends)
        self.options = options
        self.mapper = Mapper(dom, binding)
        self.properties, self.builtins = selected_properties(dom, options)
        self.safety = [p for p in self.properties if p.kind == "safety"]
        self.goals = [p for p in self.properties if p.kind == "goal"]
        low = dom.ranges["time"][0] if "time" in dom.ranges else 0
        dom.set_range("time", low, low)
        # The plan decides what happens; an environment's `completion Happens` would
        # make every event false, so it is set aside (as `seecer sequence` does).
        dom.completions = [c for c in dom.completions if c.pred != "Happens"]
        self.session = Session(dom, backend=options.backend, solver=options.solver)
        self.explainer = InconsistencyExplainer()
        self.store = SessionStore(self.session, self.explainer)
        names = {p.name or "?" for p in self.properties} | set(self.builtins)
        self.open = OpenProperties(names, shrinking=not options.all and not options.first)
        self.checker = PropertyChecker(dom, self.store, self.open)
        self.world = PlanWorld(
            dom,
            self.mapper,
            self.store,
            self.checker,
            self.safety,
            options.max_depth,
            self.properties,
        )
        self.brancher = Brancher(self.store, self.world.close_timepoint, lisp_text)
        self.world.brancher = self.brancher
        self._native_cache: dict = {}
        self.reasons: list[str] = []
        self.budget = Budget(options.timeout)
        self._worker_stats = [0, 0.0, 0.0]  # solver calls, ground s, solve s in workers
        check_entry(program, options)

    @property
    def external_specs(self) -> dict:
        """The binding's `[externals]` overrides (canonical name -> ExternalSpec)."""
        return self.world.external_specs

    @external_specs.setter
    def external_specs(self, specs: dict) -> None:
        self.world.external_specs = specs

    @property
    def counterexamples(self) -> list[PlanCounterexample]:
        return self.checker.counterexamples

    @counterexamples.setter
    def counterexamples(self, cxs: list[PlanCounterexample]) -> None:
        self.checker.counterexamples = cxs

    # ------------------------------------------------------------ set-up

    def set_budget(self, budget: Budget) -> None:
        """The budget of what runs next (checked in paths and by the solver)."""
        self.budget = budget
        self.session.backend.budget = budget

    def reset_for_task(self, open_names: set[str]) -> None:
        """A task of a split search starts: no counterexample, reason or
        inconsistency of its own yet, and the properties `open_names` open."""
        self.counterexamples, self.reasons = [], []
        self.explainer.last = None
        self.open.names = set(open_names)

    # ------------------------------------------------------------ the search

    def progress_hook(self, ex: Exploration, record: PathRecord) -> None:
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
        self.set_budget(Budget(self.options.timeout, start=self.options.started or start))
        limits = Limits(self.options.max_paths, self.options.timeout, budget=self.budget)
        try:
            self._initial_check()
        except Interrupted as stop:
            return self._result(mark_interrupted(Exploration(), stop.reason, None), start)
        except PathStop as stop:  # a safety property fails at timepoint 0, whatever the plan does
            # No path was run: the other properties are not checked (never shown to hold).
            cut = Exploration([PathRecord(stop.end, [], stop.detail)], complete=False)
            cut.stop_reason = "stopped at a safety violation at timepoint 0, before any action"
            return self._result(cut, start)
        if self.explorer is not None:
            # an outside explorer (--cluster) that cannot merge open properties merges as --first
            if not self.options.all and not getattr(self.explorer, "merges_open", False):
                self.options = replace(self.options, first=True)
                self.open.shrinking = False
            exploration = self.explorer(self, limits, self.stops)
        elif self.options.jobs > 1 and parallel.can_fork():
            exploration = split.explore_split(self, limits, self.stops)
        else:
            exploration = explore(
                self.run_path,
                limits,
                self.stops,
                self.progress_hook,
                again=self.again,
                strategy=self.options.search,
            )
        return self._result(exploration, start)

    def again(self, record: PathRecord) -> bool:
        """Follow a violated path past its violation: the properties still open
        must be checked on the rest of it too."""
        if record.end is not PathEnd.VIOLATED or not self.open.shrinking or not self.open.names:
            return False
        closed, self.open.closed = self.open.closed, False
        if not closed:  # no progress (cannot happen: checks ask only open properties)
            note = "a violated path was not followed past its violation"
            if note not in self.reasons:
                self.reasons.append(note)  # so no property is shown to hold
        return closed

    def stops(self, record: PathRecord) -> bool:
        """Does the search end with this path? At an inconsistency; at a
        counterexample with --first, or once every property has one (never with
        --all, which collects them all)."""
        if record.end is PathEnd.INCONSISTENT:
            return True
        if record.end is not PathEnd.VIOLATED or self.options.all:
            return False
        return self.options.first or not self.open.names

    def run_subtree(self, prefix: list[int], limits: Limits) -> tuple:
        """One task of a search split by an outside explorer (`--cluster`, which runs
        with `first`: the open properties never shrink): the paths below `prefix`,
        depth-first. Returns the exploration (concrete traces dropped), the reasons
        for Unknown met, and the (solver calls, grounding s, solving s) it took, for
        `adopt` to merge."""
        st = self.session.stats
        self.reset_for_task(self.open.names)
        before = (st.solver_calls, st.ground_seconds, st.solve_seconds)
        self.set_budget(Budget(limits.timeout, limits.cancelled))
        limits = replace(limits, budget=self.budget)
        ex = explore(
            self.run_path,
            limits,
            self.stops,
            root=prefix,
            again=self.again,
            strategy=self.task_strategy(),
        )
        split.drop_traces(ex)
        after = (st.solver_calls, st.ground_seconds, st.solve_seconds)
        return ex, self.reasons, tuple(a - b for a, b in zip(after, before, strict=True))

    def task_strategy(self):
        """The search order inside a split search: depth-first (its merge needs it)."""
        return parallel.task_strategy(self.options.search)

    def merge_open(self, top, parts, everything, limits, used) -> Exploration:
        """The sequential search's exploration from a split one (`split.merge_open`)."""
        return split.merge_open(self, top, parts, everything, limits, used)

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
        self.explainer.last = bad[0] if bad else None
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

    # ------------------------------------------------------------ one path

    def _initial_check(self) -> None:
        if self.session.solve() is False:
            raise SeecerError(
                "the environment has no model at timepoint 0: it contradicts itself "
                "(run `seecer dec` on it to see an unsatisfiable core)"
            )
        self._start_path(Decider([]))
        self.checker.check(self.safety, "safety")

    def _start_path(self, decider: Decider) -> PathState:
        path = PathState(decider, self.session.tmin)
        for part in (self.store, self.checker, self.world, self.brancher):
            part.start(path)
        return path

    def run_path(self, decider: Decider) -> tuple[PathEnd, Any]:
        """Run the plan once along the path `decider` replays, then beyond it."""
        self._start_path(decider)
        interp = interpreter(
            self.program, self.world, self.brancher, self.options, self._native_cache
        )
        interp.poll = self.budget.check
        try:
            try:
                inputs = entry_inputs(self.program, self.options, self.mapper, self.brancher)
                trace = interp.run(self.options.entry, inputs)
            except (StepLimit, Unsupported):
                raise
            except CplError as exc:  # a run-time error: the run ends here
                self.world.close_timepoint()
                aborted = Aborted(NO_RUNTIME_ERROR, error_text(exc))
            else:
                self.world.close_timepoint()
                aborted = None
                if trace.failure is not None:
                    text = failure_text(trace.failure, interp.failure_span(trace.failure))
                    aborted = Aborted(NO_UNCAUGHT_FAILURE, text)
            if (
                aborted is not None
                and aborted.builtin in self.builtins
                and self.open.is_open(aborted.builtin)
            ):
                self.checker.builtin_violation(aborted.builtin, aborted.text)
            self.checker.check(self.goals, "goal")
            self.store.ensure_consistent()
        except PathStop as stop:
            return stop.end, stop.detail
        except ExternalCut as exc:
            if exc.message not in self.reasons:
                self.reasons.append(exc.message)
            return PathEnd.CUT, None
        except StepLimit as exc:
            steps = (f"after {self.options.max_steps} evaluation steps", "--max-steps")
            return PathEnd.CUT, exc.cut or steps
        finally:
            self.reasons.extend(r for r in self.world.noted if r not in self.reasons)
            self.world.noted.clear()
        return PathEnd.DONE, aborted or trace

    # ------------------------------------------------------------ the verdict

    def _result(self, exploration: Exploration, start: float) -> PlanResult:
        st = self.session.stats
        total = _time.perf_counter() - start
        cxs = bool(self.counterexamples)
        searched_all = searched_everything(exploration, self.options, self.reasons, cxs)
        verdict = decide_verdict(exploration, cxs, self.reasons)
        calls, ground, solve = self._worker_stats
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
            self.explainer.last,
            list(self.builtins),
            notes(exploration, self.builtins),
            searched_all,
        )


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
