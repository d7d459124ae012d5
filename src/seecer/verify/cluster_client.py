"""The client side of a cluster search: it submits the whole tree as one task,
follows the tasks through their events, stops them when a path ends the search,
searches again where the merge needs it, and merges the results in depth-first
order (see `seecer.verify.cluster`)."""

from __future__ import annotations

import time as _time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from seecer.symex.search import Exploration, Limits, PathEnd, PathRecord
from seecer.verify import parallel
from seecer.verify.cluster_base import (
    _ALL,
    _MAX_RERUNS,
    DEFAULT_SPLIT_AFTER,
    Job,
    _distributed,
    _lost_errors,
)
from seecer.verify.cluster_worker import (
    Subtree,
    TaskResult,
    _events_name,
    _failed_name,
    _job_key,
    _stop_name,
    run_task,
    task_key,
)

# ---------------------------------------------------------------- the client


@dataclass
class ClusterStats:
    """What a cluster search did: every task's result (by prefix), and the lost."""

    results: dict[tuple[int, ...], TaskResult] = field(default_factory=dict)
    lost: dict[tuple[int, ...], str] = field(default_factory=dict)
    workers: int = 0
    seconds: float = 0.0
    events: int = 0  # tasks the client heard of while they ran
    reruns: int = 0  # subtrees searched again with the sequential search's properties
    merge_seconds: float = 0.0  # merging on the client (with any search it finishes)

    @property
    def parents(self) -> dict[tuple[int, ...], tuple[int, ...] | None]:
        return {p: r.parent for p, r in self.results.items()}

    @property
    def tasks(self) -> int:
        return len(self.results) + len(self.lost)

    def task_seconds(self) -> float:
        return sum(r.seconds for r in self.results.values())

    def grounding_seconds(self) -> float:
        """Building verifiers plus grounding new timepoints, on the workers."""
        return sum(r.setup_seconds + r.part[2][1] for r in self.results.values())


@dataclass(frozen=True)
class TaskEvent:
    """A task ended its own search (told to the client while the run goes on)."""

    prefix: tuple[int, ...]
    paths: int
    stops_at: list[int] | None  # the path where it stopped the search
    handed_back: int  # subtrees it handed back


Progress = Callable[[int, int, int], None]  # (paths done, tasks running, workers)


@dataclass
class _Run:
    """One search on the cluster: its names there, and what the client knows."""

    id: str
    job: Any = None  # the future of the job
    point_var: Any = None  # the path where the search stops, for the tasks
    failed_var: Any = None  # property -> the first path known to violate it
    events: Any = None  # the queue of the tasks' events
    deadline: float | None = None
    point: list[int] | None = None
    failed: dict[str, list[int]] = field(default_factory=dict)
    paths: int = 0
    everything: frozenset[str] = frozenset()  # the properties checked
    shrinking: bool = False  # a property is dropped once it has a counterexample


def _first_mismatch(
    stats: ClusterStats, everything: frozenset[str]
) -> tuple[tuple[int, ...], frozenset[str], tuple[int, ...] | None] | None:
    """The first task, in depth-first order, with a path that the sequential
    search would have followed further: the task stopped it at a violation of
    properties only that the sequential search had dropped by then (another
    task, running at the same time, found them first). `merge_open` would
    finish the search from that path in the client, alone; instead the task's
    subtree is searched again on the cluster with the properties the
    sequential search has open where it begins (now known exactly). Its prefix,
    those properties and its parent; None when there is no such task (or the
    search ends before one)."""
    parts = {p: r.exploration for p, r in stats.results.items()}
    if () not in parts:
        return None
    _top, pieces, owners = flatten(parts)
    open_ = set(everything)
    at_start: dict[tuple[int, ...], frozenset[str]] = {}
    for piece, owner in zip(pieces, owners, strict=True):
        at_start.setdefault(owner, frozenset(open_))
        if piece is None:
            return None
        for r in piece.records:
            if r.end is PathEnd.INCONSISTENT:
                return None
            if r.end is PathEnd.VIOLATED:
                names = {v.property for v in r.detail.counterexample.violations}
                if not names & open_:
                    return owner, at_start[owner], stats.results[owner].parent
                open_ -= names
                if not open_:
                    return None
        if not piece.complete:
            return None
    return None


