"""`seecer verify --cluster`: the search on Dask distributed gives the sequential answer.

- Dynamic splitting (`Limits.hand_back`) merged back by `parallel.merge_tree` has
  exactly the records of the unsplit search, on random trees (no Dask needed).
- On a `LocalCluster` of 2 worker processes: every vacuum plan and three
  supermarket plans (the Shopping Demo, its mutant 1, Shelf Filling mutant 2)
  get the sequential verdict, paths, path ends and counterexample paths, with
  the tree split as finely as it goes; a worker killed during the run changes
  nothing; a search that stops at the first counterexample leaves no task
  behind; an unreachable scheduler is exit 2.
"""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import socket
import sys
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_symex_search import _signature, _tree_runner  # one random-tree oracle

from seecer.cli import main
from seecer.errors import SeecerError
from seecer.symex.search import Decision, Limits, PathEnd, explore, untried
from seecer.verify import cluster
from seecer.verify.parallel import merge_tree
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"

# ---------------------------------------------------------------- splitting, no Dask


def test_untried_lists_the_siblings_deepest_first() -> None:
    taken = [Decision("a", 3, 0), Decision("b", 1, 0), Decision("c", 3, 1)]
    assert untried(taken) == [[0, 0, 2], [1], [2]]
    assert untried(taken, floor=1) == [[0, 0, 2]]


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    every=st.integers(1, 4),
    violated_at=st.none() | st.integers(0, 22),
)
def test_handed_back_subtrees_merge_to_the_sequential_search(
    seed: int, every: int, violated_at: int | None
) -> None:
    """Each task hands its siblings back after `every` runs; each handed-back
    subtree is a task of its own, split again the same way."""
    run = _tree_runner(seed, violated_at)

    def stop(r) -> bool:
        return r.end is PathEnd.VIOLATED

    whole = explore(run, Limits(), stop)
    parts = {}
    todo: list[tuple[int, ...]] = [()]
    while todo:
        prefix = todo.pop()
        counter = iter(range(10**9))
        limits = Limits(hand_back=lambda c=counter: next(c) % every == every - 1)
        ex = explore(run, limits, stop, root=list(prefix))
        assert prefix not in parts  # every subtree is handed out once
        parts[prefix] = ex
        todo.extend(tuple(p) for _, p in ex.tasks)
    merged, roots = merge_tree((), parts, stop)
    assert _signature(merged) == _signature(whole)
    assert merged.complete == whole.complete
    assert roots[0] == () and len(set(roots)) == len(roots)
    if every == 1 and whole.paths > 1 and not whole.count(PathEnd.VIOLATED):
        assert len(parts) > 1  # it did split


def test_a_task_after_the_stop_point_stops() -> None:
    class Var:
        def __init__(self, value) -> None:
            self.value = value

        def get(self, timeout=None):
            return self.value

    assert cluster._StopPoint(Var([0, 1, 0]), (0, 2))() is True
    assert cluster._StopPoint(Var([0, 1, 0]), (0, 0, 3))() is False
    assert cluster._StopPoint(Var(None), (1,))() is False
    assert cluster._StopPoint(Var(cluster._ALL), ())() is True


def test_cluster_addresses() -> None:
    assert cluster.parse_spec("local:3").workers == 3
    assert cluster.parse_spec("tcp://127.0.0.1:8786").address == "tcp://127.0.0.1:8786"
    for bad in ("local:0", "local:x", "127.0.0.1:8786", "tcp://nohost", "http://h:1"):
        with pytest.raises(SeecerError):
            cluster.parse_spec(bad)


# ---------------------------------------------------------------- helpers


def _verifier(plan: Path, env: Path, **opts):
    from seecer.dec.reasoner import load_domain
    from seecer.verify.binding import Binding
    from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan

    binding = env.parent / "binding.toml"
    bpath = str(binding) if binding.exists() else None
    # These tests are about distributing a search tree: the plans' branches that
    # perform stay split (merged, the vacuum plan and the Shopping Demo are one path).
    options = PlanOptions(**{"merge_assignments": False, **opts})
    dom = load_domain(str(env))
    verifier = PlanVerifier(
        load_plan(str(plan)), dom, Binding.load(bpath), options, domain_path=str(env)
    )
    job = cluster.job_for(str(plan), str(env), bpath, [], options, dom.files)
    return verifier, job


def _answer(result) -> tuple:
    """What the cluster must not change (as --jobs): verdict, paths, how each path
    ended, each counterexample's path through the plan, completeness."""
    cxs = [[p.what for p in cx.path] for cx in result.counterexamples]
    ends = [r.end for r in result.exploration.records]
    return result.verdict, result.paths, ends, cxs, result.exploration.complete


