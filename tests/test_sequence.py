"""`seecer sequence`: the vacuum world (paper Examples 2-4), JSON, exit codes, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import main
from seecer.dec.reasoner import load_domain
from seecer.errors import SeecerError
from seecer.verify.sequence import (
    InconsistentSequence,
    Verdict,
    parse_action,
    verify_sequence,
)

ROOT = Path(__file__).resolve().parents[1]
VACUUM = ROOT / "examples" / "vacuum" / "vacuum.e"
VACUUM3 = ROOT / "examples" / "vacuum" / "vacuum3.e"

HEADER = """\
load foundations/Root.e
load foundations/EC.e
sort room: integer
range room 1 2
fluent Dirty(room)
event Clean
[room,time] Terminates(Clean,Dirty(room),time).
"""


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv: str) -> tuple[int, dict]:
    code, out, _ = run(capsys, *argv, "--json")
    return code, json.loads(out)


def write(tmp_path: Path, text: str, name: str = "env.e") -> Path:
    p = tmp_path / name
    p.write_text(HEADER + text)
    return p


# ------------------------------------------------------------------ verdicts


def test_enum_order_and_exit_codes():
    assert Verdict.UNSAFE < Verdict.UNKNOWN < Verdict.SAFE
    assert [v.exit_code for v in (Verdict.SAFE, Verdict.UNSAFE, Verdict.UNKNOWN)] == [0, 1, 3]
    assert Verdict.SAFE.label == "safe"


def test_example4_all_clean_is_safe(capsys):
    code, out, _ = run(
        capsys, "sequence", VACUUM, "Left", "Clean", "Right", "Clean", "--only", "AllClean"
    )
    assert code == 0
    assert "Safe:" in out
    assert "AllClean (goal): holds" in out
    assert "counterexample" not in out
    assert "NoCleanWhenClean" not in out


def test_example4_json_safe(capsys):
    code, data = run_json(
        capsys, "sequence", VACUUM, "Left", "Clean", "Right", "Clean", "--only", "AllClean"
    )
    assert code == 0
    assert data["verdict"] == "safe"
    assert data["counterexample"] is None
    assert data["horizon"] == 4
    assert data["violations"] == []
    assert [a["event"] for a in data["actions"]] == ["Left()", "Clean()", "Right()", "Clean()"]
    assert [a["time"] for a in data["actions"]] == [0, 1, 2, 3]
    assert [(p["name"], p["kind"], p["status"]) for p in data["properties"]] == [
        ("AllClean", "goal", "holds")
    ]


def test_both_properties_unsafe_room1_may_start_clean(capsys):
    code, out, _ = run(capsys, "sequence", VACUUM, "Left", "Clean", "Right", "Clean")
    assert code == 1
    assert "Unsafe: 1 of 2 properties can fail: NoCleanWhenClean" in out
    assert "NoCleanWhenClean (safety) fails at timepoint 1 with room=1" in out
    assert "AllClean (goal): holds" in out


def test_both_properties_unsafe_json(capsys):
    code, data = run_json(capsys, "sequence", VACUUM, "Left", "Clean", "Right", "Clean")
    assert code == 1
    assert data["verdict"] == "unsafe"
    for key in (
        "properties",
        "horizon",
        "actions",
        "violations",
        "initial_state",
        "states",
        "changes",
        "happens",
        "counterexample",
    ):
        assert key in data, key
    assert data["violations"] == [
        {
            "property": "NoCleanWhenClean",
            "kind": "safety",
            "instance": {"room": 1, "time": 1},
            "time": 1,
        }
    ]
    cx = data["counterexample"]
    assert cx["violations"] == data["violations"]
    # Room 1 is clean when the robot cleans it at timepoint 1 (it is there after Left).
    assert "Dirty(1)" not in cx["states"]["1"]
    assert "RobotInRoom(1)" in cx["states"]["1"]
    assert cx["initial_state"] == cx["states"]["0"]
    assert data["initial_state"] == cx["initial_state"]
    assert cx["happens"] == {
        "0": ["Left()"],
        "1": ["Clean()"],
        "2": ["Right()"],
        "3": ["Clean()"],
        "4": [],
    }
    # The changes are the differences of consecutive states.
    for t in range(1, 5):
        before, now = set(cx["states"][str(t - 1)]), set(cx["states"][str(t)])
        assert set(cx["changes"][str(t)]["-"]) == before - now
        assert set(cx["changes"][str(t)]["+"]) == now - before
    statuses = {p["name"]: p["status"] for p in data["properties"]}
    assert statuses == {"AllClean": "holds", "NoCleanWhenClean": "fails"}


@pytest.mark.parametrize(
    "env, actions, room, time",
    [
        (VACUUM, ["Left", "Clean"], 2, 2),
        (VACUUM, ["Right", "Clean", "Left"], 1, 3),
        (VACUUM3, ["Clean", "Right", "Clean"], 3, 3),
        (VACUUM, [], 1, 0),
    ],
)
def test_all_clean_fails_with_the_dirty_room(capsys, env, actions, room, time):
    code, data = run_json(capsys, "sequence", env, *actions, "--only", "AllClean")
    assert code == 1
    assert data["violations"] == [
        {"property": "AllClean", "kind": "goal", "instance": {"room": room}, "time": time}
    ]
    end = data["counterexample"]["states"][str(len(actions))]
    assert f"Dirty({room})" in end


def test_vacuum3_example4_sequence_misses_room3(capsys):
    # With three rooms, Left Clean Right Clean never reaches room 3 from room 1.
    code, data = run_json(
        capsys, "sequence", VACUUM3, "Left", "Clean", "Right", "Clean", "--only", "AllClean"
    )
    assert code == 1
    (v,) = data["violations"]
    assert v["property"] == "AllClean" and v["time"] == 4
    assert f"Dirty({v['instance']['room']})" in data["states"]["4"]


def test_vacuum3_covering_sequence_is_safe(capsys):
    code, _, _ = run(
        capsys,
        "sequence",
        VACUUM3,
        "Left",
        "Left",
        "Clean",
        "Right",
        "Clean",
        "Right",
        "Clean",
        "--only",
        "AllClean",
    )
    assert code == 0


def test_every_failing_property_is_reported(capsys):
    # Empty-handed Clean in room 1 at 0 (may be clean), and room 2 stays dirty.
    code, data = run_json(capsys, "sequence", VACUUM, "Left", "Clean")
    assert code == 1
    names = sorted(v["property"] for v in data["violations"])
    assert names == ["AllClean", "NoCleanWhenClean"]
    by_name = {v["property"]: v for v in data["violations"]}
    assert by_name["NoCleanWhenClean"]["time"] == 1
    assert by_name["NoCleanWhenClean"]["instance"]["room"] == 1
    assert by_name["AllClean"]["instance"] == {"room": 2}
    assert all(p["status"] == "fails" for p in data["properties"])
    # Each counterexample really violates what it claims.
    for cx in data["counterexamples"]:
        for v in cx["violations"]:
            if v["property"] == "AllClean":
                assert f"Dirty({v['instance']['room']})" in cx["states"]["2"]
            else:
                t = str(v["time"])
                assert "Clean()" in cx["happens"][t]
                assert f"RobotInRoom({v['instance']['room']})" in cx["states"][t]
                assert f"Dirty({v['instance']['room']})" not in cx["states"][t]


def test_safety_only_safe_sequence(capsys):
    # Without Clean, NoCleanWhenClean holds trivially; and the environment is consistent.
    code, _, _ = run(capsys, "sequence", VACUUM, "Left", "Right", "--only", "NoCleanWhenClean")
    assert code == 0


def test_only_repeatable(capsys):
    code, data = run_json(
        capsys, "sequence", VACUUM, "Left", "--only", "AllClean", "--only", "NoCleanWhenClean"
    )
    assert code == 1
    assert [p["name"] for p in data["properties"]] == ["AllClean", "NoCleanWhenClean"]


def test_api_result():
    dom = load_domain(str(VACUUM))
    r = verify_sequence(dom, ["Left", "Clean", "Right", "Clean"])
    assert r.verdict is Verdict.UNSAFE
    assert [(v.property, v.instance, v.time) for v in r.violations] == [
        ("NoCleanWhenClean", {"room": 1, "time": 1}, 1)
    ]
    r2 = verify_sequence(dom, ["Left", "Clean", "Right", "Clean"], only=["AllClean"])
    assert r2.verdict is Verdict.SAFE and r2.counterexample is None
    # The domain itself is left alone.
    assert "time" not in dom.ranges


# ------------------------------------------------------------------ timeout


def test_timeout_zero_is_unknown(capsys):
    code, data = run_json(capsys, "sequence", VACUUM, "Left", "--timeout", "0")
    assert code == 3
    assert data["verdict"] == "unknown"
    assert data["counterexample"] is None


def test_timeout_with_cadical_is_refused(capsys):
    code, _, err = run(
        capsys, "sequence", VACUUM, "Left", "--timeout", "5", "--solver", "cadical153"
    )
    assert code == 2
    assert "cannot be interrupted" in err


def test_generous_timeout_still_decides(capsys):
    code, _, _ = run(
        capsys,
        "sequence",
        VACUUM,
        "Left",
        "Clean",
        "Right",
        "Clean",
        "--only",
        "AllClean",
        "--timeout",
        "60",
    )
    assert code == 0


# ------------------------------------------------------------------ vacuity


def test_inconsistent_environment_is_never_safe(tmp_path, capsys):
    env = write(
        tmp_path,
        "HoldsAt(Dirty(1),0).\n!HoldsAt(Dirty(1),0).\n"
        "goal AllClean: [room] !HoldsAt(Dirty(room),End).\n",
    )
    code, out, err = run(capsys, "sequence", env, "Clean")
    assert code == 2
    assert "Safe" not in out
    assert f"{env}:8:1: the environment has no model at all" in err
    assert f"{env}:8:1: HoldsAt(Dirty(1),0)" in err
    assert f"{env}:9:1: !HoldsAt(Dirty(1),0)" in err
    assert "vacuously" in err


def test_inconsistent_environment_json(tmp_path, capsys):
    env = write(
        tmp_path,
        "HoldsAt(Dirty(1),0).\n!HoldsAt(Dirty(1),0).\n"
        "goal AllClean: [room] !HoldsAt(Dirty(room),End).\n",
    )
    code, out, _ = run(capsys, "sequence", env, "Clean", "--json")
    assert code == 2
    data = json.loads(out)
    assert data["verdict"] == "inconsistent"
    assert data["prefix"] == 0 and data["time"] is None


def test_sequence_contradicting_environment_names_the_action(tmp_path, capsys):
    # A precondition: Clean only when room 1 is dirty. The second Clean is impossible.
    env = write(
        tmp_path,
        "[time] Happens(Clean,time) -> HoldsAt(Dirty(1),time).\n"
        "goal AllClean: [room] !HoldsAt(Dirty(room),End).\n",
    )
    with pytest.raises(InconsistentSequence) as info:
        verify_sequence(load_domain(str(env)), ["Clean", "Clean", "Clean"])
    exc = info.value
    assert exc.prefix == 2 and exc.time == 1
    assert any(line.startswith(f"{env}:8:1:") for line in exc.core)
    assert any("action 2 'Clean'" in line for line in exc.core)
    code, _, err = run(capsys, "sequence", env, "Clean", "Clean", "Clean")
    assert code == 2
    assert "contradicts action 2 'Clean' at timepoint 1" in err
    # One Clean is fine: consistent, and then it is checked normally (Clean cleans every
    # room here, so AllClean holds).
    assert verify_sequence(load_domain(str(env)), ["Clean"]).verdict is Verdict.SAFE


def test_environment_forcing_other_events_is_inconsistent(tmp_path):
    # "Nothing else happens": a trigger axiom forcing an event outside the sequence clashes.
    env = write(
        tmp_path,
        "event Wait\n"
        "[time] HoldsAt(Dirty(1),time) -> Happens(Clean,time).\n"
        "HoldsAt(Dirty(1),0).\n"
        "goal AllClean: [room] !HoldsAt(Dirty(room),End).\n",
        name="trig.e",
    )
    dom = load_domain(str(env))
    with pytest.raises(InconsistentSequence) as info:
        verify_sequence(dom, ["Wait"])
    assert info.value.prefix == 1 and info.value.time == 0
    assert any(line.startswith(f"{env}:9:1:") for line in info.value.core)
    # The triggered event itself is fine.
    assert verify_sequence(dom, ["Clean"]).verdict is Verdict.SAFE


def test_range_time_is_overridden_with_a_warning(tmp_path, capsys):
    env = write(tmp_path, "range time 0 9\ngoal AllClean: [room] !HoldsAt(Dirty(room),End).\n")
    code, data = run_json(capsys, "sequence", env, "Clean")
    assert data["horizon"] == 1
    assert any(
        w.startswith(f"{env}:8:1: warning: `range time 0 9` ignored") for w in data["warnings"]
    )
    assert code == 0  # Clean cleans every room here
    code, data = run_json(capsys, "sequence", env)
    assert code == 1 and data["horizon"] == 0


def test_completion_happens_is_dropped_with_a_note(tmp_path, capsys):
    env = write(tmp_path, "completion Happens\ngoal AllClean: [room] !HoldsAt(Dirty(room),End).\n")
    code, _, err = run(capsys, "sequence", env, "Clean")
    # Kept, the completion would fix every Happens false and contradict the sequence (exit 2).
    assert code == 0
    assert f"{env}:8:1: note: `completion Happens` ignored" in err


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "action, message",
    [
        ("Lft", "action 2 'Lft', column 1: unknown event 'Lft' (events: Clean, Left, Right)"),
        ("Clean(1)", "action 2 'Clean(1)', column 1: 'Clean' takes 0 arguments, given 1"),
        ("Dirty(1)", "action 2 'Dirty(1)', column 1: 'Dirty' is a fluent, not an event"),
        ("Left Right", "action 2 'Left Right', column 6: unexpected 'Right'"),
    ],
)
def test_bad_actions(capsys, action, message):
    code, out, err = run(capsys, "sequence", VACUUM, "Left", action)
    assert code == 2
    assert out == ""
    assert message in err


def test_action_arguments_are_resolved(tmp_path):
    env = tmp_path / "pick.e"
    env.write_text(
        "load foundations/Root.e\nload foundations/EC.e\n"
        "sort agent\nsort object\nsort pos: integer\nrange pos 1 3\n"
        "agent Robot1\nobject Cup\nfluent Holding(agent,object)\n"
        "event PickUp(agent,object)\nevent Move(agent,pos)\n"
        "[agent,object,time] Initiates(PickUp(agent,object),Holding(agent,object),time).\n"
        "goal G: HoldsAt(Holding(Robot1,Cup),End).\n"
    )
    dom = load_domain(str(env))
    assert parse_action(dom, "PickUp(Robot1, Cup)", 1) == ("PickUp", "Robot1", "Cup")
    assert parse_action(dom, "Move(Robot1,2)", 1) == ("Move", "Robot1", 2)
    cases = {
        "PickUp(Robot1, Mug)": "action 3 'PickUp(Robot1, Mug)', column 16: undeclared constant",
        "PickUp(Cup, Robot1)": "column 8: argument 1 of 'PickUp' must be of sort 'agent'",
        "Move(Robot1,7)": "column 13: argument 2 of 'Move' must be of sort 'pos', got 7",
        "PickUp(agent, Cup)": "column 8: argument 1 of 'PickUp' is a variable 'agent'",
        "PickUp(Robot1)": "'PickUp' takes 2 arguments, given 1",
        "Cup": "'Cup' is a constant of sort 'object', not an event",
    }
    for text, message in cases.items():
        with pytest.raises(SeecerError) as info:
            parse_action(dom, text, 3)
        assert message in str(info.value), (text, str(info.value))
    assert verify_sequence(dom, ["PickUp(Robot1,Cup)"]).verdict is Verdict.SAFE
    assert verify_sequence(dom, ["Move(Robot1,1)"]).verdict is Verdict.UNSAFE


def test_undeclared_symbol_in_property_is_located(tmp_path, capsys):
    env = write(tmp_path, "safety S: [room,time] HoldsAt(Dusty(room),time).\n")
    code, _, err = run(capsys, "sequence", env, "Clean")
    assert code == 2
    assert f"{env}:8:31: undeclared function or fluent 'Dusty'" in err


def test_end_in_safety_property_is_located(tmp_path, capsys):
    env = write(tmp_path, "safety S: [room] !HoldsAt(Dirty(room),End).\n")
    code, _, err = run(capsys, "sequence", env, "Clean")
    assert code == 2
    assert f"{env}:8:39: 'End' (the last timepoint) may only be used in goal properties" in err


def test_unknown_only_name_is_a_warning(capsys):
    """A name of no property is a lint (issue 15, item 6): a warning, and the run
    goes on with every property (never fewer than asked for); the verdict's exit code."""
    code, out, err = run(capsys, "sequence", VACUUM, "Left", "--only", "Nope")
    assert code == 1
    assert err.splitlines()[0] == (
        "warning: --only: no property named 'Nope' (the environment has: AllClean, "
        "NoCleanWhenClean); checking every property"
    )
    assert "Unsafe: 1 of 2 properties can fail: AllClean" in out
    actions = ["Left", "Clean", "Right", "Clean"]
    code, out, err = run(
        capsys, "sequence", VACUUM, *actions, "--only", "Nope", "--only", "AllClean"
    )
    assert "'Nope' (the environment has: AllClean, NoCleanWhenClean); it is ignored" in err
    assert "  AllClean (goal): holds" in out and "NoCleanWhenClean" not in out


