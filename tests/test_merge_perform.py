"""Merging branches that perform in one side only (issue 14, item 2).

After `(when c (perform a))` the path goes on once: the side without the action
gets an empty timepoint (padding), so what follows happens at the same
timepoints on both sides. That is exact only when an empty timepoint changes
nothing the environment or the properties can see (`seecer.dec.stutter`).

Each time-dependent environment below (a property naming an absolute timepoint,
a trigger axiom, a noninertial fluent, a trajectory) makes padding visible: with
the check, the merged run gives the split run's verdict; with the check
deliberately bypassed, the padded run gives a wrong verdict (a false Safe), so
the check is what keeps it exact. On an environment that cannot see the pad,
merging gives one path and the split answer.
"""

from __future__ import annotations

import io
import json
from contextlib import redirect_stdout
from pathlib import Path

import pytest
from plan_oracle import oracle

from seecer.cli import main
from seecer.dec.reasoner import load_domain
from seecer.dec.stutter import empty_timepoint_visible
from seecer.verify import world
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"

BASE = """load foundations/Root.e
load foundations/EC.e
sort place
place A, B, C
event Look
event Go(place)
fluent ReturnVal(place)
fluent At(place)
fluent VisitedB()
[place,time] Initiates(Go(place),At(place),time).
[place1,place2,time] place1!=place2 -> Terminates(Go(place1),At(place2),time).
[time] Initiates(Go(B),VisitedB(),time).
[time] {place} HoldsAt(ReturnVal(place),time).
[place1,place2,time] HoldsAt(ReturnVal(place1),time) & HoldsAt(ReturnVal(place2),time) ->
  place1=place2.
[place] !HoldsAt(At(place),0).
!HoldsAt(VisitedB(),0).
"""

# Look (timepoint 0); where it saw A: go to B (1); then go to C (2, or 1).
PLAN = """(defun main ()
  (let ((?p (exe:perform (desig:a motion (type look)))))
    (when (eq ?p :a)
      (exe:perform (desig:an action (type go) (place :b))))
    (exe:perform (desig:an action (type go) (place :c)))))
"""

C_NEEDS_B = "safety CNeedsB: [time] HoldsAt(At(C),time) -> HoldsAt(VisitedB(),time).\n"

VISIBLE = {
    # Without A the robot is at C at 2; padded, only at 3.
    "absolute timepoint": "safety NotAtCAt2: !HoldsAt(At(C),2).\n",
    # Having looked and being nowhere, the robot goes to C unless it saw A: an
    # empty timepoint contradicts it (the side without the action loses its models).
    "trigger axiom": (
        "fluent Looked()\n[time] Initiates(Look,Looked(),time).\n!HoldsAt(Looked(),0).\n"
        "[time] HoldsAt(Looked(),time) & (!{place} HoldsAt(At(place),time)) & "
        "!HoldsAt(ReturnVal(A),time) -> Happens(Go(C),time).\n" + C_NEEDS_B
    ),
    # A clock: Tick flips at every timepoint, events or not.
    "noninertial fluent": (
        "fluent Tick()\nnoninertial Tick\n!HoldsAt(Tick(),0).\n"
        "[time] HoldsAt(Tick(),time) <-> !HoldsAt(Tick(),time+1).\n"
        "safety NoCOnTick: [time] Happens(Go(C),time) & HoldsAt(Tick(),time) -> "
        "HoldsAt(VisitedB(),time).\n"
    ),
    # After Look the level drains by one per timepoint.
    "trajectory": (
        "sort level: integer\nrange level 0 3\nrange offset 1 3\nfluent Level(level)\n"
        "noninertial Level\nfluent Draining()\n[time] Initiates(Look,Draining(),time).\n"
        "!HoldsAt(Draining(),0).\nHoldsAt(Level(3),0).\n"
        "[level1,level2,time] HoldsAt(Level(level1),time) & HoldsAt(Level(level2),time) "
        "-> level1=level2.\n"
        "[level1,level2,offset,time] HoldsAt(Level(level1),time) & "
        "level2 = level1 - offset -> Trajectory(Draining(),time,Level(level2),offset).\n"
        "safety NoCAtLevel2: [time] Happens(Go(C),time) & HoldsAt(Level(2),time) -> "
        "HoldsAt(VisitedB(),time).\n"
    ),
}


def _files(tmp_path: Path, extra: str) -> tuple[Path, Path]:
    env = tmp_path / "env.e"
    head = "option trajectory on\n" if "Trajectory" in extra else ""
    env.write_text(head + BASE + extra)
    plan = tmp_path / "plan.lisp"
    plan.write_text(PLAN)
    return plan, env


def _verify(*args: str) -> tuple[int, dict]:
    out = io.StringIO()
    with redirect_stdout(out):
        code = main(["verify", *args, "--json"])
    return code, json.loads(out.getvalue())


def _failing(data: dict) -> set[str]:
    return {v["property"] for cx in data.get("counterexamples", []) for v in cx["violations"]}


