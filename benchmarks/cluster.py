"""The path search on Dask distributed (`seecer verify --cluster`), measured.

    python benchmarks/cluster.py [--only NAME]... [--timeout S] [--split-after S] [--json]

For each instance (Shelf Filling with 3 to 6 objects: with branches that perform
merged, the Shopping Demo is one path at every size, so Shelf Filling 6 is the
sweep's largest instance over 60 s; `--only shopping_demo_5` still runs the
5-article one; see examples/supermarket/scaling/): wall time of the sequential search, of
`--cluster local:1` and of `--cluster local:2`, side by side, each in this run,
all with the default search (every property until it has a counterexample);
the tasks the cluster search created, the share of the workers' time spent
grounding (building a verifier once per worker, and grounding new timepoints),
and the verdicts and paths (which must agree). A second table says where the
cluster's time goes: starting the workers, the tasks' own time, grounding,
workers idle, the overhead per task (on one worker), the subtrees searched
again (`reruns`) and the merge on the client.

Then a small simulation of the scheduler estimates what more machines would
give: the task tree measured on `local:1` (each task's duration, which task
handed it back), replayed on M workers with first-in first-out dispatch, each
worker paying the measured set-up on its first task and each task the measured
round-trip overhead. The simulation is checked against the measured `local:2`
run on this machine. Cluster start-up (spawning the worker processes) is shown
apart and not in the wall times.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCALING = ROOT / "examples" / "supermarket" / "scaling"
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_name  # noqa: E402
from seecer.dec.reasoner import load_domain  # noqa: E402
from seecer.verify import cluster  # noqa: E402
from seecer.verify.binding import Binding  # noqa: E402
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan  # noqa: E402

INSTANCES = {
    "shelf_filling_3": ("shelf_filling_3.lisp", "shelf_filling_3.e"),
    "shelf_filling_4": ("shelf_filling_4.lisp", "shelf_filling_4.e"),
    "shelf_filling_5": ("shelf_filling_5.lisp", "shelf_filling_5.e"),
    "shelf_filling_6": ("shelf_filling_6.lisp", "shelf_filling_6.e"),
    "shopping_demo_5": ("shopping_demo_5.lisp", "shopping_5.e"),
}
DEFAULT = ["shelf_filling_3", "shelf_filling_4", "shelf_filling_5", "shelf_filling_6"]
MACHINES = (1, 2, 4, 8, 16)


@dataclass(frozen=True)
class SimTask:
    parent: tuple[int, ...] | None
    work: float  # seconds, set-up excluded


def simulate(
    tasks: dict[tuple[int, ...], SimTask], workers: int, setup: float, overhead: float
) -> float:
    """The makespan of the task tree on `workers` workers: a task is ready
    `overhead` seconds after its parent ends (the root at 0), ready tasks go
    first-in first-out to a worker that has its verifier and is idle, else to the
    worker free first, and a worker's first task takes `setup` seconds more."""
    children: dict[tuple[int, ...] | None, list[tuple[int, ...]]] = {}
    for prefix, task in tasks.items():
        children.setdefault(task.parent, []).append(prefix)
    free = [0.0] * workers
    started = [False] * workers
    ready: deque[tuple[float, tuple[int, ...]]] = deque(
        (overhead, p) for p in children.get(None, [])
    )
    end = 0.0
    while ready:
        at, prefix = min(ready, key=lambda x: x[0])
        ready.remove((at, prefix))
        warm = [i for i in range(workers) if started[i] and free[i] <= at]
        w = warm[0] if warm else min(range(workers), key=lambda i: free[i])
        start = max(at, free[w])
        finish = start + tasks[prefix].work + (0.0 if started[w] else setup)
        started[w] = True
        free[w] = finish
        end = max(end, finish)
        ready.extend((finish + overhead, c) for c in children.get(prefix, []))
    return end


def _verifier(name: str, timeout: float | None) -> tuple[PlanVerifier, cluster.Job]:
    plan_file, env_file = INSTANCES[name]
    plan, env = SCALING / plan_file, SCALING / env_file
    binding = SCALING / "binding.toml"
    options = PlanOptions(timeout=timeout)
    dom = load_domain(str(env))
    verifier = PlanVerifier(
        load_plan(str(plan)), dom, Binding.load(str(binding)), options, domain_path=str(env)
    )
    job = cluster.job_for(str(plan), str(env), str(binding), [], options, dom.files)
    return verifier, job


def _sequential(name: str, timeout: float | None) -> dict:
    verifier, _ = _verifier(name, timeout)
    start = time.perf_counter()
    result = verifier.run()
    return {
        "verdict": result.verdict.label,
        "paths": result.paths,
        "wall_s": round(time.perf_counter() - start, 3),
    }


