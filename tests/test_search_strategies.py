"""The path search's orders (`seecer.symex.strategy`, `seecer verify --search`).

- On a fixed decision tree (infeasible branches, an option the decider skips as
  infeasible, a violated path run again past its violation), dfs, bfs and random
  run exactly the same paths, each once; dfs in the order the search has always
  used (pinned), bfs by prefix length, random the same for the same seed.
- On small random trees (Hypothesis) every order gives the same records.
- `--search` parses dfs, bfs, random, random:SEED and refuses the rest (exit 2),
  and a split search (`--jobs N>1`) refuses an order it cannot merge.
- End to end, on every plan of examples/: the same verdict in every order, and
  the same path count where the search completes (`--all`, or a Safe plan).
"""

from __future__ import annotations

import random
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import seecer
from seecer.cli import main
from seecer.errors import SeecerError
from seecer.symex.search import Decider, Infeasible, Limits, PathEnd, explore
from seecer.symex.strategy import (
    BreadthFirst,
    DepthFirst,
    RandomPath,
    make,
    parse_search,
)
from seecer.verify import parallel
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
ORDERS = ("dfs", "bfs", "random:0", "random:1", "random:2")

# ---------------------------------------------------------------- a fixed tree

DONE, CUT = PathEnd.DONE, PathEnd.CUT
# A prefix of choices -> what is there: a decision with n options (int); a decision
# whose options in `bad` have no model ("bad", n, bad); a property violated the
# first time the node is reached, then a decision past it ("violation", n); a leaf
# (PathEnd); a branch without a model ("infeasible": the run raises Infeasible).
TREE: dict[tuple[int, ...], Any] = {
    (): 3,
    (0,): 2,
    (0, 0): DONE,
    (0, 1): 3,
    (0, 1, 0): DONE,
    (0, 1, 1): "infeasible",
    (0, 1, 2): CUT,
    (1,): ("bad", 3, {0}),  # option 0 has no model: the decider takes 1 first, 0 never runs
    (1, 1): DONE,
    (1, 2): DONE,
    (2,): ("violation", 2),
    (2, 0): 2,
    (2, 0, 0): DONE,
    (2, 0, 1): DONE,
    (2, 1): ("bad", 2, {1}),  # option 1 has no model: found when its prefix is replayed
    (2, 1, 0): DONE,
}


class _Runner:
    """A run_path over a tree like TREE; remembers the prefix of every run."""

    def __init__(self, tree: dict[tuple[int, ...], Any]) -> None:
        self.tree = tree
        self.prefixes: list[tuple[int, ...]] = []
        self.violated: set[tuple[int, ...]] = set()

    def __call__(self, decider: Decider) -> tuple[PathEnd, Any]:
        self.prefixes.append(tuple(decider.prefix))
        path: tuple[int, ...] = ()
        while True:
            node = self.tree[path]
            if isinstance(node, PathEnd):
                return node, path
            if node == "infeasible":
                raise Infeasible()
            bad: set[int] = set()
            if isinstance(node, int):
                n = node
            elif node[0] == "violation":
                n = node[1]
                if path not in self.violated:
                    self.violated.add(path)
                    return PathEnd.VIOLATED, "again"
            else:
                _, n, bad = node
            i = decider.choose(f"at {path}", list(range(n)), lambda o, bad=bad: o not in bad)
            path = (*path, i)


def _again(record) -> bool:
    return record.end is PathEnd.VIOLATED and record.detail == "again"


def _run(tree, order, **kw):
    runner = _Runner(tree)
    ex = explore(runner, Limits(), again=_again, strategy=order, **kw)
    return ex, runner


def _records(ex) -> list[tuple]:
    return [(r.end, tuple(d.chosen for d in r.decisions), r.continued) for r in ex.records]


V, INF = PathEnd.VIOLATED, PathEnd.INFEASIBLE
DFS_RECORDS = [  # the order of the depth-first search before strategies existed
    (DONE, (0, 0), False),
    (DONE, (0, 1, 0), False),
    (INF, (0, 1, 1), False),
    (CUT, (0, 1, 2), False),
    (DONE, (1, 1), False),
    (DONE, (1, 2), False),
    (V, (2,), True),
    (DONE, (2, 0, 0), False),
    (DONE, (2, 0, 1), False),
    (DONE, (2, 1, 0), False),
    (INF, (2, 1, 1), False),
]