class ClusterSearch:
    """A `PlanVerifier.explorer` that runs the search on a Dask cluster."""

    # It merges a search that drops a property once it has a counterexample
    # (`PlanVerifier.merge_open`): the default search, not only --first.
    merges_open = True

    def __init__(
        self,
        client: Any,
        job: Job,
        split_after: float | None = DEFAULT_SPLIT_AFTER,
        progress: Progress | None = None,
        on_result: Callable[[TaskEvent], None] | None = None,
    ) -> None:
        self.client = client
        self.job = job
        self.split_after = split_after
        self.progress = progress
        self.on_result = on_result  # told of every task that ends (tests, benchmarks)
        self.stats = ClusterStats()

    def __call__(
        self, verifier: Any, limits: Limits, stop: Callable[[PathRecord], bool]
    ) -> Exploration:
        distributed = _distributed()
        start = _time.perf_counter()
        run = _Run(uuid.uuid4().hex[:12])
        run.point_var = distributed.Variable(_stop_name(run.id), client=self.client)
        run.point_var.set(None)
        run.failed_var = distributed.Variable(_failed_name(run.id), client=self.client)
        run.failed_var.set({})
        run.events = distributed.Queue(_events_name(run.id), client=self.client)
        # The job as a task's result, not scattered data: if the worker holding
        # it dies, the scheduler computes it again (from the spec it keeps).
        run.job = self.client.submit(_the_job, self.job, key=_job_key(run.id), pure=False)
        run.deadline = None if limits.timeout is None else _time.time() + limits.timeout
        everything = frozenset(verifier.open.names)  # after the initial check: every property
        run.everything, run.shrinking = everything, verifier.open.shrinking
        self.stats = ClusterStats()
        try:
            self._drive(run, (), everything, None)
            while verifier.open.shrinking and self.stats.reruns < _MAX_RERUNS:
                again = _first_mismatch(self.stats, everything)
                if again is None:
                    break
                self.stats.reruns += 1
                self._drive(run, *again)
        except BaseException:
            run.point_var.set(_ALL)  # interrupted: the running tasks end at their next path
            raise
        finally:
            self._settle(run.id, run.point_var)
            run.job.release()
            self.stats.workers = _workers(self.client)
            self.stats.seconds = _time.perf_counter() - start
            _close(run.events, run.point_var, run.failed_var)
        t0 = _time.perf_counter()
        merged = self._merge(verifier, limits, stop)
        self.stats.merge_seconds = _time.perf_counter() - t0
        return merged

    def _drive(
        self,
        run: _Run,
        prefix: tuple[int, ...],
        open_: frozenset[str],
        parent: tuple[int, ...] | None,
    ) -> None:
        """Submit the task at `prefix` and wait for it; meanwhile hear of the tasks
        that end (progress; the path where the search stops and the properties
        that fail, published to the tasks). It returns when every task below it
        has ended; its results replace those of the subtree at `prefix`."""
        distributed = _distributed()
        client, stats = self.client, self.stats
        args = (run.job, prefix, open_, run.deadline, self.split_after, run.id, parent)
        task = client.submit(run_task, *args, key=task_key(run.id, prefix), pure=False)
        last_report = 0.0
        if self.progress is not None:
            self.progress(run.paths, 1, _workers(client))
        while True:
            done = task.done()
            try:
                batch = run.events.get(batch=True)
            except Exception:  # noqa: BLE001 - heard later, or not at all: progress only
                batch = []
            for event in batch:
                self._hear(run, event)
            if done:
                break
            now = _time.perf_counter()
            if self.progress is not None and now - last_report > 0.25:
                last_report = now
                self.progress(run.paths, _running(client, run.id), _workers(client))
            try:
                distributed.wait([task], timeout=0.1)
            except TimeoutError:
                pass
        for old in [p for p in (*stats.results, *stats.lost) if p[: len(prefix)] == prefix]:
            stats.results.pop(old, None)
            stats.lost.pop(old, None)
        try:
            tree: Subtree = task.result()
        except _lost_errors(distributed) as exc:
            stats.lost[prefix] = f"{type(exc).__name__}: {exc}"
            return
        finally:
            task.release()
        stats.results.update(tree.results)
        stats.lost.update(tree.lost)

    def _hear(self, run: _Run, event: tuple) -> None:
        """A task's event: it failed (every task ends), or it ended its search."""
        if event[0] == "failed":
            run.point_var.set(_ALL)
            return
        _, prefix, n, stops_at, handed, violations = event  # lists may come as tuples
        stops_at = None if stops_at is None else list(stops_at)
        self.stats.events += 1
        run.paths += n
        if stops_at is not None and (run.point is None or stops_at < run.point):
            run.point = stops_at
            run.point_var.set(run.point)
        changed = False
        for names, path_ in violations:
            path = list(path_)
            for name in names:
                if name not in run.failed or path < run.failed[name]:
                    run.failed[name] = path
                    changed = True
        if changed:
            run.failed_var.set(dict(run.failed))
            if run.shrinking and run.everything <= set(run.failed):  # the search stops by then
                last = max(run.failed.values())
                if run.point is None or last < run.point:
                    run.point = last
                    run.point_var.set(run.point)
        if self.on_result is not None:
            self.on_result(TaskEvent(tuple(prefix), n, stops_at, handed))

    def _settle(self, run_id: str, point_var: Any) -> None:
        """End what is left of the run on the cluster (tasks orphaned by a dead
        worker's parent) and wait until none of its tasks is left there."""
        point_var.set(_ALL)
        until = _time.perf_counter() + 60
        while _time.perf_counter() < until and _ours(self.client, run_id):
            _time.sleep(0.05)

    def _merge(
        self, verifier: Any, limits: Limits, stop: Callable[[PathRecord], bool]
    ) -> Exploration:
        """The sequential search's exploration from the tasks' parts: in depth-first
        order, as `--jobs` merges (`merge_open` when the search drops a property
        once it has a counterexample, else `parallel.merge_tree`)."""
        stats = self.stats
        parts = {p: r.exploration for p, r in stats.results.items()}
        if () not in parts:
            lost = Exploration(
                complete=False, stop_reason="the cluster lost the search's root task"
            )
            return verifier.adopt(lost, [], limits)
        if verifier.open.shrinking:
            top, pieces, owners = flatten(parts)
            used: list[int] = []
            exploration = verifier.merge_open(top, pieces, set(verifier.open.names), limits, used)
            roots = list(dict.fromkeys(owners[i] for i in used))
        else:
            merged = parallel.merge_tree((), parts, stop)
            assert merged is not None  # the root is there
            exploration, roots = merged
        if not exploration.complete and exploration.stop_reason == "a task was not run":
            exploration.stop_reason = "a task was lost on the cluster: " + "; ".join(
                sorted(set(stats.lost.values()))
            )
        elif not exploration.complete and exploration.stop_reason.startswith("timeout after"):
            exploration.stop_reason = f"timeout after {limits.timeout:g} s"  # not a task's rest
        return verifier.adopt(exploration, [stats.results[r].part for r in roots], limits)


