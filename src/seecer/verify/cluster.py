"""A plan's path search on a Dask distributed cluster (`seecer verify --cluster`).

Tasks are subtrees of the search tree, named by the prefix of choices that roots
them (the representation `--jobs` uses, `seecer.symex.search`). The search
starts as one task, the whole tree. A task that has run longer than
`split_after` seconds stops at its next backtrack and returns, with the paths it
explored, its untried siblings (`Limits.hand_back`); each becomes a new task,
so an unbalanced tree spreads over the workers while it is searched. Dask's
scheduler places the tasks, steals work between workers and reruns the tasks of
a worker that died; no scheduling is done here.

The client drives it: it submits the root, and for every result the subtrees
handed back, each under a key made from its prefix, so a prefix is one task
however often Dask runs it, and a result is counted once. The results, keyed by
prefix, are merged in depth-first order by `parallel.merge_tree`, the merge
`--jobs` uses: verdict, paths, the path of the first counterexample and where
a search that stops early stops are those of the sequential search.

Workers never receive a grounded session. A task carries a `Job` (the plan, the
environment with every file it loads, the binding, the options), sent to the
cluster once; a worker builds a `PlanVerifier` for it once per content hash,
grounding its own `Session`, and keeps it for every later task of that job.
Where the worker sees the same files at the client's paths (one machine, a
shared file system) it loads them there; otherwise it writes them under its
temporary directory first (reports then name those copies).

Once a path stops the search (a counterexample, an inconsistency), the tasks
that lie after it in depth-first order are not needed: the client publishes
that path in a Dask `Variable`, which running tasks poll, and the tasks after
it end at their next path; the tasks before it still run. The search returns
only when no task of it is left on the cluster.
"""

from __future__ import annotations

import hashlib
import heapq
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
from seecer.symex.search import Exploration, Limits, PathRecord
from seecer.verify import parallel

DEFAULT_SPLIT_AFTER = 1.0  # seconds a task runs before it hands its siblings back
DEFAULT_CONNECT_TIMEOUT = 10.0
_POLL_EVERY = 0.2  # seconds between a task's looks at the stop point
_IN_FLIGHT_PER_WORKER = 2  # tasks at the scheduler per worker; the others wait in order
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
    # first: tasks are merged as the first-counterexample search (see `verify`)
    options = replace(
        options, jobs=1, split_at=None, started=None, first=options.first or not options.all
    )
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
    seconds: float  # wall time of the task, set-up included
    setup_seconds: float  # building the verifier (0 when the worker had it)

    @property
    def exploration(self) -> Exploration:
        return self.part[0]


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


def run_task(
    job: Job,
    prefix: tuple[int, ...],
    deadline: float | None,
    split_after: float | None,
    stop_point: str,
) -> TaskResult:
    """A Dask task: explore the subtree at `prefix` with this worker's verifier."""
    distributed = _distributed()
    worker = distributed.get_worker()
    variable = distributed.Variable(stop_point, client=distributed.get_client())
    started = _time.time()
    verifier, setup = _acquire(job)
    try:
        t0 = _time.perf_counter()

        def hand_back() -> bool:
            return split_after is not None and _time.perf_counter() - t0 > split_after

        left = None if deadline is None else max(0.0, deadline - _time.time())
        limits = Limits(
            job.options.max_paths, left, _StopPoint(variable, prefix), hand_back=hand_back
        )
        part = parallel.run_in_big_stack(verifier.run_subtree, list(prefix), limits)
    finally:
        _release(job, verifier)
    return TaskResult(prefix, part, worker.address, started, _time.time() - started, setup)


# ---------------------------------------------------------------- the client


@dataclass
class ClusterStats:
    """What a cluster search did: every task's result (by prefix) and its parent."""

    results: dict[tuple[int, ...], TaskResult] = field(default_factory=dict)
    parents: dict[tuple[int, ...], tuple[int, ...] | None] = field(default_factory=dict)
    lost: dict[tuple[int, ...], str] = field(default_factory=dict)
    workers: int = 0
    seconds: float = 0.0

    @property
    def tasks(self) -> int:
        return len(self.parents)

    def task_seconds(self) -> float:
        return sum(r.seconds for r in self.results.values())

    def grounding_seconds(self) -> float:
        """Building verifiers plus grounding new timepoints, on the workers."""
        return sum(r.setup_seconds + r.part[2][1] for r in self.results.values())


Progress = Callable[[int, int, int], None]  # (paths done, tasks running, workers)


