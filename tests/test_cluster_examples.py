"""Every plan in `examples/` on a `LocalCluster` of 2 worker processes gives the
sequential answer: verdict, paths, how each path ended, the path of every
counterexample (the first one included), completeness.

The default search is compared (it goes on until every property that can fail
has a counterexample), with the tree split finely: a task hands its siblings
back after its first path on the small plans, after 0.5 s on the larger ones.
The instances that take over a minute sequentially on this machine are skipped,
by name (see `SLOW`); `benchmarks/cluster.py` runs them.
"""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from test_cluster import _answer, _idle, _verifier

from seecer.verify import cluster
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"

# The environment each plan runs in (the binding.toml beside it is used, as the
# command line does), as in the README and the other tests.
ENVS = {
    "vacuum/vacuum.lisp": "vacuum/vacuum_plan.e",
    "vacuum/vacuum_mutant_blind.lisp": "vacuum/vacuum_plan.e",
    "vacuum/vacuum_mutant_inverted.lisp": "vacuum/vacuum_plan.e",
    "vacuum/vacuum_mutant_no_second_clean.lisp": "vacuum/vacuum_plan.e",
    "supermarket/shopping_demo.lisp": "supermarket/shopping.e",
    "supermarket/shopping_demo_mod1.lisp": "supermarket/shopping.e",
    "supermarket/shopping_demo_mod2.lisp": "supermarket/shopping.e",
    "supermarket/shelf_filling.lisp": "supermarket/shelf_filling.e",
    "supermarket/shelf_filling_mod1.lisp": "supermarket/shelf_filling.e",
    "supermarket/shelf_filling_mod2.lisp": "supermarket/shelf_filling.e",
    **{
        f"supermarket/scaling/shopping_demo_{n}.lisp": f"supermarket/scaling/shopping_{n}.e"
        for n in range(2, 7)
    },
    **{
        f"supermarket/scaling/shelf_filling_{n}.lisp": f"supermarket/scaling/shelf_filling_{n}.e"
        for n in range(3, 6)
    },
}
# Sequential seconds on this machine (2 shared cores), from the README's sweep and
# benchmarks/cluster.py: over a minute each, so left to the benchmark.
SLOW = {
    "supermarket/scaling/shopping_demo_5.lisp": "144 s sequentially",
    "supermarket/scaling/shopping_demo_6.lisp": "over 300 s sequentially",
    "supermarket/scaling/shelf_filling_4.lisp": "257 s sequentially",
    "supermarket/scaling/shelf_filling_5.lisp": "over 60 s sequentially",
}
BIG = {"supermarket/scaling/shopping_demo_4.lisp", "supermarket/shelf_filling.lisp"}


def test_every_example_plan_is_listed() -> None:
    found = {str(p.relative_to(EXAMPLES)) for p in EXAMPLES.rglob("*.lisp")}
    assert found == set(ENVS)


@pytest.fixture(scope="module")
def client():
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


def _params():
    for plan in sorted(ENVS):
        marks = [pytest.mark.skip(reason=f"{plan}: {SLOW[plan]}")] if plan in SLOW else []
        yield pytest.param(plan, marks=marks, id=plan.rsplit("/", 1)[-1])


@pytest.mark.parametrize("plan", list(_params()))
def test_example_on_the_cluster(client, plan: str) -> None:
    path, env = EXAMPLES / plan, EXAMPLES / ENVS[plan]
    verifier, _job = _verifier(path, env)
    one = verifier.run()
    verifier, job = _verifier(path, env)
    split_after = 0.5 if plan in BIG else 0.0
    search = cluster.ClusterSearch(client, job, split_after)
    verifier.explorer = search
    result = verifier.run()
    assert result.verdict is one.verdict
    assert result.paths == one.paths
    if one.counterexamples:
        first = [p.what for p in one.counterexamples[0].path]
        assert [p.what for p in result.counterexamples[0].path] == first
    assert _answer(result) == _answer(one)
    assert not search.stats.lost
    if one.paths > 1 and plan not in BIG:
        assert search.stats.tasks > 1  # split after every path: the tree was split
    _idle(client)


def _failing(result) -> list[set[str]]:
    return [{v.property for v in cx.counterexample.violations} for cx in result.counterexamples]


@pytest.mark.parametrize(
    "plan,env,same_path",
    [
        ("vacuum/vacuum_mutant_inverted.lisp", "vacuum/vacuum_plan.e", False),
        # the second property fails further along the first one's path, followed past it
        ("supermarket/shopping_demo_mod1.lisp", "supermarket/shopping.e", True),
    ],
)
def test_two_properties_failing_on_different_paths(
    client, plan: str, env: str, same_path: bool
) -> None:
    """The default search goes on after the first counterexample, until every
    property that can fail has one: so does the cluster (not --first)."""
    path, env_path = EXAMPLES / plan, EXAMPLES / env
    verifier, _ = _verifier(path, env_path)
    one = verifier.run()
    assert one.verdict is Verdict.UNSAFE and len(one.counterexamples) == 2
    a, b = one.counterexamples
    assert ([p.what for p in a.path] == [p.what for p in b.path]) is same_path
    assert _failing(one)[0].isdisjoint(_failing(one)[1])
    verifier, job = _verifier(path, env_path)
    verifier.explorer = cluster.ClusterSearch(client, job, 0.0)
    result = verifier.run()
    assert _answer(result) == _answer(one)
    assert _failing(result) == _failing(one)
    # with --first, one counterexample, on the cluster as sequentially
    verifier, _ = _verifier(path, env_path, first=True)
    first = verifier.run()
    verifier, job = _verifier(path, env_path, first=True)
    verifier.explorer = cluster.ClusterSearch(client, job, 0.0)
    on_cluster = verifier.run()
    assert len(first.counterexamples) == 1
    assert _answer(on_cluster) == _answer(first)
    _idle(client)
