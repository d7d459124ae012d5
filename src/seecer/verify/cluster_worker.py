"""What runs on a Dask worker for `seecer verify --cluster`: a job's verifier built once
per content hash, and a task (a subtree) searched with it, handing its untried
siblings back from inside the worker (see `seecer.verify.cluster`)."""

from __future__ import annotations

import io
import os
import tempfile
import threading
import time as _time
import uuid
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from seecer.symex.search import Exploration, Limits, PathEnd
from seecer.verify import parallel
from seecer.verify.cluster_base import (
    _ALL,
    _POLL_EVERY,
    Job,
    _distributed,
    _lost_errors,
)

# ---------------------------------------------------------------- on a worker

_LOCK = threading.Lock()
_FREE: OrderedDict[str, list[Any]] = OrderedDict()  # job key -> idle verifiers
_KEEP_JOBS = 4  # verifiers of this many recent jobs are kept per worker process


def _acquire(job: Job) -> tuple[Any, float]:
    """An idle verifier of this job in this process, or a new one; and the seconds
    spent building it (0 when reused)."""
    with _LOCK:
        idle = _FREE.get(job.key)
        if idle:
            _FREE.move_to_end(job.key)
            return idle.pop(), 0.0
    start = _time.perf_counter()
    verifier = _build(job)
    return verifier, _time.perf_counter() - start


def _release(job: Job, verifier: Any) -> None:
    with _LOCK:
        _FREE.setdefault(job.key, []).append(verifier)
        _FREE.move_to_end(job.key)
        while len(_FREE) > _KEEP_JOBS:
            _FREE.popitem(last=False)


def _same_files(root: str, job: Job) -> bool:
    for name, text in job.files:
        try:
            if Path(root, name).read_text(encoding="utf-8") != text:
                return False
        except (OSError, UnicodeDecodeError):
            return False
    return True


def _materialize(job: Job) -> tuple[str, Callable[[str], str]]:
    """Write the job's files under this machine's temporary directory, laid out as
    on the client: the directory standing for the client's working directory,
    and where a name the client gave now is (a relative name stays as it is)."""
    base = Path(tempfile.gettempdir(), "seecer-cluster", job.key)

    def place(path: str) -> Path:
        return base / os.path.abspath(os.path.join(job.cwd, path)).lstrip(os.sep)

    for name, text in job.files:
        target = place(name)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, encoding="utf-8")
    root = place(".")
    root.mkdir(parents=True, exist_ok=True)
    return str(root), lambda name: str(place(name)) if os.path.isabs(name) else name


def _build(job: Job) -> Any:
    """Load, ground and check the job's plan and environment in this process."""
    from seecer.cpl.check import load_for_verify
    from seecer.dec.reasoner import load_domain
    from seecer.verify import path_report
    from seecer.verify.binding import Binding
    from seecer.verify.externals import match
    from seecer.verify.plan import PlanVerifier

    if _same_files(job.cwd, job):
        root, where = job.cwd, (lambda name: name)
    else:
        root, where = _materialize(job)
    with _LOCK:  # the working directory is the process's: names load as on the client
        old = os.getcwd()
        os.chdir(root)
        try:
            entry, features, strict = job.reading
            plans = [where(p) for p in job.plan]
            notes = io.StringIO()  # the client has printed the notes and warnings
            program, _, externals = load_for_verify(plans, entry, features, strict, notes)
            dom = load_domain(where(job.env), job.include)
            binding = Binding.load(where(job.binding) if job.binding else None)
        finally:
            os.chdir(old)
    here = os.path.realpath(root) == os.path.realpath(old)
    env_path = where(job.env) if here else os.path.join(root, where(job.env))
    verifier = PlanVerifier(program, dom, binding, job.options, domain_path=env_path)
    if binding.externals:
        verifier.external_specs = match(binding.externals, externals, str(job.binding))
    for name, text in job.files:  # source lines for reports, as the client sees them
        path_report._LINES[where(name)] = text.splitlines()
    verifier._initial_check()  # also the safety instances at timepoint 0
    return verifier


