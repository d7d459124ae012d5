"""A plan's path search on several cores: the search tree split into subtrees.

The verifier explores the top of the tree itself, up to `split_at` branchings
per path; each subtree below becomes a task (`explore(split_at=...)`). Worker
processes forked from the verifier explore the tasks depth-first. Forking
shares everything built so far (the grounded session, the solver's clauses,
the caches) instead of grounding again in every worker.

The parts are merged in depth-first order, the order the sequential search
would have met them: the verdict, the paths, the path of the first
counterexample, the inconsistency, and the point where a search that stops
early stops are those of the sequential search, so `--jobs` changes the time
taken, never the answer. (The model shown for a counterexample comes from
another solver's state, so it may differ where the path leaves it open.)
The merge is depth-first, so a split search (and each of its tasks) runs with
the depth-first strategy: `task_strategy` refuses any other `--search`.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time as _time
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures import TimeoutError as FuturesTimeout
from typing import Any

from seecer import stopping
from seecer.errors import SeecerError
from seecer.symex.search import Exploration, PathRecord
from seecer.symex.strategy import DepthFirst, StrategyFactory, is_depth_first, parse_search

# What a worker process runs a task with: set in the parent just before forking.
_TASK_RUNNER: Callable[[list[int], float | None], Any] | None = None
_CANCEL: Any = None  # an Event the parent sets once later tasks cannot matter


def cancelled() -> bool:
    """In a worker: has the parent stopped needing the running task?"""
    return _CANCEL is not None and _CANCEL.is_set()


def can_fork() -> bool:
    return "fork" in multiprocessing.get_all_start_methods()


def default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _run_task(prefix: list[int], deadline: float | None) -> Any:
    """In a worker: explore one subtree."""
    assert _TASK_RUNNER is not None
    return run_in_big_stack(_TASK_RUNNER, prefix, deadline)


def run_in_big_stack(fn: Callable[..., Any], *args: Any) -> Any:
    """`fn(*args)` in a thread with a big stack and a high recursion limit, as the
    CLI runs commands, since plans recurse deeply through the interpreter; its
    exception, if any, is raised here."""
    out: list[Any] = []
    errors: list[BaseException] = []

    def target() -> None:
        try:
            out.append(fn(*args))
        except BaseException as exc:  # noqa: BLE001 - handed back to the caller
            errors.append(exc)

    old = threading.stack_size()
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 200_000))
    threading.stack_size(512 * 1024 * 1024)
    try:
        worker = threading.Thread(target=target, name="seecer-task")
        worker.start()
        worker.join()
    finally:
        threading.stack_size(old)
    if errors:
        raise errors[0]
    return out[0]


def run_tasks(
    tasks: list[list[int]],
    runner: Callable[[list[int], float | None], Any],
    jobs: int,
    deadline: float | None,
    stops: Callable[[Any], bool],
) -> list[Any | None]:
    """Run `runner(prefix, deadline)` for every task on `jobs` forked workers.

    Results come back in task order; once a task's result `stops` the search,
    later tasks are cancelled (None in their place) and earlier ones still run.
    """
    global _TASK_RUNNER, _CANCEL
    ctx = multiprocessing.get_context("fork")
    _TASK_RUNNER = runner
    _CANCEL = ctx.Event()
    sys.stdout.flush()
    sys.stderr.flush()
    results: list[Any | None] = [None] * len(tasks)
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_worker_init)
    stopped = False
    try:
        futures: list[Future] = [pool.submit(_run_task, t, deadline) for t in tasks]
        first_stop = len(tasks)
        for i, fut in enumerate(futures):
            if i > first_stop:
                fut.cancel()
                continue
            if not _wait(fut, deadline):
                stopped = True  # Ctrl-C or the deadline: the parent reports what it has
                break
            results[i] = fut.result()
            if stops(results[i]):
                first_stop = i
                _CANCEL.set()  # running later tasks give up at their next path
                for later in futures[i + 1 :]:
                    later.cancel()
    except BaseException:
        stopped = True
        raise
    finally:
        if stopped:
            _CANCEL.set()
            _terminate(pool)
        else:
            pool.shutdown(wait=True)
        _TASK_RUNNER = None
        _CANCEL = None
    return results


GRACE = 1.0  # seconds a worker may overrun the deadline (a solver call that cannot stop)


def _wait(fut: Future, deadline: float | None) -> bool:
    """Wait for a task's result, polling for a requested stop (Ctrl-C) and the
    deadline (plus GRACE); False when the parent must stop waiting."""
    while True:
        try:
            fut.exception(timeout=0.1)
            return True
        except FuturesTimeout:
            pass
        if stopping.requested():
            return False
        if deadline is not None and _time.perf_counter() > deadline + GRACE:
            return False


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop every worker now and wait for them (a worker may be in a native solver
    call that cannot be interrupted: SIGTERM ends it without freeing anything)."""
    processes = list(getattr(pool, "_processes", {}).values())
    for proc in processes:
        if proc.is_alive():
            proc.terminate()
    pool.shutdown(wait=True, cancel_futures=True)
    for proc in processes:
        proc.join(timeout=5)
        if proc.is_alive():
            proc.kill()
            proc.join()


