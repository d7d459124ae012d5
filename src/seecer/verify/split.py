"""The path search of one plan split into tasks: `--jobs` workers on this machine,
or an outside explorer (`--cluster`) running the tasks.

The top of the tree is explored here; each subtree below `split_at` branchings
is a task (a path prefix). The tasks' explorations are merged in depth-first
order (`seecer.verify.parallel`), so the verdict, the path count and the path of
the first counterexample are those of one process. When the search drops a
property once it has a counterexample (the default), the merge also follows
which properties the sequential search would have open at each record
(`merge_open`).
"""

from __future__ import annotations

import time as _time
from typing import TYPE_CHECKING

from seecer.stopping import Budget
from seecer.symex.search import Exploration, Limits, PathEnd, PathRecord, explore
from seecer.verify import parallel
from seecer.verify.plan_result import Aborted

if TYPE_CHECKING:
    from seecer.verify.plan import PlanVerifier


def explore_split(v: PlanVerifier, limits: Limits, stop) -> Exploration:
    """The search on `jobs` forked processes, merged as one process would find it."""
    jobs = v.options.jobs
    deadline = parallel.deadline_after(limits.timeout)
    split_at = v.options.split_at
    if split_at is None:
        split_at = 4 + max(1, (jobs - 1).bit_length())
    everything = set(v.open.names)
    top = explore(
        v.run_path,
        limits,
        stop,
        v.progress_hook,
        split_at=split_at,
        again=v.again,
        strategy=v.task_strategy(),
    )
    if not top.tasks:
        return top
    st = v.session.stats
    # Each task checks the properties the top had left open where it begins:
    # a superset of what the sequential search has open there (see merge_open).
    open_at = {tuple(p): everything - failing(top.records[:pos]) for pos, p in top.tasks}

    def run_task(prefix: list[int], deadline: float | None) -> tuple:
        v.reset_for_task(open_at[tuple(prefix)])
        before = (st.solver_calls, st.ground_seconds, st.solve_seconds)
        left = None if deadline is None else max(0.0, deadline - _time.perf_counter())
        v.set_budget(Budget(left, parallel.cancelled))
        task_limits = Limits(limits.max_paths, left, parallel.cancelled, v.budget)
        ex = explore(
            v.run_path, task_limits, stop, root=prefix, again=v.again, strategy=v.task_strategy()
        )
        drop_traces(ex)
        after = (st.solver_calls, st.ground_seconds, st.solve_seconds)
        delta = tuple(a - b for a, b in zip(after, before, strict=True))
        return ex, v.reasons, delta, set(v.open.names)

    def stops(result: tuple) -> bool:
        records = result[0].records
        if not records:
            return False
        last = records[-1]
        if last.end is PathEnd.VIOLATED and v.open.shrinking:
            return not result[3]  # the task's own open properties: none left
        return stop(last)

    results = parallel.run_tasks([p for _, p in top.tasks], run_task, jobs, deadline, stops)
    used: list[int] = []
    parts = [r[0] if r else None for r in results]
    if v.open.shrinking:
        merged = merge_open(v, top, parts, everything, limits, used)
    else:
        merged = parallel.merge(top, parts, stop, used)
    return v.adopt(merged, [results[k] for k in used], limits)  # type: ignore[misc]


def drop_traces(ex: Exploration) -> None:
    """Drop the concrete traces of finished paths (a parent does not need them; a
    built-in's abort is kept)."""
    for r in ex.records:
        if r.end is PathEnd.DONE and not isinstance(r.detail, Aborted):
            r.detail = None


def merge_open(
    v: PlanVerifier,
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
                names = {x.property for x in r.detail.counterexample.violations}
                if not names & open_:
                    return continue_from(v, out, r, open_, limits)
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


def continue_from(
    v: PlanVerifier, out: Exploration, record: PathRecord, open_: set[str], limits: Limits
) -> Exploration:
    """`out` followed by the sequential search from `record`'s path on, here,
    with the properties `open_` (see `merge_open`)."""
    v.open.names = set(open_)
    left = Limits(max(0, limits.max_paths - out.paths), None, budget=v.budget)
    rest = explore(
        v.run_path,
        left,
        v.stops,
        start=[d.chosen for d in record.decisions],
        again=v.again,
        strategy=v.task_strategy(),
    )
    out.records.extend(rest.records)
    out.runs += rest.runs
    out.complete, out.stop_reason = rest.complete, rest.stop_reason
    out.interrupted, out.stopped_at = rest.interrupted, rest.stopped_at
    return out


def failing(records: list[PathRecord]) -> set[str]:
    """The properties the violated records show failing."""
    return {
        x.property
        for r in records
        if r.end is PathEnd.VIOLATED
        for x in r.detail.counterexample.violations
    }