@dataclass
class TaskResult:
    """One task's part: `part` is `PlanVerifier.run_subtree`'s result."""

    prefix: tuple[int, ...]
    part: tuple  # (Exploration, reasons, (solver calls, grounding s, solving s))
    worker: str
    started: float  # wall clock, on the worker
    seconds: float  # wall time of the task's own search, set-up included (not its waiting)
    setup_seconds: float  # building the verifier (0 when the worker had it)
    parent: tuple[int, ...] | None = None  # the task that handed this subtree back

    @property
    def exploration(self) -> Exploration:
        return self.part[0]


@dataclass
class Subtree:
    """What a task returns: its own result and those of the subtrees it handed
    back, all keyed by prefix (each prefix once: nothing is counted twice), and
    the subtrees the cluster lost (prefix -> why)."""

    results: dict[tuple[int, ...], TaskResult] = field(default_factory=dict)
    lost: dict[tuple[int, ...], str] = field(default_factory=dict)


class _StopPoint:
    """A task's view of the path where the search stops (polled, throttled): its
    subtree is no longer needed once that path comes before it."""

    def __init__(self, variable: Any, prefix: tuple[int, ...]) -> None:
        self.variable = variable
        self.prefix = list(prefix)
        self.last = 0.0
        self.past = False

    def __call__(self) -> bool:
        now = _time.perf_counter()
        if self.past or now - self.last < _POLL_EVERY:
            return self.past
        self.last = now
        try:
            point = self.variable.get(timeout=5)
        except Exception:  # noqa: BLE001 - no answer: keep going
            return False
        self.past = point == _ALL or (point is not None and self.prefix > list(point))
        return self.past


def task_key(run_id: str, prefix: Sequence[int]) -> str:
    """The Dask key of the task at `prefix` (a fresh suffix per submission: a
    parent rerun after its worker died never meets its first run's children)."""
    return f"seecer-{run_id}-" + (".".join(map(str, prefix)) or "root") + "-" + uuid.uuid4().hex[:6]


def run_task(
    job: Job,
    prefix: tuple[int, ...],
    open_: frozenset[str],
    deadline: float | None,
    split_after: float | None,
    run_id: str,
    parent: tuple[int, ...] | None = None,
) -> Subtree:
    """A Dask task: explore the subtree at `prefix` with this worker's verifier,
    checking the properties `open_` (a superset of those the sequential search
    has open there). A task that runs longer than `split_after` seconds hands
    its untried siblings back to the scheduler from inside the worker: it
    submits each as a new task (`worker_client`, which secedes this task from
    the worker's thread pool while it waits, and rejoins after), and returns
    its own result with theirs."""
    distributed = _distributed()
    worker = distributed.get_worker()
    me = worker.get_current_task()
    events = distributed.Queue(_events_name(run_id), client=distributed.get_client())
    try:
        res, left_open, stops_at = _search(job, prefix, open_, deadline, split_after, run_id)
        res.parent = parent
        ex = res.exploration
        events.put(("done", prefix, ex.paths, stops_at, len(ex.tasks), _violations(ex)))
        out = Subtree({prefix: res})
        if ex.tasks and _wanted(worker, me):
            _hand_back(
                distributed,
                job,
                ex,
                prefix,
                frozenset(left_open),
                deadline,
                split_after,
                run_id,
                out,
            )
    except Exception:
        events.put(("failed", prefix))  # the client ends the other tasks
        raise
    return out


def _search(
    job: Job,
    prefix: tuple[int, ...],
    open_: frozenset[str],
    deadline: float | None,
    split_after: float | None,
    run_id: str,
) -> tuple[TaskResult, set[str], list[int] | None]:
    """The task's own search; with the properties still open after it, and the
    path where it stopped the search (None if it did not)."""
    distributed = _distributed()
    variable = distributed.Variable(_stop_name(run_id), client=distributed.get_client())
    started = _time.time()
    verifier, setup = _acquire(job)
    try:
        verifier.open.names = set(open_) - _failed_before(run_id, prefix)
        verifier.open.closed = False
        t0 = _time.perf_counter()

        def hand_back() -> bool:
            return split_after is not None and _time.perf_counter() - t0 > split_after

        left = None if deadline is None else max(0.0, deadline - _time.time())
        limits = Limits(
            job.options.max_paths, left, _StopPoint(variable, prefix), hand_back=hand_back
        )
        if verifier.open.names or not verifier.open.shrinking:
            part = parallel.run_in_big_stack(verifier.run_subtree, list(prefix), limits)
        else:  # every property fails before it: the sequential search stops before it
            part = (Exploration(complete=False, stop_reason="not needed"), [], (0, 0.0, 0.0))
        records = part[0].records
        stops_at = None
        if records and verifier.stops(records[-1]):
            stops_at = [d.chosen for d in records[-1].decisions]
        left_open = set(verifier.open.names)
    finally:
        _release(job, verifier)
    seconds = _time.time() - started
    name = distributed.get_worker().address
    return TaskResult(prefix, part, name, started, seconds, setup), left_open, stops_at


