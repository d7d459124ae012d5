"""`seecer verify` goes on until every property that can fail has a counterexample
(issue 15 item 2); `--first` stops at the first one.

A small world written for these tests: Spray makes it wet, Heat makes it hot,
Steam does both, Mix does one of them (which one depends on a fluent nothing
fixes), Chill makes it cold, Sense reports the Button fluent and Probe the Knob.
The expected statuses, counterexamples and path counts are worked out by hand
from the world (see each plan), and the same answer is required of one process,
of `--jobs 2`, with `--no-merge`, and of the split search (`split_at`) where a
task checks a property the one-process search no longer checks there. The plans'
branches perform in each side: merging those (the default) would make each plan
one path, so these tests merge only values (`--no-merge-assignments`) and keep
the paths they are about."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import main
from seecer.dec.reasoner import load_domain
from seecer.verify.parallel import can_fork
from seecer.verify.plan import PlanOptions, verify_plan

ROOT = Path(__file__).resolve().parents[1]

WORLD = f"""\
load {ROOT}/src/seecer/dec/foundations/Root.e
load {ROOT}/src/seecer/dec/foundations/EC.e

fluent Button()
fluent Knob()
fluent Wet()
fluent Hot()
fluent Cold()
fluent ReturnVal()

event Sense
event Spray
event Heat
event Steam
event Mix
event Probe
event Chill

[time] HoldsAt(Button(),time) -> Initiates(Sense,ReturnVal(),time).
[time] !HoldsAt(Button(),time) -> Terminates(Sense,ReturnVal(),time).
[time] HoldsAt(Knob(),time) -> Initiates(Probe,ReturnVal(),time).
[time] !HoldsAt(Knob(),time) -> Terminates(Probe,ReturnVal(),time).
[time] Initiates(Chill,Cold(),time).
[time] Initiates(Spray,Wet(),time).
[time] Initiates(Heat,Hot(),time).
[time] Initiates(Steam,Wet(),time).
[time] Initiates(Steam,Hot(),time).
[time] HoldsAt(Button(),time) -> Initiates(Mix,Wet(),time).
[time] !HoldsAt(Button(),time) -> Initiates(Mix,Hot(),time).

!HoldsAt(Wet(),0).
!HoldsAt(Hot(),0).
!HoldsAt(Cold(),0).

