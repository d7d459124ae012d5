"""The one solver interface: the back-end registry, the unsat-core and the model
enumeration recipes of `seecer.dec.sat` (exact cores, model counts against brute
force), in-flight interruption by the budget, and z3 as an optional extra."""

from __future__ import annotations

import itertools
import random
import sys
import time
from pathlib import Path

import pytest

from seecer import stopping
from seecer.cli import main
from seecer.dec import backends, sat
from seecer.dec.backends import (
    Z3_MISSING,
    PySatBackend,
    Z3Backend,
    backend_kinds,
    check_solver,
    make_backend,
    register_backend,
)
from seecer.errors import SeecerError

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"

# (kind, PySAT solver): CaDiCaL (cannot be interrupted), Glucose (can), z3
KINDS = [("pysat", "cadical153"), ("pysat", "glucose4"), ("z3", "")]


@pytest.fixture
def backend(request):
    kind, solver = request.param
    b = make_backend(kind, solver, watch=False)
    yield b
    b.close()


# ------------------------------------------------------------------ registry


def test_registry_names_and_classes() -> None:
    assert backend_kinds() == ["pysat", "z3"]
    b = make_backend("pysat", "glucose4")
    assert type(b) is PySatBackend and b.solver_name == "glucose4" and b.budget is None
    b.close()
    z = make_backend("z3")
    assert type(z) is Z3Backend and z.budget is None
    z.close()


def test_unknown_backend_is_a_seecer_error() -> None:
    with pytest.raises(SeecerError) as err:
        make_backend("minizinc")
    assert str(err.value) == "unknown back end 'minizinc' (pysat or z3)"


def test_registered_backend_is_made_by_name(monkeypatch) -> None:
    made: list[str] = []

    def factory(solver: str) -> PySatBackend:
        made.append(solver)
        return PySatBackend(solver)

    monkeypatch.setitem(backends._REGISTRY, "mine", lambda s: factory(s))
    assert "mine" in backend_kinds()
    b = make_backend("mine", "minisat22")
    assert made == ["minisat22"] and b.solver_name == "minisat22"
    b.close()
    register_backend("mine2", factory)
    try:
        make_backend("mine2", "glucose3").close()
        assert made == ["minisat22", "glucose3"]
    finally:
        del backends._REGISTRY["mine2"]


def test_watched_backends_are_interrupted_on_request() -> None:
    watched = make_backend("pysat", "glucose4")
    unwatched = make_backend("pysat", "glucose4", watch=False)
    try:
        assert watched in stopping._WATCHED
        assert unwatched not in stopping._WATCHED
    finally:
        watched.close()
        unwatched.close()


def test_check_solver() -> None:
    check_solver("glucose4")
    check_solver("cadical153")
    with pytest.raises(Exception):  # noqa: B017 - whatever PySAT raises for it
        check_solver("no-such-solver")


@pytest.mark.parametrize("backend", KINDS, indirect=True, ids=lambda k: k[1] or k[0])
def test_protocol_round_trip(backend) -> None:
    """Every method of `Backend` on both kinds: clauses, assumptions, model, core."""
    backend.add_clause([1, 2])
    backend.add_clauses([[-1, 3], [-2, 3]])
    assert backend.solve() is True
    true = backend.true_vars()
    assert 3 in true and (1 in true or 2 in true)
    view = backend.model_view()
    assert all((v in view) == (v in true) for v in (1, 2, 3))
    assert backend.solve([-3]) is False
    assert backend.core() == [-3]
    assert backend.calls == 2
    backend.interrupt()  # no call running: the next call is not affected
    assert backend.solve([3, -1]) is True
    assert 2 in backend.true_vars() and 1 not in backend.model_view()


# ------------------------------------------------------------------ unsat cores


@pytest.mark.parametrize("backend", KINDS, indirect=True, ids=lambda k: k[1] or k[0])
def test_unsat_core_is_exact(backend) -> None:
    tagged = [
        ([1], "a"),
        ([-1, 2], "b"),
        ([4, 5], "d"),  # irrelevant to the refutation
        ([-2], "c"),
        ([-4, 5], "d"),
    ]
    assert sat.unsat_core(backend, tagged, top=5) == ["a", "b", "c"]


