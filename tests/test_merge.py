"""Path merging (pure branches, symbolic performs) and incremental safety checks,
each against the search that splits everywhere and checks everything.

- `merge.pure` classifies forms as the docstring says.
- With merging on and off (`--no-merge`), every shipped plan that is quick to
  split gets the same verdict and the same failing properties; merging never
  adds paths.
- An option of a symbolic perform that the environment contradicts is reported
  as an inconsistency (exit 2), as the split path would be.
- An environment that is not monotone in the horizon (a time quantifier inside a
  sentence) makes a violation at timepoint 0 appear only at a later horizon: the
  incremental safety check must still find it.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import main
from seecer.cpl import core as c
from seecer.symex import merge
from seecer.verify.plan import load_plan

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"


def _verify(capsys, *args: str) -> tuple[int, dict]:
    code = main(["verify", *args, "--json"])
    out = capsys.readouterr().out
    return code, json.loads(out) if out.strip() else {}


def test_pure_forms(tmp_path: Path) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text(
        "(defparameter *g* 1)\n"
        "(defun pose (x) (cl-transforms:make-3d-vector x 0 0))\n"
        "(defun loops (n) (if (> n 0) (loops (- n 1)) 0))\n"
        "(defun main (a)\n"
        "  (list (if a (pose 1) (pose 2))\n"
        "        (if a (setf *g* 2) 3)\n"
        "        (if a (exe:perform (desig:an action (type left))) 4)\n"
        "        (if a (loops 3) 5)\n"
        "        (if a (let ((y 1)) (+ y *g*)) :k)))\n"
    )
    program = load_plan(str(plan))
    body = program.functions["MAIN"].body
    ifs = [e for e in _walk(body) if isinstance(e, c.If)]
    memo: dict[int, bool] = {}
    then_pure = [merge.pure(e.then, program, memo) for e in ifs]
    assert then_pure == [True, False, False, False, True]


def _walk(e):
    yield e
    for v in vars(e).values() if hasattr(e, "__dict__") else ():
        if isinstance(v, tuple):
            for x in v:
                if hasattr(x, "span"):
                    yield from _walk(x)
        elif hasattr(v, "span") and not isinstance(v, str):
            yield from _walk(v)


CASES = [
    (VAC / "vacuum.lisp", VAC / "vacuum_plan.e"),
    (VAC / "vacuum_mutant_blind.lisp", VAC / "vacuum_plan.e"),
    (VAC / "vacuum_mutant_inverted.lisp", VAC / "vacuum_plan.e"),
    (VAC / "vacuum_mutant_no_second_clean.lisp", VAC / "vacuum_plan.e"),
    (SUPER / "shopping_demo.lisp", SUPER / "shopping.e"),
    (SUPER / "shopping_demo_mod1.lisp", SUPER / "shopping.e"),
    (SUPER / "shopping_demo_mod2.lisp", SUPER / "shopping.e"),
    (SUPER / "shelf_filling_mod2.lisp", SUPER / "shelf_filling.e"),
]


@pytest.mark.parametrize("plan,env", CASES, ids=[p.name for p, _ in CASES])
def test_merging_gives_the_split_answer(capsys, plan: Path, env: Path) -> None:
    code_m, merged = _verify(capsys, str(plan), "--env", str(env), "--all")
    code_s, split = _verify(capsys, str(plan), "--env", str(env), "--all", "--no-merge")
    assert (code_m, merged["verdict"]) == (code_s, split["verdict"])

    def failing(data: dict) -> set[str]:
        return {v["property"] for cx in data["counterexamples"] for v in cx["violations"]}

    assert failing(merged) == failing(split)
    assert merged["paths"] <= split["paths"]


def _look(tmp_path: Path, extra: str) -> tuple[Path, Path]:
    env = tmp_path / "look.e"
    env.write_text(
        "load foundations/Root.e\nload foundations/EC.e\n"
        "sort place\nplace A, B, C\nevent Look\nevent Go(place)\n"
        "fluent ReturnVal(place)\nfluent At(place)\n"
        "[place,time] Initiates(Go(place),At(place),time).\n"
        "[time] {place} HoldsAt(ReturnVal(place),time).\n"
        "[place1,place2,time] HoldsAt(ReturnVal(place1),time) & "
        "HoldsAt(ReturnVal(place2),time) -> place1=place2.\n"
        "[place] !HoldsAt(At(place),0).\n" + extra
    )
    plan = tmp_path / "look.lisp"
    plan.write_text(
        "(defun target (p) (if (eq p :a) :b p))\n"
        "(defun main ()\n"
        "  (let ((?p (target (exe:perform (desig:a motion (type look))))))\n"
        "    (exe:perform (desig:an action (type go) (place ?p)))))\n"
    )
    return plan, env


def test_a_symbolic_perform_is_one_path(tmp_path: Path, capsys) -> None:
    plan, env = _look(tmp_path, "safety NeverA: [time] !HoldsAt(At(A),time).\n")
    code, data = _verify(capsys, str(plan), "--env", str(env))
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 1)
    code, data = _verify(capsys, str(plan), "--env", str(env), "--no-merge")
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 3)


def test_a_contradicted_option_is_an_inconsistency(tmp_path: Path, capsys) -> None:
    plan, env = _look(
        tmp_path,
        "[time] !HoldsAt(At(C),time).\nsafety NeverA: [time] !HoldsAt(At(A),time).\n",
    )
    for flags in ([], ["--no-merge"]):
        code = main(["verify", str(plan), "--env", str(env), *flags])
        err = capsys.readouterr().err
        assert code == 2, flags
        assert "Go(C)" in err


def test_incremental_safety_on_a_non_monotone_environment(tmp_path: Path, capsys) -> None:
    """Bad at 0 needs Flag at some later timepoint: impossible at horizon 0,
    possible from horizon 1 on. The check at horizon 1 must look at time 0 again."""
    env = tmp_path / "late.e"
    env.write_text(
        "load foundations/Root.e\nload foundations/EC.e\n"
        "event Tick\nfluent Bad\nfluent Flag\n[time] Terminates(Tick,Bad,time).\n"
        "[time] HoldsAt(Bad,time) -> {time2} time2 > time & HoldsAt(Flag,time2).\n"
        "safety NoBad: [time] !HoldsAt(Bad,time).\n"
    )
    plan = tmp_path / "tick.lisp"
    plan.write_text(
        "(defun main ()\n"
        "  (exe:perform (desig:an action (type tick)))\n"
        "  (exe:perform (desig:an action (type tick))))\n"
    )
    code, data = _verify(capsys, str(plan), "--env", str(env))
    assert code == 1
    (violation,) = data["counterexample"]["violations"]
    assert violation["property"] == "NoBad"
    assert violation["time"] == 0
