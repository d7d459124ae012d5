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

import sys
from typing import Any

from seecer.verify.cluster_base import (
    _ALL,
    DEFAULT_CONNECT_TIMEOUT,
    DEFAULT_SPLIT_AFTER,
    ClusterSpec,
    Job,
    connect,
    dashboard,
    job_for,
    parse_spec,
)
from seecer.verify.cluster_client import ClusterSearch, ClusterStats, TaskEvent
from seecer.verify.cluster_worker import _build, _StopPoint, run_task, task_key

__all__ = [
    "DEFAULT_SPLIT_AFTER",
    "_ALL",
    "ClusterSearch",
    "ClusterSpec",
    "ClusterStats",
    "Job",
    "TaskEvent",
    "_StopPoint",
    "_build",
    "connect",
    "dashboard",
    "job_for",
    "parse_spec",
    "run_task",
    "task_key",
    "verify",
]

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