def test_dfs_keeps_the_historical_order() -> None:
    ex, runner = _run(TREE, "dfs")
    assert _records(ex) == DFS_RECORDS
    assert runner.prefixes == [
        (),
        (0, 1),
        (0, 1, 1),
        (0, 1, 2),
        (1,),
        (1, 2),
        (2,),
        (2,),  # again, past the violation
        (2, 0, 1),
        (2, 1),
        (2, 1, 1),
    ]
    assert (ex.complete, ex.runs, ex.paths, ex.count(INF)) == (True, 11, 8, 2)
    # the default is depth-first, and a Strategy instance, a factory or a name all work
    for order in (DepthFirst, DepthFirst(), parse_search("dfs")):
        assert _records(_run(TREE, order)[0]) == DFS_RECORDS
    assert _records(explore(_Runner(TREE), Limits(), again=_again)) == DFS_RECORDS


def test_bfs_runs_the_shortest_untried_prefix_first() -> None:
    ex, runner = _run(TREE, "bfs")
    assert runner.prefixes == [
        (),
        (1,),
        (2,),
        (2,),  # again
        (0, 1),
        (1, 2),
        (2, 1),
        (0, 1, 1),
        (0, 1, 2),
        (2, 0, 1),
        (2, 1, 1),
    ]
    fresh = [p for k, p in enumerate(runner.prefixes) if not (k and p == runner.prefixes[k - 1])]
    assert [len(p) for p in fresh] == sorted(len(p) for p in fresh)
    assert Counter(_records(ex)) == Counter(DFS_RECORDS)
    assert _records(ex)[:4] == [
        (DONE, (0, 0), False),
        (DONE, (1, 1), False),
        (V, (2,), True),
        (DONE, (2, 0, 0), False),  # the violated path goes on at once
    ]


@pytest.mark.parametrize("order", ORDERS)
def test_every_order_runs_every_path_once(order: str) -> None:
    ex, runner = _run(TREE, order)
    assert Counter(_records(ex)) == Counter(DFS_RECORDS)
    assert (ex.complete, ex.runs, ex.paths) == (True, 11, 8)
    # the option the decider skipped as infeasible never runs, whatever the order
    assert all(p[:2] != (1, 0) for p in runner.prefixes)


def _big_tree(seed: int, depth: int = 7) -> dict[tuple[int, ...], Any]:
    """A random tree of dozens of leaves, with infeasible branches."""
    rng = random.Random(seed)
    tree: dict[tuple[int, ...], Any] = {}

    def grow(path: tuple[int, ...]) -> None:
        if len(path) == depth or (path and rng.random() < 0.15):
            tree[path] = rng.choice([DONE, DONE, DONE, CUT, "infeasible"])
            return
        n = rng.choice([1, 2, 2, 3])
        tree[path] = n
        for i in range(n):
            grow((*path, i))

    grow(())
    return tree


def test_random_path_is_reproducible_for_a_seed() -> None:
    tree = _big_tree(5, depth=9)
    first, _ = _run(tree, "random:7")
    again, _ = _run(tree, RandomPath(7))
    other, _ = _run(tree, "random:8")
    dfs, _ = _run(tree, "dfs")
    assert len(dfs.records) > 50
    assert _records(first) == _records(again)
    assert _records(first) != _records(other)
    assert _records(first) != _records(dfs)
    assert Counter(_records(first)) == Counter(_records(other)) == Counter(_records(dfs))
    assert _records(_run(tree, "random")[0]) == _records(_run(tree, "random:0")[0])
    # one instance, reused by a second exploration, starts again from its seed
    shared = RandomPath(7)
    assert _records(_run(tree, shared)[0]) == _records(_run(tree, shared)[0]) == _records(first)


def test_a_stopped_search_is_incomplete_in_every_order() -> None:
    for order in ORDERS:
        runner = _Runner(TREE)
        first = explore(runner, Limits(), stop_on=lambda r: True, strategy=order)
        assert (first.complete, first.stop_reason) == (False, "stopped at the first counterexample")
        assert _records(first) == [(DONE, (0, 0), False)]  # every order begins leftmost
        cut = explore(_Runner(TREE), Limits(max_paths=3), again=_again, strategy=order)
        assert (cut.complete, cut.paths) == (False, 3), order


def test_hand_back_leaves_what_the_strategy_has_not_run() -> None:
    """The tasks a search hands back cover exactly the paths it has not run."""
    for order in ORDERS:
        runner = _Runner(TREE)
        ex = explore(runner, Limits(hand_back=lambda: True), again=_again, strategy=order)
        assert len(ex.records) == 1 and ex.tasks
        rest = [
            explore(_Runner(TREE), Limits(), root=p, again=_again, strategy=order)
            for _, p in ex.tasks
        ]
        got = _records(ex) + [r for part in rest for r in _records(part)]
        assert Counter(got) == Counter(DFS_RECORDS), order