def test_no_properties_is_bad_input(tmp_path, capsys):
    env = write(tmp_path, "")
    code, _, err = run(capsys, "sequence", env, "Clean")
    assert code == 2
    assert "declares no properties" in err


def test_duplicate_property_names(tmp_path, capsys):
    env = write(
        tmp_path, "goal A: [room] !HoldsAt(Dirty(room),End).\ngoal A: HoldsAt(Dirty(1),0).\n"
    )
    code, _, err = run(capsys, "sequence", env, "Clean")
    assert code == 2
    assert f"{env}:9:1: property 'A' declared twice (first at {env}:8:1)" in err


def test_dec_subcommand_still_ignores_properties(capsys):
    code, out, err = run(capsys, "dec", ROOT / "examples" / "dec" / "robot_delivery.e")
    assert code == 0
    assert "model 1:" in out


def test_readme_outputs_are_real(capsys, monkeypatch):
    """The two `seecer sequence` runs shown in the README print exactly what is shown."""
    import re
    import shlex

    monkeypatch.chdir(ROOT)
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Action sequences: `seecer sequence`") :]
    blocks = re.findall(r"```\n\$ (seecer sequence [^\n]*)\n(.*?)```", section, re.S)
    assert len(blocks) == 2
    for command, shown in blocks:
        code, out, _ = run(capsys, *shlex.split(command)[1:])
        assert out == shown, command
        assert code == (0 if "--only" in command else 1)