@pytest.mark.parametrize("backend", KINDS, indirect=True, ids=lambda k: k[1] or k[0])
def test_unsat_core_of_a_satisfiable_set_is_empty(backend) -> None:
    assert sat.unsat_core(backend, [([1], 0), ([-1, 2], 1)], top=2) == []


def test_unsat_core_groups_come_back_sorted() -> None:
    b = make_backend("pysat", "glucose4", watch=False)
    tagged = [([-1], 7), ([1, 2], -2), ([-2], 3)]
    assert sat.unsat_core(b, tagged, top=2) == [-2, 3, 7]
    b.close()


# ------------------------------------------------------------------ enumeration


def random_cnf(rng: random.Random, n: int, m: int) -> list[list[int]]:
    out = []
    for _ in range(m):
        vs = rng.sample(range(1, n + 1), rng.randint(1, 3))
        out.append([v if rng.random() < 0.5 else -v for v in vs])
    return out


def brute_force(cnf: list[list[int]], n: int, over: list[int]) -> set[tuple[bool, ...]]:
    """The distinct assignments of `over` in the models of cnf (n variables)."""
    out = set()
    for bits in itertools.product((False, True), repeat=n):
        if all(any(bits[abs(lit) - 1] == (lit > 0) for lit in c) for c in cnf):
            out.add(tuple(bits[v - 1] for v in over))
    return out


@pytest.mark.parametrize("backend", KINDS, indirect=True, ids=lambda k: k[1] or k[0])
@pytest.mark.parametrize("seed", range(8))
def test_enumeration_counts_match_brute_force(backend, seed: int) -> None:
    rng = random.Random(seed)
    n = 6
    cnf = random_cnf(rng, n, rng.randint(3, 9))
    over = sorted(rng.sample(range(1, n + 1), rng.randint(2, n)))
    expected = brute_force(cnf, n, over)
    backend.add_clauses(cnf)
    seen: list[tuple[bool, ...]] = []
    exhausted = sat.enumerate_models(
        backend, over, 0, lambda true: seen.append(tuple(v in true for v in over))
    )
    assert exhausted is True
    assert len(seen) == len(expected) and set(seen) == expected


def test_enumeration_stops_at_the_limit() -> None:
    b = make_backend("pysat", "glucose4", watch=False)
    b.add_clauses([[1, 2, 3]])  # 7 models over 1..3
    seen: list[set[int]] = []
    assert sat.enumerate_models(b, [1, 2, 3], 4, seen.append) is False
    assert len(seen) == 4
    more: list[set[int]] = []
    assert sat.enumerate_models(b, [1, 2, 3], 0, more.append) is True
    assert len(more) == 3  # the 4 found are blocked
    b.close()


def test_enumeration_over_no_variables_finds_one_model() -> None:
    b = make_backend("pysat", "glucose4", watch=False)
    b.add_clauses([[1, 2]])
    seen: list[set[int]] = []
    assert sat.enumerate_models(b, [], 0, seen.append) is True
    assert len(seen) == 1
    b.close()


def test_enumeration_of_an_undecided_call_is_not_exhausted() -> None:
    class Undecided:
        def solve(self, assumptions=()):
            return None

        def true_vars(self):
            raise AssertionError("no model")

        def add_clause(self, clause):
            raise AssertionError("nothing to block")

    assert sat.enumerate_models(Undecided(), [1], 0, lambda _: None) is False


# ------------------------------------------------------------------ interruption


def pigeonhole(holes: int) -> list[list[int]]:
    """holes+1 pigeons in `holes` holes: unsatisfiable and hard for CDCL."""

    def v(p: int, h: int) -> int:
        return p * holes + h + 1

    cnf = [[v(p, h) for h in range(holes)] for p in range(holes + 1)]
    for h in range(holes):
        for p, q in itertools.combinations(range(holes + 1), 2):
            cnf.append([-v(p, h), -v(q, h)])
    return cnf


def test_which_pysat_solvers_can_be_interrupted() -> None:
    """python-sat 1.9: no CaDiCaL (1.0.3 to 3.0.0) can be interrupted, Glucose and
    MiniSat can (a `--timeout` with CaDiCaL only takes effect between calls)."""
    for name, expected in [
        ("cadical153", False),
        ("cadical195", False),
        ("glucose4", True),
        ("minisat22", True),
    ]:
        b = make_backend("pysat", name, watch=False)
        assert b.interruptible is expected, name
        b.close()