def _worker_init() -> None:
    """In a worker: Ctrl-C is the parent's business (the parent terminates workers);
    a KeyboardInterrupt here would print a traceback and leave the solver mid-call."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    stopping.reset()


def task_strategy(search: str) -> StrategyFactory:
    """The strategy of a split search's top and tasks (`--jobs`, `--cluster`): the
    depth-first one, the order `merge` interleaves them in. Another `--search` is
    refused (SeecerError, exit 2) rather than merged out of order."""
    parse_search(search)  # a bad value says so first
    if not is_depth_first(search):
        raise SeecerError(
            f"--search {search}: --jobs N>1 and --cluster search depth-first only "
            "(their tasks are merged in depth-first order); give --search dfs or --jobs 1"
        )
    return DepthFirst


def depth_first_items(top: Exploration) -> list[tuple[int, int, Any]]:
    """The top of a split search in depth-first order: its records and its tasks,
    each as (position, 1 for a task or 0 for a record, task index or record). A task
    at position p comes before the top's record p (the records after it)."""
    items: list[tuple[int, int, Any]] = [(pos, 1, k) for k, (pos, _) in enumerate(top.tasks)]
    items += [(i, 0, r) for i, r in enumerate(top.records)]
    items.sort(key=lambda x: (x[0], -x[1]))
    return items


def merge(
    top: Exploration,
    parts: list[Exploration | None],
    stops: Callable[[PathRecord], bool],
    used: list[int] | None = None,
) -> Exploration:
    """The sequential search's exploration: the top's records and the tasks'
    explorations interleaved in depth-first order, cut where it would stop.
    The indices of the tasks that take part are appended to `used`."""
    used = used if used is not None else []
    out = Exploration(runs=top.runs)
    items = depth_first_items(top)
    for n, (_pos, is_task, item) in enumerate(items):
        last_item = n == len(items) - 1
        if is_task:
            part = parts[item]
            if part is None:
                out.complete = False
                out.stop_reason = "a task was not run"
                return out
            used.append(item)
            out.runs += part.runs
            out.records.extend(part.records)
            if part.records and stops(part.records[-1]):
                return stopped(out, last_item and part.complete)
            if not part.complete:
                out.complete = False
                out.stop_reason = part.stop_reason
                out.interrupted = part.interrupted
                return out
        else:
            out.records.append(item)
            if stops(item):
                return stopped(out, last_item and top.complete)
    if not top.complete:
        out.complete = False
        out.stop_reason = top.stop_reason
        out.interrupted = top.interrupted
    return out


def merge_tree(
    root: tuple[int, ...],
    parts: dict[tuple[int, ...], Exploration],
    stops: Callable[[PathRecord], bool],
) -> tuple[Exploration, list[tuple[int, ...]]] | None:
    """`merge` applied recursively: `parts` maps the root prefix of each task to
    its exploration, whose own `tasks` (subtrees it handed back) are other
    entries. The sequential search's exploration of the subtree at `root`, and
    the roots of the tasks that take part in it, in depth-first order (None if
    the task at `root` was not run)."""
    top = parts.get(root)
    if top is None:
        return None
    kids = [merge_tree(tuple(prefix), parts, stops) for _, prefix in top.tasks]
    used: list[int] = []
    merged = merge(top, [k[0] if k is not None else None for k in kids], stops, used)
    roots = [root]
    for i in used:
        kid = kids[i]
        assert kid is not None  # merge uses only the parts that were run
        roots.extend(kid[1])
    return merged, roots


def stopped(out: Exploration, nothing_left: bool) -> Exploration:
    """`out`, the search stopped at its last record (complete if nothing was left)."""
    out.complete = nothing_left
    if not nothing_left:
        out.stop_reason = "stopped at the first counterexample"
    return out


def deadline_after(timeout: float | None) -> float | None:
    return None if timeout is None else _time.perf_counter() + timeout
