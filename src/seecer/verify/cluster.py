"""A plan's path search on a Dask distributed cluster (`seecer verify --cluster`).

Tasks are subtrees of the search tree, named by the prefix of choices that roots
them (the representation `--jobs` uses, `seecer.symex.search`). The search
starts as one task, the whole tree. A task that has run longer than
`split_after` seconds stops at its next backtrack (`Limits.hand_back`) and hands
its untried siblings back to the scheduler from inside the worker: it submits
each as a new task through `distributed.worker_client()` (which secedes the
task from the worker's thread pool while it waits for them, and rejoins after)
and returns its own result with theirs, keyed by prefix. So an unbalanced tree
spreads over the workers while it is searched. Dask's scheduler places the
tasks, steals work between workers and reruns the tasks of a worker that died;
no scheduling is done here.

The results, keyed by prefix (each prefix once: nothing is counted twice), are
merged in depth-first order as `--jobs` merges them: by `parallel.merge_tree`
with `--first` or `--all`, and by `PlanVerifier.merge_open` for the default
search, which drops a property once it has a counterexample and goes on until
every property that can fail has one. Each task checks a superset of the
properties the sequential search has open where it begins (those its parent had
left, less those known to fail on a path before it), as `merge_open` needs.
Where a task stopped a path at a violation of properties the sequential search
had dropped by then (found first by a task running at the same time), the
sequential search would have followed that path further: that task's subtree
is searched again on the cluster with the properties now known to be open
there, before the merge. Verdict, paths, the counterexamples' paths and where a
search that stops early stops are those of the sequential search.

Workers never receive a grounded session. A task carries a `Job` (the plan, the
environment with every file it loads, the binding, the options), sent to the
cluster once; a worker builds a `PlanVerifier` for it once per content hash,
grounding its own `Session`, and keeps it for every later task of that job.
Where the worker sees the same files at the client's paths (one machine, a
shared file system) it loads them there; otherwise it writes them under its
temporary directory first (reports then name those copies).

Tasks tell the client, through a Dask `Queue`, when they end (paths, where they
stopped the search, the properties they found failing). Once a path stops the
search (a counterexample with `--first`, every property failing, an
inconsistency), the tasks after it in depth-first order are not needed: the
client publishes that path in a Dask `Variable`, which running tasks poll, and
they end at their next path. The search returns only when no task of it is
left on the cluster.
"""

from __future__ import annotations

import hashlib
import io
import logging
import os
import sys
import tempfile
import threading
import time as _time
import uuid
from collections import OrderedDict
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from seecer.dec.loader import FOUNDATIONS_DIR
from seecer.errors import SeecerError
from seecer.symex.search import Exploration, Limits, PathEnd, PathRecord
from seecer.verify import parallel

DEFAULT_SPLIT_AFTER = 1.0  # seconds a task runs before it hands its siblings back
DEFAULT_CONNECT_TIMEOUT = 10.0
_POLL_EVERY = 0.2  # seconds between a task's looks at the stop point

_MAX_RERUNS = 64  # subtrees searched again (see _first_mismatch); then the client finishes
_ALL = "all"  # the stop point that ends every task (an error, an interruption)


# ---------------------------------------------------------------- the address


@dataclass(frozen=True)
class ClusterSpec:
    """Where to run: a scheduler's address, or a local cluster of `workers` processes."""

    address: str | None = None
    workers: int | None = None

    def __str__(self) -> str:
        return self.address if self.address is not None else f"local:{self.workers}"


def parse_spec(text: str) -> ClusterSpec:
    """`tcp://HOST:PORT` (also `tls://`) or `local:N`; anything else is bad input."""
    if text.startswith("local:"):
        n = text[len("local:") :]
        if not n.isdigit() or int(n) < 1:
            raise SeecerError(f"--cluster {text}: write local:N with N >= 1 worker processes")
        return ClusterSpec(workers=int(n))
    scheme, sep, rest = text.partition("://")
    host, colon, port = rest.rpartition(":")
    if scheme in ("tcp", "tls") and sep and colon and host and port.isdigit():
        return ClusterSpec(address=text)
    raise SeecerError(
        f"--cluster {text}: give a Dask scheduler as tcp://HOST:PORT, or local:N "
        "for N local worker processes"
    )


def _distributed():
    try:
        import distributed
    except ImportError:
        raise SeecerError(
            "--cluster needs Dask distributed: pip install 'seecer[cluster]'"
        ) from None
    return distributed


@contextmanager
def connect(spec: ClusterSpec, timeout: float = DEFAULT_CONNECT_TIMEOUT) -> Iterator[Any]:
    """A Dask `Client` for `spec`: a new `LocalCluster` (one thread per worker
    process, closed afterwards), or the scheduler at the address. An address
    that does not answer within `timeout` seconds is bad input."""
    distributed = _distributed()
    cluster = None
    try:
        if spec.workers is not None:
            cluster = distributed.LocalCluster(
                n_workers=spec.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                silence_logs=logging.ERROR,
            )
            client = distributed.Client(cluster, timeout=timeout)
        else:
            try:
                client = distributed.Client(spec.address, timeout=timeout)
            except (OSError, TimeoutError) as exc:
                raise SeecerError(
                    f"--cluster {spec.address}: no Dask scheduler answered within "
                    f"{timeout:g} s ({exc})"
                ) from None
        try:
            yield client
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()


