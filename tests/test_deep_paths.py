"""Deep paths in linear time, and the limits that cut paths.

- Safety violations are ground per timepoint (`seecer.verify.slices`): the
  slices of every timepoint together are exactly the violation ground whole
  (the oracle), at every horizon, for the shipped environments; and the work
  per timepoint is constant (counted in quantifier loops, not seconds).
- A solve passes O(1) activation literals however deep the path.
- Nested native calls cost linear time; a list that doubles in a loop cuts the
  path instead of exhausting memory.
- A cut names the limit and its flag; the default `--max-depth` is 1000.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import build_parser, main
from seecer.dec import instantiate
from seecer.dec.reasoner import load_domain
from seecer.dec.session import Session
from seecer.symex import engine
from seecer.verify.binding import Binding
from seecer.verify.checks import disjuncts as _disjuncts
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan
from seecer.verify.properties import select_properties
from seecer.verify.slices import SafetySlices

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"

ENVS = [VAC / "vacuum_plan.e", SUPER / "shopping.e", SUPER / "shelf_filling.e"]


@pytest.mark.parametrize("env", ENVS, ids=[e.name for e in ENVS])
def test_slices_are_the_whole_violation(env: Path) -> None:
    dom = load_domain(str(env))
    safety = [p for p in select_properties(dom) if p.kind == "safety"]
    assert safety
    dom.set_range("time", 0, 0)
    session = Session(dom)
    slices = SafetySlices(session, safety)
    assert any(p.tvar is not None for p in slices.pieces)  # really sliced
    previous: set = set()
    for h in range(6):
        session.set_horizon(h)
        whole = set(_disjuncts(session.ground(p.formula, False) for p in safety))
        assert set(slices.instances()) == whole, h
        if h > 0:
            assert whole - previous <= set(slices.new_instances()), h
        previous = whole


def loop_plan(tmp_path: Path, timepoints: int) -> Path:
    plan = tmp_path / f"loop{timepoints}.lisp"
    plan.write_text(
        "(defun main ()\n"
        f"  (dotimes (i {timepoints // 2})\n"
        "    (exe:perform (desig:an action (type left)))\n"
        "    (exe:perform (desig:an action (type right))))\n"
        f"  {'(exe:perform (desig:an action (type left)))' if timepoints % 2 else ''})\n"
    )
    return plan


def run_loop(tmp_path: Path, timepoints: int, **options) -> PlanVerifier:
    program = load_plan(str(loop_plan(tmp_path, timepoints)))
    dom = load_domain(str(VAC / "vacuum_plan.e"))
    verifier = PlanVerifier(
        program, dom, Binding(), PlanOptions(only=["NoCleanWhenClean"], **options)
    )
    verifier.result = verifier.run()
    return verifier


def test_work_per_timepoint_is_constant(tmp_path: Path, monkeypatch) -> None:
    """Bindings the grounder's quantifier loops try while verifying a loop plan:
    twice as deep, at most about twice as many (grounding the violation whole at
    every horizon made it four times as many)."""
    calls = [0]
    run = instantiate.QuantLoop._search  # noqa: SLF001

    def counting(self, *args, **kwargs):
        calls[0] += 1
        return run(self, *args, **kwargs)

    monkeypatch.setattr(instantiate.QuantLoop, "_search", counting)
    counts = {}
    for depth in (40, 80):
        calls[0] = 0
        verifier = run_loop(tmp_path, depth)
        assert verifier.result.verdict.label == "safe"
        counts[depth] = calls[0]
    assert counts[80] <= 2.3 * counts[40], counts


def test_a_solve_passes_few_assumptions(tmp_path: Path) -> None:
    verifier = run_loop(tmp_path, 60)
    session = verifier.session
    session.set_horizon(60)
    for _ in range(5):
        session.push()
    assert len(session.assumptions()) == 3  # top layer, horizon, innermost scope


def test_a_terminating_plan_of_201_timepoints_is_safe_by_default(tmp_path: Path) -> None:
    verifier = run_loop(tmp_path, 201)
    result = verifier.result
    assert (result.verdict.label, result.paths, result.reasons) == ("safe", 1, [])


def test_a_cut_names_the_limit_and_its_flag(capsys) -> None:
    code = main(
        ["verify", str(VAC / "vacuum.lisp"), "--env", str(VAC / "vacuum_plan.e")]
        + ["--max-depth", "3", "--json"]
    )
    data = json.loads(capsys.readouterr().out)
    assert (code, data["verdict"]) == (3, "unknown")
    assert data["reasons"] == ["1 path cut at depth 3 (--max-depth)"]  # merged (2 split)


def test_help_shows_the_limit_defaults() -> None:
    parser = build_parser()
    verify = parser._subparsers._group_actions[0].choices["verify"]  # noqa: SLF001
    text = " ".join(verify.format_help().split()).split("options:", 1)[1]
    for flag, default in (
        ("--max-depth", "1000"),
        ("--max-steps", "100000"),
        ("--max-paths", "10000"),
    ):
        assert f"(default: {default})" in text.split(flag, 1)[1].split("--", 1)[0], flag
    assert "--allow-failure" in text


NEST = """\
(defun main ()
  (let ((x nil))
    (dotimes (i 3000)
      (setf x (list i x)))
    (length x)))
"""

BLOW = """\
(defun main ()
  (let ((x (list 1)))
    (dotimes (i 40)
      (setf x (append x x)))
    (length x)))
"""

LOOK_ENV = """\
load foundations/Root.e
load foundations/EC.e
fluent Seen()
event Look()
safety Fine: [time] HoldsAt(Seen(), time) | !HoldsAt(Seen(), time).
"""


def test_nested_native_calls_walk_each_list_once(tmp_path: Path, monkeypatch, capsys) -> None:
    calls = [0]
    real = engine.is_symbolic

    def counting(value):
        calls[0] += 1
        return real(value)

    monkeypatch.setattr(engine, "is_symbolic", counting)
    (tmp_path / "nest.lisp").write_text(NEST)
    (tmp_path / "look.e").write_text(LOOK_ENV)
    code = main(["verify", str(tmp_path / "nest.lisp"), "--env", str(tmp_path / "look.e")])
    assert code == 0, capsys.readouterr()
    assert calls[0] < 50 * 3000, calls  # walking every argument again: ~4.5 million


def test_a_list_doubling_in_a_loop_cuts_the_path(tmp_path: Path, capsys) -> None:
    (tmp_path / "blow.lisp").write_text(BLOW)
    (tmp_path / "look.e").write_text(LOOK_ENV)
    code = main(
        ["verify", str(tmp_path / "blow.lisp"), "--env", str(tmp_path / "look.e"), "--json"]
    )
    data = json.loads(capsys.readouterr().out)
    assert (code, data["verdict"]) == (3, "unknown")
    assert data["reasons"] == [
        f"1 path cut where a list grew past {engine.MAX_LIST_LENGTH} elements"
    ]