@pytest.mark.parametrize("absolute", [False, True])
def test_a_worker_without_the_files_writes_them_and_agrees(tmp_path: Path, absolute: bool) -> None:
    """A worker that cannot see the client's files (another machine) loads the
    copies the job carries, and explores the same paths."""
    plan, env = VAC / "vacuum.lisp", VAC / "vacuum_plan.e"
    verifier, job = _verifier(plan, env)
    sequential = verifier.run()
    gone = tmp_path / "client-dir"  # the client's directory, absent here
    names = {
        "plan": "plans/vacuum.lisp",
        "env": "envs/vacuum_plan.e",
        "loaded": "envs/vacuum.e",  # vacuum_plan.e loads vacuum.e beside it
    }
    if absolute:
        names = {k: str(gone / v) for k, v in names.items()}
    texts = {
        "plan": plan.read_text(),
        "env": env.read_text(),
        "loaded": (VAC / "vacuum.e").read_text(),
    }
    elsewhere = cluster.Job(
        f"{job.key}-elsewhere-{absolute}",
        str(gone),
        (names["plan"],),
        names["env"],
        None,
        (),
        tuple((names[k], texts[k]) for k in names),
        job.options,
    )
    worker_side = cluster._build(elsewhere)
    ex, reasons, _delta = worker_side.run_subtree([], Limits())
    assert [r.end for r in ex.records] == [r.end for r in sequential.exploration.records]
    assert ex.paths == sequential.paths == 4 and not reasons
    written = Path(tempfile.gettempdir(), "seecer-cluster", elsewhere.key)
    for rel in ("plans/vacuum.lisp", "envs/vacuum_plan.e", "envs/vacuum.e"):
        assert (written / str(gone / rel).lstrip(os.sep)).is_file()
    assert not gone.exists()


def test_the_job_key_follows_the_contents(tmp_path: Path) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text((VAC / "vacuum.lisp").read_text())
    env = VAC / "vacuum_plan.e"
    from seecer.dec.reasoner import load_domain
    from seecer.verify.plan import PlanOptions

    files = load_domain(str(env)).files
    one = cluster.job_for(str(plan), str(env), None, [], PlanOptions(), files)
    same = cluster.job_for(str(plan), str(env), None, [], PlanOptions(jobs=4), files)
    plan.write_text(plan.read_text() + "\n; edited\n")
    edited = cluster.job_for(str(plan), str(env), None, [], PlanOptions(), files)
    assert one.key == same.key != edited.key
    assert not any("foundations" in name for name, _ in one.files)


# ---------------------------------------------------------------- on a LocalCluster


@pytest.fixture(scope="module")
def client():
    import logging

    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as local,
        distributed.Client(local) as c,
    ):
        yield c


def _on_cluster(client, plan: Path, env: Path, split_after=0.0, on_result=None, **opts):
    verifier, job = _verifier(plan, env, **opts)
    search = cluster.ClusterSearch(client, job, split_after, on_result=on_result)
    verifier.explorer = search
    return verifier.run(), search.stats


_SEQUENTIAL: dict[tuple, object] = {}


def _sequential(plan: Path, env: Path, **opts):
    """The sequential search's result (computed once per plan and options)."""
    key = (plan, env, tuple(sorted(opts.items())))
    if key not in _SEQUENTIAL:
        verifier, _job = _verifier(plan, env, **opts)
        _SEQUENTIAL[key] = verifier.run()
    return _SEQUENTIAL[key]


def _our_tasks(client) -> list:
    return client.run_on_scheduler(
        lambda dask_scheduler: [k for k in dask_scheduler.tasks if str(k).startswith("seecer-")]
    )


def _idle(client) -> None:
    """No task of ours is left on the scheduler or executing on a worker."""
    for _ in range(50):  # the scheduler forgets released keys asynchronously
        if not _our_tasks(client):
            break
        time.sleep(0.1)
    assert _our_tasks(client) == []
    executing = client.run(lambda dask_worker: dask_worker.state.executing_count)
    assert set(executing.values()) == {0}


VACUUM = sorted(p.name for p in VAC.glob("*.lisp"))
SUPERMARKET = [
    ("shopping_demo.lisp", "shopping.e"),
    ("shopping_demo_mod1.lisp", "shopping.e"),
]