def dashboard(client: Any) -> str | None:
    """The Dask dashboard's address, when the scheduler runs one (without bokeh
    its page only says to install bokeh: then there is none)."""
    try:
        if "dashboard" not in client.scheduler_info().get("services", {}):
            return None
        if not client.run_on_scheduler(_has_bokeh):
            return None
        return str(client.dashboard_link)
    except Exception:  # noqa: BLE001 - a missing dashboard is no error
        return None


def _has_bokeh() -> bool:
    import importlib.util

    return importlib.util.find_spec("bokeh") is not None


# ---------------------------------------------------------------- the job


@dataclass(frozen=True)
class Job:
    """What a worker needs to verify the plan: file names as the client shows them
    (relative to `cwd` unless absolute), their texts, and the options."""

    key: str  # content hash of everything below
    cwd: str
    plan: tuple[str, ...]  # the plan files (or a system .asd), read in order
    env: str
    binding: str | None
    include: tuple[str, ...]
    files: tuple[tuple[str, str], ...]  # (name, text) of the plan, binding, environment
    options: Any  # PlanOptions
    # How the plan is read: the --entry given, the reader's features, --strict.
    reading: tuple[str, tuple[str, ...] | None, bool] = ("main", None, False)


def job_for(
    plan: str | Sequence[str],
    env: str,
    binding: str | None,
    include: Sequence[str],
    options: Any,
    env_files: Sequence[str],
    reading: tuple[str, tuple[str, ...] | None, bool] = ("main", None, False),
) -> Job:
    """The job of a verification: `env_files` are the files the environment
    loaded (`Domain.files`); seecer's own foundations are not sent (every worker
    has them). `reading` is how the plan is read (`--entry`, features, `--strict`).
    A system `.asd` is sent alone: its components are read where the worker runs,
    so workers on other machines need them at the same paths."""
    plans = (plan,) if isinstance(plan, str) else tuple(plan)
    names = [*plans, *([binding] if binding else []), *env_files]
    builtin = os.path.realpath(FOUNDATIONS_DIR)
    files: list[tuple[str, str]] = []
    for name in dict.fromkeys(names):
        if os.path.realpath(name).startswith(builtin + os.sep):
            continue
        files.append((name, Path(name).read_text(encoding="utf-8")))
    # jobs: one process per worker; started: the client's clock, not a worker's (the
    # run's one deadline is kept by the client, see `verify`)
    options = replace(options, jobs=1, split_at=None, started=None)
    digest = hashlib.sha256()
    for part in (os.getcwd(), *plans, env, binding or "", *include, repr(options), repr(reading)):
        digest.update(part.encode() + b"\0")
    for name, text in files:
        digest.update(name.encode() + b"\0" + text.encode() + b"\0")
    return Job(
        digest.hexdigest(),
        os.getcwd(),
        plans,
        env,
        binding,
        tuple(include),
        tuple(files),
        options,
        reading,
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


def _lost_errors(distributed: Any) -> tuple[type[BaseException], ...]:
    """The exceptions by which a future says the cluster lost its task."""
    import asyncio

    from distributed import client as dclient
    from distributed.comm import CommClosedError

    kinds: list[type[BaseException]] = [
        distributed.KilledWorker,
        asyncio.CancelledError,
        CommClosedError,
        TimeoutError,
    ]
    for name in ("FutureCancelledError", "CancelledError"):
        kind = getattr(dclient, name, None)
        if isinstance(kind, type) and issubclass(kind, BaseException):
            kinds.append(kind)
    return tuple(kinds)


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


# ---------------------------------------------------------------- the front end


def verify(
    verifier: Any,
    spec: ClusterSpec,
    job: Job,
    connect_timeout: float = DEFAULT_CONNECT_TIMEOUT,
    split_after: float | None = DEFAULT_SPLIT_AFTER,
) -> Any:
    """`seecer verify --cluster`: run the verifier's search on the cluster, with
    the dashboard's address and a progress line on a terminal."""
    with connect(spec, connect_timeout) as client:
        link = dashboard(client)
        if link:
            print(f"note: Dask dashboard at {link}", file=sys.stderr)
        search = ClusterSearch(client, job, split_after)
        verifier.explorer = search
        if not sys.stderr.isatty():
            return verifier.run()
        from rich.console import Console
        from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

        with Progress(
            SpinnerColumn(),
            TextColumn("[bold]verifying[/bold] {task.fields[paths]} paths"),
            TextColumn("{task.fields[running]} tasks running"),
            TextColumn("{task.fields[workers]} workers"),
            TimeElapsedColumn(),
            console=Console(stderr=True),
            transient=True,
        ) as bar:
            line = bar.add_task("verify", total=None, paths=0, running=0, workers=0)

            def update(paths: int, running: int, workers: int) -> None:
                bar.update(line, paths=paths, running=running, workers=workers)

            search.progress = update
            return verifier.run()