def _answer(data: dict) -> tuple[str, set[str]]:
    return data["verdict"], _failing(data)


def test_an_invisible_pad_merges_into_one_path(tmp_path: Path) -> None:
    plan, env = _files(tmp_path, C_NEEDS_B)
    assert empty_timepoint_visible(load_domain(str(env)), []) is None
    code_m, merged = _verify(str(plan), "--env", str(env))
    code_s, split = _verify(str(plan), "--env", str(env), "--no-merge")
    assert (code_m, merged["verdict"], merged["paths"]) == (1, "unsafe", 1)
    assert (code_s, split["verdict"], split["paths"]) == (1, "unsafe", 2)
    assert _failing(merged) == _failing(split) == {"CNeedsB"}
    # The counterexample takes the side without the action: timepoint 1 is empty.
    cx = merged["counterexample"]
    assert cx["actions"] == {"0": ["Look()"], "1": [], "2": ["Go(C)"]}


def test_an_invisible_pad_on_a_safe_plan(tmp_path: Path) -> None:
    plan, env = _files(tmp_path, "safety NeverA: [time] !HoldsAt(At(A),time).\n")
    code_m, merged = _verify(str(plan), "--env", str(env))
    code_s, split = _verify(str(plan), "--env", str(env), "--no-merge")
    assert (code_m, merged["verdict"], merged["paths"]) == (0, "safe", 1)
    assert (code_s, split["verdict"], split["paths"]) == (0, "safe", 2)


@pytest.mark.parametrize("case", sorted(VISIBLE))
def test_a_visible_pad_is_refused_and_the_answer_is_the_split_one(tmp_path, case) -> None:
    plan, env = _files(tmp_path, VISIBLE[case])
    assert isinstance(empty_timepoint_visible(load_domain(str(env)), []), str) or case in (
        "absolute timepoint",  # only a property sees it: checked with the properties
    )
    code_m, merged = _verify(str(plan), "--env", str(env))
    code_s, split = _verify(str(plan), "--env", str(env), "--no-merge")
    assert (code_s, split["verdict"], split["paths"]) == (1, "unsafe", 2)
    assert (code_m, _answer(merged)) == (code_s, _answer(split))
    assert merged["paths"] == 2  # not merged: split as without merging


@pytest.mark.parametrize("case", sorted(VISIBLE))
def test_padding_without_the_check_gives_a_wrong_verdict(tmp_path, case, monkeypatch) -> None:
    """The mutant: pad every branch, whatever the environment. Each case then
    loses the counterexample the split search finds (a false Safe), except the
    trigger axiom, whose lost models the runtime net still turns into Unknown."""
    plan, env = _files(tmp_path, VISIBLE[case])
    monkeypatch.setattr(world.PlanWorld, "pads", lambda self: True)
    code, data = _verify(str(plan), "--env", str(env))
    assert data["paths"] == 1  # merged
    if case == "trigger axiom":
        assert (code, data["verdict"]) == (3, "unknown")
        assert any("padding not exact" in r for r in data["reasons"])
        # ... and without that net too, a false Safe.
        monkeypatch.setattr(world.PlanWorld, "_options_survive", lambda self, *a: None)
        code, data = _verify(str(plan), "--env", str(env))
    assert (code, data["verdict"]) == (0, "safe")


# ------------------------------------------------------------ the vacuum world


def test_vacuum_clean_if_dirty_is_one_path_and_agrees_with_concrete_runs(capsys) -> None:
    """`(unless clean (perform clean))`: merged one path; the concrete run from every
    initial state agrees with the verdict of every variant."""
    env = VAC / "vacuum_plan.e"
    for name in ("vacuum.lisp", "vacuum_mutant_blind.lisp", "vacuum_mutant_inverted.lisp"):
        code_m, merged = _verify(str(VAC / name), "--env", str(env))
        code_s, split = _verify(str(VAC / name), "--env", str(env), "--no-merge")
        assert (code_m, _answer(merged)) == (code_s, _answer(split)), name
        assert merged["paths"] <= split["paths"]
        runs = oracle(VAC / name, env)
        assert (merged["verdict"] == "unsafe") == any(r.verdict is Verdict.UNSAFE for r in runs)
        concrete_failing = {p for r in runs for p in r.failing}
        assert _failing(merged) == concrete_failing, name
    _, merged = _verify(str(VAC / "vacuum.lisp"), "--env", str(env))
    assert merged["paths"] == 1


def test_the_text_report_names_the_side_the_model_takes(tmp_path: Path, capsys) -> None:
    plan, env = _files(tmp_path, C_NEEDS_B)
    assert main(["verify", str(plan), "--env", str(env)]) == 1
    out = capsys.readouterr().out
    assert "  merged branches (the side this model takes):\n" in out
    assert f"    {plan}:3:5: else (its test fails here)\n      (when (eq ?p :a)\n" in out
    assert "1: none (a merged branch side without it); 2: Go(C)" in out