def _hand_back(
    distributed: Any,
    job: Job,
    ex: Exploration,
    prefix: tuple[int, ...],
    open_: frozenset[str],
    deadline: float | None,
    split_after: float | None,
    run_id: str,
    out: Subtree,
) -> None:
    """Submit the untried siblings as tasks of their own, wait for them outside
    the worker's thread pool, and add what they return to `out`. The deepest
    first: they come first in depth-first order (Dask runs higher priorities
    first). A sibling's error is raised once all have ended."""
    lost_kinds = _lost_errors(distributed)
    failure: BaseException | None = None
    with distributed.worker_client() as client:  # secede() ... rejoin()
        job_future = distributed.Future(_job_key(run_id), client=client)
        futures = [
            (
                tuple(sub),
                client.submit(
                    run_task,
                    job_future,
                    tuple(sub),
                    open_,
                    deadline,
                    split_after,
                    run_id,
                    prefix,
                    key=task_key(run_id, sub),
                    pure=False,
                    priority=len(sub),
                ),
            )
            for _, sub in ex.tasks
        ]
        distributed.wait([f for _, f in futures])
        for sub, fut in futures:
            try:
                part: Subtree = fut.result()
            except lost_kinds as exc:  # the cluster lost it: Unknown, never Safe
                out.lost[sub] = f"{type(exc).__name__}: {exc}"
                continue
            except Exception as exc:  # noqa: BLE001 - raised once all have ended
                failure = failure or exc
                continue
            finally:
                fut.release()
            out.results.update(part.results)
            out.lost.update(part.lost)
        job_future.release()
    if failure is not None:
        raise failure


def _violations(ex: Exploration) -> list[tuple[list[str], list[int]]]:
    """The properties each violated path of `ex` violates, with the path."""
    out = []
    for r in ex.records:
        if r.end is PathEnd.VIOLATED:
            names = sorted({v.property for v in r.detail.counterexample.violations})
            out.append((names, [d.chosen for d in r.decisions]))
    return out


def _failed_before(run_id: str, prefix: tuple[int, ...]) -> set[str]:
    """The properties known to fail on a path before the subtree at `prefix` in
    depth-first order: the sequential search has dropped them there, so the
    task need not check them (what it checks stays a superset of the
    sequential search's open properties, as `merge_open` needs)."""
    distributed = _distributed()
    try:
        failed = distributed.Variable(_failed_name(run_id), client=distributed.get_client()).get(
            timeout=5
        )
    except Exception:  # noqa: BLE001 - not known: check them all
        return set()
    return {name for name, path in (failed or {}).items() if list(path) < list(prefix)}


def _wanted(worker: Any, key: Any) -> bool:
    """Is this task still wanted (not released by the scheduler, as the orphans
    of a parent whose worker died are)?"""
    try:
        ts = worker.state.tasks.get(key)
    except Exception:  # noqa: BLE001 - when unsure, hand back
        return True
    return ts is None or ts.state not in ("cancelled", "released", "forgotten")


def _stop_name(run_id: str) -> str:
    return f"seecer-stop-{run_id}"


def _failed_name(run_id: str) -> str:
    return f"seecer-failed-{run_id}"


def _events_name(run_id: str) -> str:
    return f"seecer-events-{run_id}"


def _job_key(run_id: str) -> str:
    return f"seecer-job-{run_id}"