def _on_cluster(name: str, workers: int, timeout: float | None, split_after: float) -> dict:
    import distributed

    t0 = time.perf_counter()
    with (
        distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as local,
        distributed.Client(local) as client,
    ):
        startup = time.perf_counter() - t0
        verifier, job = _verifier(name, timeout)
        search = cluster.ClusterSearch(client, job, split_after)
        verifier.explorer = search
        start = time.perf_counter()
        result = verifier.run()
        wall = time.perf_counter() - start
    stats = search.stats
    setups = [r.setup_seconds for r in stats.results.values() if r.setup_seconds > 0]
    busy = stats.task_seconds()
    # on one worker the tasks run one after the other: the rest of the search's
    # time is the cost of having tasks (submitting, scheduling, results, waiting)
    overhead = max(0.0, (stats.seconds - busy) / max(1, stats.tasks)) if workers == 1 else None
    ground = stats.grounding_seconds()
    return {
        "verdict": result.verdict.label,
        "paths": result.paths,
        "wall_s": round(wall, 3),
        "startup_s": round(startup, 3),
        "tasks": stats.tasks,
        "lost": len(stats.lost),
        "task_s": round(busy, 3),
        "grounding_s": round(ground, 3),
        "grounding_share": round(ground / busy, 3) if busy else 0.0,
        "grounding_per_task_s": round(ground / max(1, stats.tasks), 4),
        "setup_s": round(sum(setups) / len(setups), 3) if setups else 0.0,
        "overhead_s": None if overhead is None else round(overhead, 4),
        "idle_s": round(max(0.0, stats.seconds * workers - busy), 3),
        "reruns": stats.reruns,
        "merge_s": round(stats.merge_seconds, 3),
        "tree": {
            prefix: SimTask(stats.parents[prefix], r.seconds - r.setup_seconds)
            for prefix, r in stats.results.items()
        },
    }


def measure(name: str, timeout: float | None, split_after: float) -> dict:
    row: dict = {"instance": name, "sequential": _sequential(name, timeout)}
    for workers in (1, 2):
        row[f"local_{workers}"] = _on_cluster(name, workers, timeout, split_after)
    one = row["local_1"]
    tree = one.pop("tree")
    row["local_2"].pop("tree")
    row["simulated_s"] = {
        str(m): round(simulate(tree, m, one["setup_s"], one["overhead_s"] or 0.0), 3)
        for m in MACHINES
    }
    return row


def _where(rows: list[dict]) -> str:
    """Where the cluster's time goes, per run."""
    head = (
        "| instance | run | wall s | worker start s | task time s | grounding s (share) "
        "| set-up per worker s | idle worker s | overhead per task s | reruns | merge s |"
    )
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        for k in ("local_1", "local_2"):
            c = r[k]
            lines.append(
                f"| {r['instance']} | {k.replace('_', ':')} | {c['wall_s']} | {c['startup_s']} "
                f"| {c['task_s']} | {c['grounding_s']} ({c['grounding_share']:.0%}) "
                f"| {c['setup_s']} | {c['idle_s']} | {c['overhead_s']} | {c['reruns']} "
                f"| {c['merge_s']} |"
            )
    return "\n".join(lines)


def _table(rows: list[dict]) -> str:
    head = (
        "| instance | verdict | paths | sequential s | local:1 s | local:2 s | tasks (1/2) "
        "| grounding share (1/2) | set-up per worker s | overhead per task s "
        + "".join(f"| sim {m} s " for m in MACHINES)
        + "|"
    )
    lines = [head, "|" + "---|" * (10 + len(MACHINES))]
    for r in rows:
        s, one, two = r["sequential"], r["local_1"], r["local_2"]
        agree = s["verdict"] == one["verdict"] == two["verdict"] and (
            s["paths"] == one["paths"] == two["paths"]
        )
        lines.append(
            f"| {r['instance']} | {s['verdict']}{'' if agree else ' (DISAGREE)'} | {s['paths']} "
            f"| {s['wall_s']} | {one['wall_s']} | {two['wall_s']} "
            f"| {one['tasks']}/{two['tasks']} "
            f"| {one['grounding_share']:.0%}/{two['grounding_share']:.0%} "
            f"| {one['setup_s']} | {one['overhead_s']} "
            + "".join(f"| {r['simulated_s'][str(m)]} " for m in MACHINES)
            + "|"
        )
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", action="append", choices=sorted(INSTANCES), default=None)
    ap.add_argument("--timeout", type=float, default=None, help="seconds per run")
    ap.add_argument(
        "--split-after",
        type=float,
        default=cluster.DEFAULT_SPLIT_AFTER,
        help="seconds a task runs before handing its siblings back",
    )
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    for name in args.only or DEFAULT:
        print(f"measuring {name} ...", file=sys.stderr, flush=True)
        rows.append(measure(name, args.timeout, args.split_after))
        print(json.dumps(rows[-1]), file=sys.stderr, flush=True)  # each row when done
    load = os.getloadavg()
    machine = f"{cpu_name()}, {os.cpu_count()} cores, load average {load[0]:.1f} at the end"
    if args.json:
        print(json.dumps({"machine": machine, "rows": rows}, indent=2))
    else:
        print(f"machine: {machine}; split after {args.split_after:g} s")
        print(_table(rows))
        print()
        print(_where(rows))
    bad = [
        r["instance"]
        for r in rows
        if len({r[k]["verdict"] for k in ("sequential", "local_1", "local_2")}) != 1
    ]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
