"""The incremental session gives exactly the models of the one-shot grounding.

For every shipped example: at the file's horizon; for the small ones also at
every intermediate horizon, reached in a scrambled order (down and up again);
scoped facts leave no trace once popped; the z3 back end agrees with PySAT.
"""

from __future__ import annotations

import os
import random
from contextlib import contextmanager

import pytest
from conformance import expected_examples
from conftest import SHARED

from seecer.dec.reasoner import load_domain, run
from seecer.dec.session import Session
from seecer.report.json import model as model_json

EXAMPLES = expected_examples() if (SHARED / "examples" / "list").exists() else []
CAP = 40


@contextmanager
def in_shared():
    cwd = os.getcwd()
    os.chdir(SHARED)
    try:
        yield
    finally:
        os.chdir(cwd)


def key(model) -> tuple:
    j = model_json(model)
    return (
        tuple(sorted((k, tuple(v)) for k, v in j["fluents"].items())),
        tuple(sorted((k, tuple(v)) for k, v in j["happens"].items())),
        tuple(j["atoms"]),
    )


def one_shot(file: str, horizon: int | None = None) -> tuple[set, bool]:
    dom = load_domain(file, [str(SHARED)])
    if horizon is not None:
        dom.set_range("time", dom.ranges["time"][0], horizon)
    result = run(dom, CAP, explain=False)
    return {key(m) for m in result.models}, result.exhausted


def same(a: tuple[set, bool], b: tuple[list, bool]) -> bool:
    models_a, exhausted_a = a
    models_b = {key(m) for m in b[0]}
    if exhausted_a and b[1]:
        return models_a == models_b
    return len(models_a) == len(models_b) == CAP


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.file for e in EXAMPLES])
def test_incremental_equals_one_shot(example) -> None:
    with in_shared():
        expected = one_shot(example.file)
        dom = load_domain(example.file, [str(SHARED)])
        session = Session(dom, horizon=dom.ranges["time"][1])
        assert same(expected, session.models(CAP))


SMALL = [e for e in EXAMPLES if "Zoo" not in e.file and "TwoScreens" not in e.file]


@pytest.mark.parametrize("example", SMALL, ids=[e.file for e in SMALL])
def test_every_horizon_in_any_order(example) -> None:
    with in_shared():
        dom = load_domain(example.file, [str(SHARED)])
        tmin, tmax = dom.ranges["time"]
        tmax = min(tmax, 6)
        horizons = list(range(tmin, tmax + 1))
        random.Random(example.file).shuffle(horizons)
        session = Session(dom)
        for h in horizons:
            session.set_horizon(h)
            assert same(one_shot(example.file, h), session.models(CAP)), f"horizon {h}"


def test_scopes_leave_no_trace() -> None:
    if not EXAMPLES:
        pytest.skip("shared corpus absent")
    with in_shared():
        dom = load_domain("examples/Mueller2006/Chapter13/ModelFinding.e", [str(SHARED)])
        session = Session(dom, horizon=1)
        before = {key(m) for m in session.models(0)[0]}
        assert len(before) == 3
        session.push()
        session.happens_exactly(0, [("WakeUp", "James")])
        inside = {key(m) for m in session.models(0)[0]}
        assert len(inside) == 1
        session.push()
        session.happens_exactly(0, [])  # contradicts the enclosing scope
        assert session.solve() is False
        session.pop()
        assert {key(m) for m in session.models(0)[0]} == inside
        session.pop()
        assert {key(m) for m in session.models(0)[0]} == before
        session.push()
        session.happens_exactly(0, [])
        assert len(session.models(0)[0]) == 2  # Awake(James) throughout, or never
        session.pop()
        session.set_horizon(0)
        assert len(session.models(0)[0]) == 2  # Awake(James) at 0 or not
        session.set_horizon(1)
        assert {key(m) for m in session.models(0)[0]} == before


@pytest.mark.parametrize(
    "file",
    [
        "examples/Mueller2006/Chapter13/ModelFinding.e",
        "examples/Manual/Example3.e",
        "examples/Mueller2006/Chapter7/HotAirBalloon.e",
        "examples/Shanahan1999/CoinToss.e",
        "examples/Mueller2006/Chapter4/AlarmClock.e",
    ],
)
def test_z3_backend_agrees_with_pysat(file: str) -> None:
    if not EXAMPLES:
        pytest.skip("shared corpus absent")
    with in_shared():
        results = []
        for backend in ("pysat", "z3"):
            dom = load_domain(file, [str(SHARED)])
            session = Session(dom, backend=backend, horizon=dom.ranges["time"][1])
            models, exhausted = session.models(0)
            results.append(({key(m) for m in models}, exhausted))
        assert results[0] == results[1]
        assert results[0][1]


def test_models_show_atoms_asserted_outside_any_scope() -> None:
    """Atoms that only a formula added at the base scope mentions (no push) are part
    of every model listed: P | Q gives three (P, Q) combinations, times F free."""
    from seecer.dec.check import build_domain
    from seecer.dec.cnf import mk_or
    from seecer.dec.loader import FOUNDATIONS_DIR
    from seecer.dec.parser import parse_file, parse_text

    statements = list(parse_file(FOUNDATIONS_DIR / "Root.e").statements)
    statements += list(parse_file(FOUNDATIONS_DIR / "EC.e").statements)
    text = "fluent F\npredicate P()\npredicate Q()\nrange time 0 0\n"
    statements += list(parse_text(text, "pq.e").statements)
    session = Session(build_domain(statements, ["pq.e"]))
    session.add(mk_or([session.literal("P", ()), session.literal("Q", ())]))
    models, exhausted = session.models(0)
    assert (len(models), exhausted) == (6, True)
    session.push()
    session.add(session.literal("P", ()))
    assert len(session.models(0)[0]) == 4  # P true: Q and F free
    session.pop()
    assert len(session.models(0)[0]) == 6
