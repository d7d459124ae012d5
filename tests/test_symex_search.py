"""The path search's shortcuts, each against a plain oracle.

- A search split into tasks (`split_at`, `root`) and merged back in depth-first
  order has exactly the records of the unsplit search, stopping where it stops.
- `Knowledge` (branches decided without a solver) never decides a condition
  that some assignment satisfying the path's assumed conditions contradicts:
  checked by brute force over every assignment of a few atoms.
"""

from __future__ import annotations

import itertools
import random

from hypothesis import given, settings
from hypothesis import strategies as st

from seecer.symex.knowledge import Knowledge
from seecer.symex.search import Decider, Limits, PathEnd, explore
from seecer.symex.values import FALSE, TRUE, Expr, atom, conj, disj, negation
from seecer.verify.parallel import merge

# ---------------------------------------------------------------- split search


def _tree_runner(seed: int, violated_at: int | None):
    """A run_path over a random tree: each node's options depend on the choices so
    far; a leaf whose hash hits `violated_at` is a violation."""

    def run(decider: Decider):
        path: list[int] = []
        for depth in range(6):
            rng = random.Random(hash((seed, tuple(path))))
            n = rng.choice([1, 1, 2, 2, 3])
            if rng.random() < 0.15 and depth > 0:
                break
            path.append(decider.choose(f"d{depth}", list(range(n)), lambda o: True))
        leaf = sum((i + 1) * 7**k for k, i in enumerate(path)) % 23
        if violated_at is not None and leaf == violated_at:
            return PathEnd.VIOLATED, tuple(path)
        return PathEnd.DONE, tuple(path)

    return run


def _signature(ex) -> list[tuple]:
    return [(r.end, tuple(d.chosen for d in r.decisions), r.detail) for r in ex.records]


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    split_at=st.integers(0, 4),
    violated_at=st.none() | st.integers(0, 22),
)
def test_split_search_merges_to_the_sequential_search(
    seed: int, split_at: int, violated_at: int | None
) -> None:
    run = _tree_runner(seed, violated_at)

    def stop(r) -> bool:
        return r.end is PathEnd.VIOLATED

    whole = explore(run, Limits(), stop)
    top = explore(run, Limits(), stop, split_at=split_at)
    parts = [explore(run, Limits(), stop, root=prefix) for _, prefix in top.tasks]
    merged = merge(top, parts, stop)
    assert _signature(merged) == _signature(whole)
    assert merged.complete == whole.complete
    # each task's paths lie in its subtree
    for (_, prefix), part in zip(top.tasks, parts, strict=True):
        for r in part.records:
            assert [d.chosen for d in r.decisions][: len(prefix)] == prefix


def test_split_at_zero_makes_the_root_one_task() -> None:
    run = _tree_runner(3, None)
    top = explore(run, Limits(), split_at=0)
    assert [p for _, p in top.tasks] == [[]] or not top.records


# ---------------------------------------------------------------- knowledge

ATOMS = [atom(("P", (i,))) for i in range(4)]


def _exprs(depth: int):
    leaf = st.sampled_from(ATOMS + [TRUE, FALSE])
    if depth == 0:
        return leaf
    sub = _exprs(depth - 1)
    return st.one_of(
        leaf,
        sub.map(negation),
        st.lists(sub, min_size=1, max_size=3).map(conj),
        st.lists(sub, min_size=1, max_size=3).map(disj),
    )


def _value(e: Expr, assignment: dict[Expr, bool]) -> bool:
    if e.kind == "atom":
        return assignment[e]
    if e.kind == "const":
        return bool(e.arg)
    if e.kind == "not":
        return not _value(e.arg, assignment)
    parts = [_value(p, assignment) for p in e.arg]
    return all(parts) if e.kind == "and" else any(parts)


@settings(max_examples=300, deadline=None)
@given(assumed=st.lists(_exprs(2), max_size=4), queries=st.lists(_exprs(3), max_size=6))
def test_knowledge_never_contradicts_a_model_of_the_assumptions(
    assumed: list[Expr], queries: list[Expr]
) -> None:
    k = Knowledge()
    for e in assumed:
        k.learn(e)
    models = []
    for values in itertools.product((False, True), repeat=len(ATOMS)):
        assignment = dict(zip(ATOMS, values, strict=True))
        if all(_value(e, assignment) for e in assumed):
            models.append(assignment)
    for q in queries + assumed:
        v = k.value(q)
        if v is not None:
            assert all(_value(q, m) == v for m in models), (q, v)
    if models:  # (contradictory assumptions have no model: anything is vacuously true)
        for e in assumed:
            assert k.value(e) in (True, None)  # an assumption is never known false


def test_knowledge_decides_what_its_literals_imply() -> None:
    a, b, c, _d = ATOMS
    k = Knowledge()
    k.learn(negation(disj([a, b])))  # a and b false
    k.learn(disj([a, c]))  # so c is true
    assert k.value(a) is False and k.value(b) is False and k.value(c) is True
    assert k.value(conj([c, negation(b)])) is True
    assert k.value(disj([a, _d])) is None