safety NeverWet: [time] !HoldsAt(Wet(),time).
safety NeverHot: [time] !HoldsAt(Hot(),time).
safety NeverCold: [time] !HoldsAt(Cold(),time).
"""


def perform(kind: str) -> str:
    return f"(exe:perform (desig:an action (type {kind})))"


PLANS = {
    # Two paths: Button true sprays (NeverWet fails at 2); Button false sprays
    # and heats (NeverWet is known to fail by then; NeverHot fails at 3).
    "apart": f"(defun main () (if {perform('sense')} {perform('spray')} "
    f"(progn {perform('spray')} {perform('heat')})))",
    # One path: NeverWet fails at 1; past it, NeverHot fails at 2.
    "along": f"(defun main () {perform('spray')} {perform('heat')})",
    # One path, one timepoint, one model violating both.
    "together": f"(defun main () {perform('steam')})",
    # One path, one timepoint: NeverWet and NeverHot each fail at 1, but in
    # different models (Button true or false): the check that found one must be
    # made again for the other.
    "mix": f"(defun main () {perform('mix')})",
    "mix-then-heat": f"(defun main () {perform('mix')} {perform('sense')})",
    # Four paths (Button, Knob): (t, t) sprays: NeverWet at 3; (t, f) heats:
    # NeverHot at 3; (f, t) sprays (NeverWet known); (f, f) sprays and chills:
    # NeverCold at 4. Split below the first branching, the task of Button false
    # checks NeverWet and stops (f, t) there, before it reaches (f, f).
    "deep": f"(defun main () (if {perform('sense')} "
    f"(if {perform('probe')} {perform('spray')} {perform('heat')}) "
    f"(if {perform('probe')} {perform('spray')} (progn {perform('spray')} {perform('chill')}))))",
    "safe": f"(defun main () (when {perform('sense')} {perform('sense')}))",
}

OTHERS_HOLD = {"NeverCold": "holds", "NoRuntimeError": "holds", "NoUncaughtFailure": "holds"}
EXPECTED = {
    # plan: (paths, [(violations as (property, time), actions)], statuses)
    "apart": (
        2,
        [
            ([("NeverWet", 2)], {"0": ["Sense()"], "1": ["Spray()"]}, ["ReturnVal at 1: true"]),
            (
                [("NeverHot", 3)],
                {"0": ["Sense()"], "1": ["Spray()"], "2": ["Heat()"]},
                ["ReturnVal at 1: false"],
            ),
        ],
        {"NeverWet": "fails", "NeverHot": "fails", **OTHERS_HOLD},
    ),
    "along": (
        1,
        [
            ([("NeverWet", 1)], {"0": ["Spray()"]}, []),
            ([("NeverHot", 2)], {"0": ["Spray()"], "1": ["Heat()"]}, []),
        ],
        {"NeverWet": "fails", "NeverHot": "fails", **OTHERS_HOLD},
    ),
    "together": (
        1,
        [([("NeverWet", 1), ("NeverHot", 1)], {"0": ["Steam()"]}, [])],
        {"NeverWet": "fails", "NeverHot": "fails", **OTHERS_HOLD},
    ),
    "deep": (
        4,
        [
            (
                [("NeverWet", 3)],
                {"0": ["Sense()"], "1": ["Probe()"], "2": ["Spray()"]},
                ["ReturnVal at 1: true", "ReturnVal at 2: true"],
            ),
            (
                [("NeverHot", 3)],
                {"0": ["Sense()"], "1": ["Probe()"], "2": ["Heat()"]},
                ["ReturnVal at 1: true", "ReturnVal at 2: false"],
            ),
            (
                [("NeverCold", 4)],
                {"0": ["Sense()"], "1": ["Probe()"], "2": ["Spray()"], "3": ["Chill()"]},
                ["ReturnVal at 1: false", "ReturnVal at 2: false"],
            ),
        ],
        {
            "NeverWet": "fails",
            "NeverHot": "fails",
            "NeverCold": "fails",
            "NoRuntimeError": "holds",
            "NoUncaughtFailure": "holds",
        },
    ),
    "safe": (2, [], {"NeverWet": "holds", "NeverHot": "holds", **OTHERS_HOLD}),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("allprops")
    (d / "world.e").write_text(WORLD)
    out = {"world": d / "world.e"}
    for name, text in PLANS.items():
        out[name] = d / f"{name}.lisp"
        out[name].write_text(text + "\n")
    return out


def verify_json(capsys, files, plan: str, *flags: str) -> tuple[int, dict]:
    args = [str(files[plan]), "--env", str(files["world"]), "--json", *flags]
    code = main(["verify", *args, "--no-merge-assignments"])
    return code, json.loads(capsys.readouterr().out)


def summary(data: dict) -> tuple:
    cxs = [
        (
            [(v["property"], v["time"]) for v in c["violations"]],
            c["actions"],
            [p["outcome"] for p in c["path"]],
        )
        for c in data["counterexamples"]
    ]
    return data["paths"], cxs, {p["name"]: p["status"] for p in data["properties"]}


FLAGS = [(), ("--no-merge",), ("--jobs", "2"), ("--jobs", "2", "--no-merge")]


@pytest.mark.parametrize("flags", FLAGS, ids=" ".join)
@pytest.mark.parametrize("plan", sorted(EXPECTED))
def test_every_failing_property_has_a_counterexample(capsys, files, plan, flags) -> None:
    code, data = verify_json(capsys, files, plan, *flags)
    paths, cxs, statuses = EXPECTED[plan]
    assert code == (1 if cxs else 0)
    assert data["verdict"] == ("unsafe" if cxs else "safe")
    assert summary(data) == (paths, cxs, statuses)


@pytest.mark.parametrize("split_at", [0, 1, 2])
@pytest.mark.parametrize("merge", [True, False])
@pytest.mark.parametrize("plan", sorted(EXPECTED))
def test_split_search_gives_the_same_answer(files, plan, split_at, merge) -> None:
    """Split at every branching, the second task checks NeverWet again (the top had
    not found it failing yet) and stops its path there: the merge must see that the
    one-process search went on along that path."""
    if not can_fork():
        pytest.skip("no fork")
    options = PlanOptions(jobs=2, split_at=split_at, merge=merge, merge_assignments=False)
    result = verify_plan(str(files[plan]), load_domain(str(files["world"])), None, options)
    paths, cxs, statuses = EXPECTED[plan]
    got = [
        (
            [(v.property, v.time) for v in cx.counterexample.violations],
            {str(t): a for t, a in sorted(cx.actions.items())},
            [p.what for p in cx.path],
        )
        for cx in result.counterexamples
    ]
    assert (result.paths, got) == (paths, cxs)
    assert result.searched_all


@pytest.mark.parametrize("plan", ["mix", "mix-then-heat"])
def test_a_check_that_found_one_property_is_made_again_for_the_others(capsys, files, plan) -> None:
    code, data = verify_json(capsys, files, plan)
    assert code == 1
    _paths, cxs, statuses = summary(data)
    assert statuses == {"NeverWet": "fails", "NeverHot": "fails", **OTHERS_HOLD}
    found = sorted(v for c in cxs for v in c[0])
    assert found == [("NeverHot", 1), ("NeverWet", 1)]  # one counterexample each
    # Button decides which one a model shows.
    for c in data["counterexamples"]:
        (v,) = c["violations"]
        button = "Button()" in c["initial_state"]
        assert v["property"] == ("NeverWet" if button else "NeverHot")


@pytest.mark.parametrize("plan", ["apart", "along"])
def test_first_stops_at_the_first_counterexample(capsys, files, plan) -> None:
    code, data = verify_json(capsys, files, plan, "--first")
    assert code == 1
    paths, cxs, _ = EXPECTED[plan]
    assert summary(data) == (
        1,
        cxs[:1],
        {
            "NeverWet": "fails",
            "NeverHot": "unknown",
            "NeverCold": "unknown",
            "NoRuntimeError": "unknown",
            "NoUncaughtFailure": "unknown",
        },
    )


def test_first_with_one_model_violating_both(capsys, files) -> None:
    code, data = verify_json(capsys, files, "together", "--first")
    _, cxs, statuses = summary(data)
    assert code == 1 and cxs == EXPECTED["together"][1]
    assert statuses["NeverHot"] == "fails" and statuses["NeverCold"] == "unknown"


def test_all_keeps_its_meaning(capsys, files) -> None:
    """--all: every path stops at its violation, so NeverHot is not reached and
    nothing else is claimed to hold."""
    code, data = verify_json(capsys, files, "apart", "--all")
    paths, cxs, statuses = summary(data)
    assert code == 1 and paths == 2
    assert [c[0] for c in cxs] == [[("NeverWet", 2)], [("NeverWet", 2)]]
    assert set(statuses.values()) == {"fails", "unknown"}
    assert statuses["NeverWet"] == "fails"


def test_a_limit_never_lets_a_property_hold(capsys, files) -> None:
    """The path limit stops the search before the second path: NeverHot has no
    counterexample but is not shown to hold."""
    code, data = verify_json(capsys, files, "apart", "--max-paths", "1")
    _paths, cxs, statuses = summary(data)
    assert code == 1 and len(cxs) == 1
    assert statuses["NeverWet"] == "fails"
    assert {statuses[n] for n in ("NeverHot", "NeverCold", "NoRuntimeError")} == {"unknown"}


def test_text_report_shows_one_counterexample_per_failing_property(capsys, files) -> None:
    code = main(["verify", str(files["apart"]), "--env", str(files["world"])])
    out = capsys.readouterr().out
    assert code == 1
    assert "a property can fail: NeverHot, NeverWet" in out
    assert "counterexample 1:" in out and "counterexample 2:" in out
    assert "counterexample 3:" not in out


@pytest.mark.parametrize("plan", sorted(EXPECTED))
def test_merging_what_performs_keeps_every_status(capsys, files, plan) -> None:
    """The default, which merges the plans' branches into fewer paths: the same
    status of every property and the same failing properties."""
    code = main(["verify", str(files[plan]), "--env", str(files["world"]), "--json"])
    paths, cxs, statuses = summary(json.loads(capsys.readouterr().out))
    want_paths, want_cxs, want_statuses = EXPECTED[plan]
    assert code == (1 if want_cxs else 0)
    assert statuses == want_statuses
    assert paths <= want_paths
    assert {p for c in cxs for p, _ in c[0]} == {p for c in want_cxs for p, _ in c[0]}