def test_a_split_search_covers_the_tree_in_every_order() -> None:
    """`split_at`: the records plus the tasks' explorations are the whole tree's."""
    for order in ORDERS:
        for split_at in (0, 1, 2):
            runner = _Runner(TREE)  # one: the violation is reported once, in top or a task
            top = explore(runner, Limits(), again=_again, split_at=split_at, strategy=order)
            parts = [
                explore(runner, Limits(), root=p, again=_again, strategy=order)
                for _, p in top.tasks
            ]
            got = _records(top) + [r for part in parts for r in _records(part)]
            assert Counter(got) == Counter(DFS_RECORDS), (order, split_at)
            assert top.tasks or split_at == 2


def test_dfs_hands_back_its_untried_siblings_deepest_first() -> None:
    ex = explore(_Runner(TREE), Limits(hand_back=lambda: True), strategy="dfs")
    assert ex.tasks == [(1, [0, 1]), (1, [1]), (1, [2])]
    bfs = explore(_Runner(TREE), Limits(hand_back=lambda: True), strategy="bfs")
    assert bfs.tasks == [(1, [1]), (1, [2]), (1, [0, 1])]


def test_start_goes_on_through_the_paths_after_it() -> None:
    """`start` (a path): depth-first, the paths after it; every order runs those."""
    dfs = explore(_Runner(TREE), Limits(), start=[1, 1], again=_again)
    assert _records(dfs) == DFS_RECORDS[4:]
    for order in ORDERS:
        ex = explore(_Runner(TREE), Limits(), start=[1, 1], again=_again, strategy=order)
        assert Counter(_records(ex)) == Counter(DFS_RECORDS[4:]), order


def test_the_feasible_callback_is_optional() -> None:
    d = Decider([])
    assert d.choose("x", ["a", "b"]) == 0
    assert Decider([1]).choose("x", ["a", "b"]) == 1
    with pytest.raises(Infeasible):
        Decider([]).choose("x", [])


# ---------------------------------------------------------------- random trees


@st.composite
def _trees(draw) -> dict[tuple[int, ...], Any]:
    tree: dict[tuple[int, ...], Any] = {}
    budget = [draw(st.integers(3, 30))]

    def grow(path: tuple[int, ...]) -> None:
        budget[0] -= 1
        if budget[0] <= 0 or len(path) >= 5 or (path and draw(st.booleans())):
            tree[path] = draw(st.sampled_from([DONE, CUT, PathEnd.VIOLATED, "infeasible"]))
            return
        n = draw(st.integers(1, 3))
        kind = draw(st.sampled_from(["plain", "plain", "bad", "violation"]))
        if kind == "bad":
            tree[path] = ("bad", n, set(draw(st.sets(st.integers(0, n - 1), max_size=n))))
        elif kind == "violation":
            tree[path] = ("violation", n)
        else:
            tree[path] = n
        for i in range(n):
            grow((*path, i))

    grow(())
    return tree


@settings(max_examples=150, deadline=None)
@given(tree=_trees(), seed=st.integers(0, 1000))
def test_every_order_gives_the_same_records(tree, seed: int) -> None:
    dfs, _ = _run(tree, "dfs")
    assert len(set(_records(dfs))) == len(dfs.records)  # each record once
    for order in ("bfs", "random", f"random:{seed}"):
        ex, _ = _run(tree, order)
        assert Counter(_records(ex)) == Counter(_records(dfs)), order
        assert (ex.complete, ex.paths, ex.runs) == (dfs.complete, dfs.paths, dfs.runs)


# ---------------------------------------------------------------- --search


def test_parse_search_accepts_the_documented_forms() -> None:
    assert parse_search("dfs") is DepthFirst and parse_search("bfs") is BreadthFirst
    for text, seed in (("random", 0), ("random:0", 0), ("random:42", 42), ("random:-3", -3)):
        made = make(parse_search(text))
        assert isinstance(made, RandomPath) and made.seed == seed, text
    for bad in ("", "DFS x", "depth", "random:", "random:x", "bfs:1", "dfs:2"):
        with pytest.raises(ValueError, match=r"give dfs, bfs, random or random:SEED"):
            parse_search(bad)


VAC = EXAMPLES / "vacuum"


def test_cli_refuses_a_bad_search(capsys) -> None:
    args = ["verify", str(VAC / "vacuum.lisp"), "--env", str(VAC / "vacuum_plan.e")]
    assert main([*args, "--search", "dfz"]) == 2
    err = capsys.readouterr().err
    assert "argument --search: 'dfz': give dfs, bfs, random or random:SEED" in err
    assert main([*args, "--search", "bfs", "--jobs", "2"]) == 2
    err = capsys.readouterr().err
    assert "--search bfs: --jobs 2 searches depth-first only" in err
    assert main([*args, "--search", "random:4", "--cluster", "local:1"]) == 2
    err = capsys.readouterr().err
    assert "--search random:4: --cluster searches depth-first only" in err
    assert main([*args, "--search", "dfs", "--jobs", "2"]) == 0  # the default order splits