class ClusterSearch:
    """A `PlanVerifier.explorer` that runs the search on a Dask cluster."""

    def __init__(
        self,
        client: Any,
        job: Job,
        split_after: float | None = DEFAULT_SPLIT_AFTER,
        progress: Progress | None = None,
        on_result: Callable[[TaskResult], None] | None = None,
    ) -> None:
        self.client = client
        self.job = job
        self.split_after = split_after
        self.progress = progress
        self.on_result = on_result  # told of every task's result (tests, benchmarks)
        self.stats = ClusterStats()

    def __call__(
        self, verifier: Any, limits: Limits, stop: Callable[[PathRecord], bool]
    ) -> Exploration:
        distributed = _distributed()
        start = _time.perf_counter()
        run_id = uuid.uuid4().hex[:12]
        point_var = distributed.Variable(f"seecer-stop-{run_id}", client=self.client)
        point_var.set(None)
        # The job as a task's result, not scattered data: if the worker holding
        # it dies, the scheduler computes it again (from the spec it keeps).
        job = self.client.submit(_the_job, self.job, key=f"seecer-job-{run_id}", pure=False)
        deadline = None if limits.timeout is None else _time.time() + limits.timeout
        self.stats = ClusterStats()
        try:
            self._drive(run_id, job, point_var, deadline, stop)
        except BaseException:
            point_var.set(_ALL)  # interrupted: the running tasks end at their next path
            raise
        finally:
            job.release()
            self.stats.workers = _workers(self.client)
            self.stats.seconds = _time.perf_counter() - start
        try:
            point_var.delete()
        except Exception:  # noqa: BLE001 - the scheduler forgets it with the client
            pass
        stats = self.stats
        parts = {p: r.exploration for p, r in stats.results.items()}
        merged = parallel.merge_tree((), parts, stop)
        if merged is None:
            lost = Exploration(
                complete=False, stop_reason="the cluster lost the search's root task"
            )
            return verifier.adopt(lost, [], limits)
        exploration, roots = merged
        if not exploration.complete and exploration.stop_reason == "a task was not run":
            exploration.stop_reason = "a task was lost on the cluster: " + "; ".join(
                sorted(set(stats.lost.values()))
            )
        elif not exploration.complete and exploration.stop_reason.startswith("timeout after"):
            exploration.stop_reason = f"timeout after {limits.timeout:g} s"  # not a task's rest
        return verifier.adopt(exploration, [stats.results[r].part for r in roots], limits)

    def _drive(
        self,
        run_id: str,
        job: Any,
        point_var: Any,
        deadline: float | None,
        stop: Callable[[PathRecord], bool],
    ) -> None:
        """Submit the root, then the subtrees each result hands back, until no task
        is left; a task's own error is raised once every task has ended.

        Subtrees handed back wait here and go to the scheduler first in depth-first
        order, a few per worker at a time: the cluster works near the front of the
        sequential search, so a search that stops early stops about where the
        sequential one does (submitting all at once runs them breadth-first, far
        past a counterexample). Dask still places every task."""
        distributed = _distributed()
        client, stats = self.client, self.stats
        lost_kinds = _lost_errors(distributed)
        pending = distributed.as_completed()
        keys: dict[str, tuple[int, ...]] = {}
        waiting: list[tuple[list[int], tuple[int, ...], tuple[int, ...]]] = []  # a heap
        point: list[int] | None = None  # the first path that stops the search
        failure: BaseException | None = None
        paths = 0
        last_report = 0.0
        window = _IN_FLIGHT_PER_WORKER * max(1, _workers(client))

        def submit(prefix: tuple[int, ...], parent: tuple[int, ...] | None) -> None:
            key = f"seecer-{run_id}-" + (".".join(map(str, prefix)) or "root")
            keys[key] = prefix
            stats.parents[prefix] = parent
            args = (job, prefix, deadline, self.split_after, point_var.name)
            pending.add(client.submit(run_task, *args, key=key, pure=False))

        def fill() -> None:
            while waiting and pending.count() < window and failure is None:
                order, prefix, parent = heapq.heappop(waiting)
                if point is None or order < point:  # after the stop point: never needed
                    submit(prefix, parent)

        submit((), None)
        if self.progress is not None:
            self.progress(0, 1, _workers(client))
        for fut in pending:
            prefix = keys[fut.key]
            try:
                res: TaskResult = fut.result()
            except lost_kinds as exc:  # the cluster lost it: Unknown, never Safe
                stats.lost[prefix] = f"{type(exc).__name__}: {exc}"
                fill()
                continue
            except Exception as exc:  # noqa: BLE001 - raised as --jobs does, once all end
                if failure is None:
                    failure = exc
                    point_var.set(_ALL)
                continue
            finally:
                fut.release()
            if failure is not None:
                continue
            stats.results[prefix] = res
            if self.on_result is not None:
                self.on_result(res)
            ex = res.exploration
            paths += ex.paths
            if ex.records and stop(ex.records[-1]):
                path = [d.chosen for d in ex.records[-1].decisions]
                if point is None or path < point:
                    point = path
                    point_var.set(point)
            for _, sub in ex.tasks:
                heapq.heappush(waiting, (list(sub), tuple(sub), prefix))
            now = _time.perf_counter()
            if now - last_report > 0.25:
                last_report = now
                workers = _workers(client)
                window = _IN_FLIGHT_PER_WORKER * max(1, workers)
                if self.progress is not None:
                    self.progress(paths, _running(client, keys), workers)
            fill()
        if failure is not None:
            raise failure


def _the_job(job: Job) -> Job:
    return job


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


def _running(client: Any, keys: dict[str, tuple[int, ...]]) -> int:
    try:
        return sum(1 for ks in client.processing().values() for k in ks if k in keys)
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
