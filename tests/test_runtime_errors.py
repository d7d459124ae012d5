"""Run-time errors and uncaught failures are built-in properties of every plan.

A type error on a symbolic value (`car` of a DEC constant a perform returned)
once vanished into the symbolic result and the plan was Safe. Now every option
of a symbolic value that makes a native fail ends its path with the error:
`NoRuntimeError` fails (Unsafe, exit 1) with the plan location, the failing
arguments and a model of the path. A failure nothing catches fails
`NoUncaughtFailure`. `--allow-failure` turns both off; `--only` can name them.

The oracle is the concrete interpreter: a look at place A or B (the
environment's initial `Target`), run once per place; the verdict must be
Unsafe exactly when some concrete run raises an error or lets a failure escape.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import main
from seecer.cpl.errors import CplError
from seecer.cpl.interp import run
from seecer.verify.plan import load_plan

ENV = """\
load foundations/Root.e
load foundations/EC.e
sort place
place A, B
fluent ReturnVal(place)
fluent Target(place)
fluent Seen()
event Look()
[time] Initiates(Look(), Seen(), time).
[place, time] HoldsAt(Target(place), time) -> Initiates(Look(), ReturnVal(place), time).
[place1, place2, time]
HoldsAt(Target(place1), time) & HoldsAt(Target(place2), time) -> place1 = place2.
[time] {place} HoldsAt(Target(place), time).
[place] !HoldsAt(ReturnVal(place), 0).
safety Fine: [time] HoldsAt(Seen(), time) | !HoldsAt(Seen(), time).
"""

LOOK = "(exe:perform (desig:a motion (type look)))"

# plan body -> (raises on A, raises on B) in the concrete interpreter
PLANS = {
    "car": (f"(car {LOOK})", "error"),
    "if-car": (f"(if (car {LOOK}) 1 2)", "error"),
    "discarded": (f"(progn (car {LOOK}) 1)", "error"),
    "only-b": (f"(let ((p {LOOK})) (if (eq p :a) 1 (car p)))", "error"),
    "only-b-merged": (f"(let ((p {LOOK})) (if (eq p :a) 1 (+ 1 (car p))))", "error"),
    "merged-error": (
        f"(let* ((p {LOOK}) (q (if (eq p :a) (list 1) p))) (if (eq p :a) 0 (car q)))",
        "error",
    ),
    "merged-no-error": (
        f"(let* ((p {LOOK}) (q (if (eq p :a) (list 1) p))) (if (eq p :b) 0 (car q)))",
        None,
    ),
    "guarded": (f"(let ((p {LOOK})) (if (listp p) (car p) p))", None),
    "listed": (f"(car (list {LOOK}))", None),
    "plus": (f"(+ 1 {LOOK})", "error"),
    "concrete": ("(car :a)", "error"),
    "fail": (f'(progn {LOOK} (cpl:fail "boom"))', "failure"),
    "fail-on-b": (f'(let ((p {LOOK})) (when (eq p :b) (cpl:fail "boom")) p)', "failure"),
    "caught": (
        f"(cpl:with-failure-handling ((cpl:simple-plan-failure (e) (declare (ignore e)) "
        f'(return :handled))) (cpl:fail "boom") {LOOK})',
        None,
    ),
}


def write(tmp_path: Path, body: str, env: str = ENV) -> tuple[Path, Path]:
    plan = tmp_path / "plan.lisp"
    plan.write_text(f"(defun main ()\n  {body})\n")
    envf = tmp_path / "look.e"
    envf.write_text(env)
    return plan, envf


def verify(capsys, plan: Path, env: Path, *extra: str) -> tuple[int, dict]:
    code = main(["verify", str(plan), "--env", str(env), "--json", *extra])
    out = capsys.readouterr().out
    return code, json.loads(out)


class Looker:
    """The concrete world: a look returns the target place."""

    def __init__(self, place: str) -> None:
        self.place = place

    def perform(self, designator):
        return f":{self.place}"


def concrete_outcomes(plan: Path) -> set[str]:
    """What the concrete runs (one per target place) end with."""
    program = load_plan(str(plan))
    out = set()
    for place in ("A", "B"):
        try:
            trace = run(program, "main", [], Looker(place))
        except CplError:
            out.add("error")
            continue
        out.add("failure" if trace.failure is not None else "ok")
    return out


@pytest.mark.parametrize("name", sorted(PLANS))
def test_verdict_agrees_with_concrete_runs(capsys, tmp_path: Path, name: str) -> None:
    body, expected = PLANS[name]
    plan, env = write(tmp_path, body)
    outcomes = concrete_outcomes(plan)
    assert (expected is not None) == (outcomes != {"ok"})  # the table is right
    code, data = verify(capsys, plan, env)
    if expected is None:
        assert (code, data["verdict"]) == (0, "safe")
        return
    assert (code, data["verdict"]) == (1, "unsafe")
    prop = {"error": "NoRuntimeError", "failure": "NoUncaughtFailure"}[expected]
    (violation,) = data["counterexample"]["violations"]
    assert (violation["property"], violation["kind"]) == (prop, "built-in")
    # --allow-failure turns both built-ins off
    code, data = verify(capsys, plan, env, "--allow-failure")
    assert (code, data["verdict"]) == (0, "safe")
    assert [p["name"] for p in data["properties"]] == ["Fine"]


def test_error_on_one_option_names_it_and_its_state(capsys, tmp_path: Path) -> None:
    plan, env = write(tmp_path, PLANS["only-b"][0])
    code, data = verify(capsys, plan, env)
    assert code == 1
    cx = data["counterexample"]
    (violation,) = cx["violations"]
    detail = violation["detail"]
    assert detail.startswith(f"run-time error: {plan}:2:")
    assert "CAR: not a list" in detail and "(arguments: :B)" in detail
    assert violation["time"] == 1
    assert "Target(B)" in cx["initial_state"]
    assert cx["actions"] == {"0": ["Look()"]}
    # the other option is a path too: it returns 1 without an error
    assert data["paths"] == 2


def test_error_on_an_option_the_environment_excludes_is_safe(capsys, tmp_path: Path) -> None:
    env_a = ENV + "[time] HoldsAt(Target(A), time).\n"
    plan, env = write(tmp_path, PLANS["only-b"][0], env_a)
    code, data = verify(capsys, plan, env)
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 1)


def test_failure_inside_a_merged_branch_is_settled_where_it_ends(capsys, tmp_path: Path) -> None:
    """`(car q)` fails inside the else side of a merged branch for one option of q;
    the branch stays merged (one path) and the failure counts only under the
    condition that its side is taken."""
    plan, env = write(tmp_path, PLANS["merged-no-error"][0])
    code, data = verify(capsys, plan, env)
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 1)
    plan, env = write(tmp_path, PLANS["merged-error"][0])
    code, data = verify(capsys, plan, env, "--first")
    assert (code, data["verdict"], data["paths"]) == (1, "unsafe", 1)
    assert "Target(B)" in data["counterexample"]["initial_state"]
    # Without --first the failing path is followed past the error for the other
    # properties (2 paths, as with --allow-failure), and no note calls it unchecked.
    code, data = verify(capsys, plan, env)
    assert (code, data["verdict"], data["paths"], data["notes"]) == (1, "unsafe", 2, [])
    statuses = {p["name"]: p["status"] for p in data["properties"]}
    assert statuses == {"Fine": "holds", "NoRuntimeError": "fails", "NoUncaughtFailure": "holds"}


def test_uncaught_failure_is_located(capsys, tmp_path: Path) -> None:
    plan, env = write(tmp_path, PLANS["fail-on-b"][0])
    code, data = verify(capsys, plan, env)
    assert code == 1
    cx = data["counterexample"]
    (violation,) = cx["violations"]
    assert violation["property"] == "NoUncaughtFailure"
    assert violation["detail"].startswith(f"uncaught failure: {plan}:2:")
    assert "SIMPLE-PLAN-FAILURE boom" in violation["detail"]
    assert "Target(B)" in cx["initial_state"]


def test_only_names_builtins(capsys, tmp_path: Path) -> None:
    """`--only` selects among the environment's and the built-in properties: a
    built-in it does not name is not checked."""
    plan, env = write(tmp_path, PLANS["fail"][0])
    code, data = verify(capsys, plan, env, "--only", "Fine")
    assert (code, data["verdict"]) == (0, "safe")
    assert [p["name"] for p in data["properties"]] == ["Fine"]
    code, data = verify(capsys, plan, env, "--only", "NoUncaughtFailure")
    assert (code, data["verdict"]) == (1, "unsafe")
    assert data["properties"] == [
        {
            "name": "NoUncaughtFailure",
            "kind": "built-in",
            "location": "",
            "status": "fails",
            "counterexample": 0,
        }
    ]
    code, data = verify(capsys, plan, env, "--only", "NoRuntimeError")
    assert (code, data["verdict"]) == (0, "safe")


def test_text_report_lists_builtins(capsys, tmp_path: Path) -> None:
    plan, env = write(tmp_path, PLANS["car"][0])
    code = main(["verify", str(plan), "--env", str(env)])
    out = capsys.readouterr().out
    assert code == 1
    assert "Unsafe: a property can fail: NoRuntimeError" in out
    builtins = "NoRuntimeError (built-in), NoUncaughtFailure (built-in)"
    assert f"properties: Fine (safety), {builtins}" in out
    assert "NoRuntimeError (built-in) fails at timepoint 1" in out


def test_a_symbolic_input_takes_every_value_apart(capsys, tmp_path: Path) -> None:
    """An entry parameter over a sort is one path per value. Its options once all
    had the condition TRUE, so `(eq a :b)` was true for every value and the
    other branch was never explored (a false Safe)."""
    plan = tmp_path / "plan.lisp"
    plan.write_text("(defun main (a)\n  (if (eq a :b) 1 (car a)))\n")
    env = tmp_path / "look.e"
    env.write_text(ENV)
    code, data = verify(capsys, plan, env, "--input", "a=place")
    assert (code, data["verdict"]) == (1, "unsafe")
    assert data["counterexample"]["inputs"] == {"a": ":A"}
    plan.write_text(
        "(defun main (a)\n  (if (eq a :b) 1 (exe:perform (desig:a motion (type look)))))\n"
    )
    code, data = verify(capsys, plan, env, "--input", "a=place")
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 2)


def test_an_unchecked_abort_is_noted(capsys, tmp_path: Path) -> None:
    plan, env = write(tmp_path, PLANS["fail-on-b"][0])
    code, data = verify(capsys, plan, env, "--allow-failure")
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 2)
    (note,) = data["notes"]
    assert note.startswith("1 path ended in an uncaught failure (NoUncaughtFailure not checked)")
    code, data = verify(capsys, plan, env, "--only", "Fine", "--jobs", "2")
    assert (code, data["verdict"], len(data["notes"])) == (0, "safe", 1)