def test_instances_without_variables(tmp_path, capsys):
    # A goal with no variables fails at End; a safety property without a time variable
    # has no timepoint; both are reported with an empty instance.
    env = write(
        tmp_path,
        "goal G: !HoldsAt(Dirty(1),End).\nsafety S: !HoldsAt(Dirty(2),0).\n"
        "safety T: [room,time] HoldsAt(Dirty(room),time) -> HoldsAt(Dirty(room),time+1).\n",
    )
    code, data = run_json(capsys, "sequence", env, "Clean", "Clean")
    assert code == 1
    by_name = {v["property"]: v for v in data["violations"]}
    assert by_name["S"] == {"property": "S", "kind": "safety", "instance": {}, "time": None}
    # G holds: Clean cleans every room, and nothing makes a room dirty again.
    assert "G" not in by_name
    # T fails when a dirty room is cleaned, at the first timepoint: time=0 (time+1 = 1).
    assert by_name["T"]["time"] == 0
    statuses = {p["name"]: p["status"] for p in data["properties"]}
    assert statuses == {"G": "holds", "S": "fails", "T": "fails"}


def test_goal_without_variables_fails_at_end(tmp_path, capsys):
    env = write(tmp_path, "goal G: HoldsAt(Dirty(1),End).\n")
    code, data = run_json(capsys, "sequence", env, "Clean", "Clean", "Clean")
    assert code == 1
    assert data["violations"] == [{"property": "G", "kind": "goal", "instance": {}, "time": 3}]


def test_evaluate_ground_formulas():
    from seecer.dec.cnf import mk_and, mk_or
    from seecer.verify.counterexample import evaluate

    g = mk_or([mk_and([1, -2]), 3])
    assert evaluate(g, {1}) is True
    assert evaluate(g, {1, 2}) is False
    assert evaluate(g, {2, 3}) is True
    assert evaluate(True, set()) is True and evaluate(False, {1}) is False
    assert evaluate(-4, set()) is True and evaluate(4, set()) is False