def test_cli_help_names_the_orders(capsys) -> None:
    assert main(["verify", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "--search ORDER the order paths are explored in: dfs (depth-first, the default)" in out
    assert "same verdict and path count in every order" in out
    assert "--jobs N>1 and --cluster search depth-first only" in out


def test_cli_runs_each_order(capsys) -> None:
    plan, env = VAC / "vacuum_mutant_no_second_clean.lisp", VAC / "vacuum_plan.e"
    for order in ("dfs", "bfs", "random", "random:5"):
        code = main(["verify", str(plan), "--env", str(env), "--search", order, "--all"])
        assert code == 1, order
        assert "unsafe" in capsys.readouterr().out.lower()


def test_a_split_search_is_depth_first_only() -> None:
    assert parallel.task_strategy("dfs") is DepthFirst
    with pytest.raises(SeecerError, match="depth-first only"):
        parallel.task_strategy("random:3")
    with pytest.raises(SeecerError, match="--jobs 2 searches depth-first only"):
        seecer.verify_plan(VAC / "vacuum.lisp", VAC / "vacuum_plan.e", jobs=2, search="bfs")
    with pytest.raises(SeecerError, match="give dfs, bfs"):
        seecer.verify_plan(VAC / "vacuum.lisp", VAC / "vacuum_plan.e", search="sideways")


# ---------------------------------------------------------------- every example plan


def _env_for(plan: Path) -> Path:
    """The environment each example plan is verified against (as tests/test_merge.py,
    benchmarks/table1.py and the README pair them); the binding is the binding.toml
    beside it, found by `verify_plan` as by the CLI."""
    d, name = plan.parent, plan.stem
    if d.name == "vacuum":
        return d / "vacuum_plan.e"
    kind = "shopping" if name.startswith("shopping") else "shelf_filling"
    if d.name == "scaling":
        return d / f"{kind}_{name.rsplit('_', 1)[1]}.e"
    return d / f"{kind}.e"


# Slower than ~20 s for one order (dfs, default mode, measured sequentially on 2
# loaded cores): skipped, by name.
SLOW = {
    "supermarket/shelf_filling.lisp": 31,
    "supermarket/shelf_filling_mod1.lisp": 23,
    "supermarket/scaling/shelf_filling_3.lisp": 22,
    "supermarket/scaling/shelf_filling_4.lisp": 60,  # (Unknown at a 60 s timeout)
    "supermarket/scaling/shelf_filling_5.lisp": 60,
    "supermarket/scaling/shopping_demo_4.lisp": 29,  # (one merged path; 60 with --all)
    "supermarket/scaling/shopping_demo_5.lisp": 60,
    "supermarket/scaling/shopping_demo_6.lisp": 60,
    # larger than the above (generated by scaling/make.py): not run here
    **{f"supermarket/scaling/shopping_demo_{n}.lisp": 60 for n in range(7, 11)},
    "supermarket/scaling/shelf_filling_6.lisp": 60,
}
# Merged into one path in the default search, but not under --all (which does not
# merge branches that perform): 64 paths there.
SLOW_ALL = {"supermarket/scaling/shopping_demo_3.lisp": 23}
PLANS = sorted(str(p.relative_to(EXAMPLES)) for p in EXAMPLES.rglob("*.lisp"))
E2E_ORDERS = ("dfs", "bfs", "random:0", "random:1", "random:2")


@pytest.mark.parametrize("mode", ["default", "all"])
@pytest.mark.parametrize("plan", PLANS)
def test_every_example_plan_gets_the_same_answer_in_every_order(plan: str, mode: str) -> None:
    if plan in SLOW:
        pytest.skip(f"{plan}: about {SLOW[plan]} s or more per order (over ~20 s)")
    if mode == "all" and plan in SLOW_ALL:
        pytest.skip(f"{plan} --all: about {SLOW_ALL[plan]} s or more per order (over ~20 s)")
    path = EXAMPLES / plan
    results = {}
    for order in E2E_ORDERS:
        r = seecer.verify_plan(path, _env_for(path), all=mode == "all", search=order).result
        failing = {v.property for cx in r.counterexamples for v in cx.counterexample.violations}
        results[order] = (r.verdict, r.paths, r.exploration.complete, failing)
    dfs_verdict, dfs_paths, dfs_complete, dfs_failing = results["dfs"]
    for order, (verdict, paths, complete, failing) in results.items():
        assert verdict is dfs_verdict, (order, results)
        # every property that can fail is found in every order (default, --all)
        assert failing == dfs_failing, (order, results)
        if mode == "all" or verdict is Verdict.SAFE:  # a complete search
            assert complete and dfs_complete, (order, results)
            assert paths == dfs_paths, (order, results)