def flatten(
    parts: dict[tuple[int, ...], Exploration],
) -> tuple[Exploration, list[Exploration | None], list[tuple[int, ...]]]:
    """The tree of tasks as the one split `merge_open` takes: a top with no
    records whose tasks are the pieces, in depth-first order. A piece is a run
    of one task's records between the subtrees it handed back (the last piece
    of a task carries how it ended; the others go on); a subtree not run is a
    None piece. Also the task each piece comes from."""
    pieces: list[Exploration | None] = []
    owners: list[tuple[int, ...]] = []

    def walk(prefix: tuple[int, ...]) -> None:
        ex = parts.get(prefix)
        if ex is None:
            pieces.append(None)
            owners.append(prefix)
            return
        piece = Exploration(runs=ex.runs)
        for _pos, is_task, item in parallel.depth_first_items(ex):
            if is_task:
                pieces.append(piece)
                owners.append(prefix)
                piece = Exploration()
                walk(tuple(ex.tasks[item][1]))
            else:
                piece.records.append(item)
        piece.complete, piece.stop_reason = ex.complete, ex.stop_reason
        piece.interrupted, piece.stopped_at = ex.interrupted, ex.stopped_at
        pieces.append(piece)
        owners.append(prefix)

    walk(())
    top = Exploration(tasks=[(0, list(o)) for o in owners])
    return top, pieces, owners


def _the_job(job: Job) -> Job:
    return job


def _close(events: Any, *variables: Any) -> None:
    for thing in (*(v.delete for v in variables), events.close):
        try:
            thing()
        except Exception:  # noqa: BLE001 - the scheduler forgets them with the client
            pass


def _ours(client: Any, run_id: str) -> bool:
    """Is a task of this run still on the scheduler?"""
    mark = f"seecer-{run_id}-"
    try:
        return bool(
            client.run_on_scheduler(
                lambda dask_scheduler: any(str(k).startswith(mark) for k in dask_scheduler.tasks)
            )
        )
    except Exception:  # noqa: BLE001 - cannot tell: do not wait
        return False


def _running(client: Any, run_id: str) -> int:
    mark = f"seecer-{run_id}-"
    try:
        return sum(1 for ks in client.processing().values() for k in ks if str(k).startswith(mark))
    except Exception:  # noqa: BLE001 - progress only
        return 0


def _workers(client: Any) -> int:
    try:
        return len(client.scheduler_info().get("workers", {}))
    except Exception:  # noqa: BLE001 - progress only
        return 0