@pytest.mark.parametrize("plan", VACUUM)
@pytest.mark.parametrize("collect_all", [False, True])
def test_vacuum_plans_on_the_cluster(client, plan: str, collect_all: bool) -> None:
    env = VAC / "vacuum_plan.e"
    one = _sequential(VAC / plan, env, all=collect_all)
    result, stats = _on_cluster(client, VAC / plan, env, all=collect_all)
    assert _answer(result) == _answer(one)
    if one.paths > 1:
        assert stats.tasks > 1  # split_after=0: the tree was split
    _idle(client)


@pytest.mark.parametrize("plan,env", SUPERMARKET)
def test_supermarket_plans_on_the_cluster(client, plan: str, env: str) -> None:
    one = _sequential(SUPER / plan, SUPER / env)
    result, stats = _on_cluster(client, SUPER / plan, SUPER / env)
    assert _answer(result) == _answer(one)
    assert result.verdict is (Verdict.SAFE if plan == "shopping_demo.lisp" else Verdict.UNSAFE)
    assert not stats.lost
    # nothing counted twice: each path of the answer comes from one task
    assert result.paths == one.paths
    # a worker builds its verifier once per job, and keeps it for its later tasks
    assert stats.tasks > 2
    assert sum(1 for r in stats.results.values() if r.setup_seconds > 0) <= 2
    _idle(client)


def test_hand_backs_are_submitted_from_inside_the_worker(client) -> None:
    """A task hands its siblings back as tasks it submits itself (worker_client):
    a worker's client wants them, and the parent waits seceded ("long-running");
    every subtree's result comes once, from the task its parent submitted."""
    seen: dict[str, set] = {"wanted_by": set(), "states": set()}

    def look(_event) -> None:
        wanted = client.run_on_scheduler(
            lambda dask_scheduler: [
                c.client_key
                for k, ts in dask_scheduler.tasks.items()
                if str(k).startswith("seecer-") and not str(k).startswith("seecer-job-")
                for c in ts.who_wants
            ]
        )
        seen["wanted_by"].update(str(w).split("-")[1] for w in wanted)
        states = client.run(
            lambda dask_worker: [
                ts.state
                for k, ts in dask_worker.state.tasks.items()
                if str(k).startswith("seecer-")
            ]
        )
        seen["states"].update(st for sts in states.values() for st in sts)

    plan, env = SUPER / "shopping_demo.lisp", SUPER / "shopping.e"
    result, stats = _on_cluster(client, plan, env, on_result=look)
    assert result.verdict is Verdict.SAFE and result.paths == 16
    assert "worker" in seen["wanted_by"]  # Client-worker-...: submitted on a worker
    assert "long-running" in seen["states"]  # a parent seceded while it waits
    for prefix, res in stats.results.items():
        if prefix:
            parent = stats.results[res.parent].exploration
            assert list(prefix) in [p for _, p in parent.tasks]
    assert sum(r.exploration.paths for r in stats.results.values()) == 16
    _idle(client)


def test_a_timeout_on_the_cluster_is_unknown_never_safe(client) -> None:
    plan, env = SUPER / "shopping_demo.lisp", SUPER / "shopping.e"
    result, _stats = _on_cluster(client, plan, env, timeout=0.05)
    assert result.verdict is Verdict.UNKNOWN
    assert any(r.startswith("timeout after 0.05 s") for r in result.reasons), result.reasons
    _idle(client)


def test_a_worker_killed_during_the_run_changes_nothing(client) -> None:
    plan, env = SUPER / "shopping_demo.lisp", SUPER / "shopping.e"
    one = _sequential(plan, env)
    pids = client.run(os.getpid)
    killed: list[tuple[str, list]] = []

    def kill_a_busy_worker(_result) -> None:
        if killed:
            return
        for _ in range(100):
            busy = {w: ks for w, ks in client.processing().items() if ks and w in pids}
            if busy:
                worker, keys = sorted(busy.items())[0]
                os.kill(pids[worker], signal.SIGKILL)
                killed.append((worker, list(keys)))
                return
            time.sleep(0.01)

    result, stats = _on_cluster(client, plan, env, on_result=kill_a_busy_worker)
    assert killed and killed[0][1], "no worker was busy when the test wanted to kill one"
    assert _answer(result) == _answer(one)
    assert result.verdict is Verdict.SAFE and result.paths == 16
    client.wait_for_workers(2, timeout=60)
    _idle(client)