def test_budget_interrupts_a_running_call() -> None:
    b = make_backend("pysat", "glucose4", watch=False)
    b.add_clauses(pigeonhole(11))
    b.budget = stopping.Budget(0.3)
    start = time.perf_counter()
    with pytest.raises(stopping.Interrupted) as stop:
        b.solve()
    assert time.perf_counter() - start < 5
    assert stop.value.reason == "timeout after 0.3 s"
    b.close()


def test_spent_budget_stops_before_the_call() -> None:
    b = make_backend("pysat", "cadical153", watch=False)
    b.add_clauses([[1]])
    b.budget = stopping.Budget(0.0, start=time.perf_counter() - 1)
    with pytest.raises(stopping.Interrupted):
        b.solve()
    assert b.calls == 1
    b.close()


def test_sequence_timeout_interrupts_through_the_backend(monkeypatch) -> None:
    """`verify_sequence` solves on a back end of the registry, under its budget."""
    from seecer.dec.reasoner import load_domain
    from seecer.verify import sequence

    made: list = []
    real = sequence.make_backend

    def spy(kind, solver, watch=True):
        b = real(kind, solver, watch)
        made.append((kind, solver, watch, b))
        return b

    monkeypatch.setattr(sequence, "make_backend", spy)
    dom = load_domain(str(VAC / "vacuum.e"))
    result = sequence.verify_sequence(dom, ["Left"], solver="minisat22", timeout=60)
    assert [(k, s, w) for k, s, w, _ in made] == [("pysat", "minisat22", True)]
    budget = made[0][3].budget
    assert isinstance(budget, stopping.Budget) and budget.timeout == 60
    assert result.solver_calls == made[0][3].calls


# ------------------------------------------------------------------ z3 optional


def test_z3_missing_is_a_clear_error(monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "z3", None)  # `import z3` raises ImportError
    with pytest.raises(SeecerError) as err:
        make_backend("z3")
    assert str(err.value) == Z3_MISSING
    assert "pip install 'seecer[z3]'" in Z3_MISSING


def test_verify_backend_z3_without_z3_exits_2(monkeypatch, capsys) -> None:
    monkeypatch.setitem(sys.modules, "z3", None)
    plan, env = VAC / "vacuum.lisp", VAC / "vacuum_plan.e"
    code = main(["verify", str(plan), "--env", str(env), "--backend", "z3"])
    err = capsys.readouterr().err
    assert code == 2
    assert err == f"seecer: error: {Z3_MISSING}\n"


# ------------------------------------------------------------------ Verdict


def test_verdict_lives_in_its_own_module() -> None:
    from seecer.verify import sequence, verdict

    assert sequence.Verdict is verdict.Verdict
    assert verdict.Verdict.__module__ == "seecer.verify.verdict"
    assert [str(v) for v in verdict.Verdict] == ["unsafe", "unknown", "safe"]
    assert [v.exit_code for v in verdict.Verdict] == [1, 3, 0]


# ------------------------------------------------------------------ Session


def test_session_makes_its_backend_through_the_registry(monkeypatch) -> None:
    from seecer.dec.reasoner import load_domain, run
    from seecer.dec.session import Session

    with pytest.raises(SeecerError, match=r"^unknown back end 'nope' \(pysat or z3\)$"):
        Session(load_domain(str(VAC / "vacuum.e")), backend="nope")
    made: list[str] = []
    monkeypatch.setitem(
        backends._REGISTRY,
        "spy",
        lambda s: made.append(s) or PySatBackend(s),  # type: ignore[func-returns-value]
    )
    session = Session(load_domain(str(VAC / "vacuum.e")), backend="spy", solver="glucose4")
    try:
        assert made == ["glucose4"] and session.backend in stopping._WATCHED
        session.set_horizon(2)
        models, exhausted = session.models(0)
        dom = load_domain(str(VAC / "vacuum.e"))
        dom.set_range("time", 0, 2)
        one_shot = run(dom, 0, explain=False)
        assert exhausted and one_shot.exhausted
        assert len(models) == len(one_shot.models) > 1
        assert session.depth == 0  # the blocking clauses' scope was popped
        assert session.solve() is True
    finally:
        session.close()