def test_stopping_at_the_first_counterexample_leaves_no_task(client) -> None:
    """Shelf Filling mutant 2 fails on its 6th path (--first); the tasks after it end."""
    plan, env = SUPER / "shelf_filling_mod2.lisp", SUPER / "shelf_filling.e"
    one = _sequential(plan, env, first=True)
    result, stats = _on_cluster(client, plan, env, first=True)
    assert result.verdict is Verdict.UNSAFE and result.paths == one.paths == 6
    assert not result.exploration.complete  # stopped early, as the sequential search
    assert _answer(result) == _answer(one)
    _idle(client)


# ---------------------------------------------------------------- the command line


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("first", [[], ["--first"]])
def test_cli_on_a_running_scheduler(client, capsys, first: list[str]) -> None:
    """The default search (two counterexamples here) and --first, as sequentially."""
    args = [str(VAC / "vacuum_mutant_inverted.lisp"), "--env", str(VAC / "vacuum_plan.e")]
    args.append("--no-merge-assignments")  # a tree of 4 paths, not one merged path
    assert main(["verify", *args, "--json", *first]) == 1
    sequential = json.loads(capsys.readouterr().out)
    address = client.scheduler.address
    assert address.startswith("tcp://127.0.0.1:")
    assert main(["verify", *args, "--json", *first, "--cluster", address]) == 1
    on_cluster = json.loads(capsys.readouterr().out)
    assert on_cluster["properties"] == sequential["properties"]
    paths = [cx["path"] for cx in sequential["counterexamples"]]
    assert [cx["path"] for cx in on_cluster["counterexamples"]] == paths
    assert len(paths) == (1 if first else 2)
    assert on_cluster["verdict"] == "unsafe"
    assert on_cluster["paths"] == sequential["paths"] == (1 if first else 4)
    assert on_cluster["counterexample"]["path"] == sequential["counterexample"]["path"]
    _idle(client)


def test_cli_on_a_local_cluster(capsys) -> None:
    args = [str(VAC / "vacuum.lisp"), "--env", str(VAC / "vacuum_plan.e"), "--json"]
    args.append("--no-merge-assignments")  # the paper's 4 paths
    assert main(["verify", *args, "--cluster", "local:1"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["verdict"] == "safe" and data["paths"] == 4
    has_dashboard = importlib.util.find_spec("bokeh") is not None
    assert ("note: Dask dashboard at http://" in captured.err) == has_dashboard


def test_unreachable_scheduler_is_bad_input(capsys) -> None:
    address = f"tcp://127.0.0.1:{_free_port()}"
    args = [str(VAC / "vacuum.lisp"), "--env", str(VAC / "vacuum_plan.e")]
    code = main(["verify", *args, "--cluster", address, "--connect-timeout", "1"])
    err = capsys.readouterr().err
    assert code == 2
    assert f"--cluster {address}: no Dask scheduler answered within 1 s" in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "extra,message",
    [
        (["--cluster", "local:0"], "write local:N"),
        (["--cluster", "scheduler:8786"], "tcp://HOST:PORT"),
        (["--cluster", "local:2", "--jobs", "2"], "exclude each other"),
    ],
)
def test_bad_cluster_options(capsys, extra: list[str], message: str) -> None:
    args = [str(VAC / "vacuum.lisp"), "--env", str(VAC / "vacuum_plan.e")]
    assert main(["verify", *args, *extra]) == 2
    assert message in capsys.readouterr().err


# ---------------------------------------------------------------- the benchmark's simulation


def _simulate():
    spec = importlib.util.spec_from_file_location(
        "bench_cluster", ROOT / "benchmarks" / "cluster.py"
    )
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules.setdefault("bench_cluster", module)  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module.simulate, module.SimTask


def test_the_scheduler_simulation_on_trees_worked_by_hand() -> None:
    simulate, SimTask = _simulate()
    chain = {(): SimTask(None, 1.0), (1,): SimTask((), 1.0), (1, 1): SimTask((1,), 1.0)}
    # a chain gains nothing from workers: 3 x (overhead + work) + one set-up
    for workers in (1, 2, 16):
        assert simulate(chain, workers, 0.5, 0.1) == pytest.approx(3.8)
    fan = {(): SimTask(None, 1.0)} | {(i,): SimTask((), 1.0) for i in range(1, 5)}
    assert simulate(fan, 1, 0.0, 0.0) == pytest.approx(5.0)
    assert simulate(fan, 2, 0.0, 0.0) == pytest.approx(3.0)
    assert simulate(fan, 16, 0.0, 0.0) == pytest.approx(2.0)
    # each worker pays its set-up once: 2 workers, 2 set-ups on the fan's children
    assert simulate(fan, 2, 0.5, 0.0) == pytest.approx(1.5 + 0.5 + 2.0)
