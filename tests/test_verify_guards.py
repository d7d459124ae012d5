"""Plan verification must not say Safe, or prune a path, where it cannot know.

Each test is a small plan and environment built so that one shortcut of the
verifier, done wrong, changes the answer:

- a pure branch merged over a test that fails for one value keeps that failure:
  the merged run (default) and the split run (`--no-merge`) both report the
  error (neither says Safe);
- a choice whose only option not known false is not known true either is not
  taken as forced: it is checked, and here found infeasible (the path is pruned,
  not reported as an inconsistency);
- a search in which no path is feasible is Unknown ("no feasible path"), never
  Safe;
- with `--jobs`, a task cut by a limit (paths, timeout) makes the whole search
  incomplete: Unknown, never Safe (`parallel.merge`, and the bundled Shelf Filling
  mutant with `--jobs 2 --timeout 3`, which is really Unsafe); and a timeout far
  off does not cut the workers (their deadline lies ahead); `--jobs 0` counts the
  cores this process may use.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import main
from seecer.symex.search import Decision, Exploration, PathEnd, PathRecord
from seecer.verify import parallel
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"

HEADER = (
    "load foundations/Root.e\nload foundations/EC.e\n"
    "event Look\nevent Go(place)\nfluent ReturnVal(place)\nfluent At(place)\n"
    "[place,time] Initiates(Go(place),At(place),time).\n"
    "[place] !HoldsAt(At(place),0).\n"
)
ONE_VALUE = (
    "[place1,place2,time] HoldsAt(ReturnVal(place1),time) & "
    "HoldsAt(ReturnVal(place2),time) -> place1=place2.\n"
)


def _files(tmp_path: Path, env: str, plan: str) -> tuple[str, str]:
    e, p = tmp_path / "env.e", tmp_path / "plan.lisp"
    e.write_text(env)
    p.write_text(plan)
    return str(p), str(e)


def _verify(capsys, *args: str) -> tuple[int, dict, str]:
    code = main(["verify", *args, "--json"])
    captured = capsys.readouterr()
    out = captured.out.strip()
    return code, json.loads(out) if out else {}, captured.out + captured.err


# ---------------------------------------------------------------- a failing merged test

HEIGHT = "(defun height (p) (cond ((eq p :a) 1) ((eq p :b) 3)))\n"  # NIL for :c
MERGED = HEIGHT + (
    "(defun main ()\n"
    "  (let* ((?p (exe:perform (desig:a motion (type look))))\n"
    "         (?q (if (< (height ?p) 2) :a :b)))\n"
    "    (exe:perform (desig:an action (type go) (place ?q)))))\n"
)
SPLIT = HEIGHT + (
    "(defun main ()\n"
    "  (let ((?p (exe:perform (desig:a motion (type look)))))\n"
    "    (if (< (height ?p) 2)\n"
    "        (exe:perform (desig:an action (type go) (place :a)))\n"
    "        (exe:perform (desig:an action (type go) (place :b))))))\n"
)
THREE_PLACES = (
    "sort place\nplace A, B, C\n"
    + HEADER
    + ONE_VALUE
    + "[time] {place} HoldsAt(ReturnVal(place),time).\n"
    + "safety NeverC: [time] !HoldsAt(At(C),time).\n"
)


@pytest.mark.parametrize("plan", [MERGED, SPLIT], ids=["value-branch", "perform-branch"])
def test_a_test_that_fails_on_one_value_is_reported_merged_or_not(
    tmp_path: Path, capsys, plan: str
) -> None:
    """Look may return C, where (height ?p) is NIL and `<` signals an error: the
    plan can fail at run time, so the verifier must not say Safe, and merging the
    branch must not hide what the split run sees."""
    plan_path, env = _files(tmp_path, THREE_PLACES, plan)
    outcomes = []
    for flags in ([], ["--no-merge"]):
        code, data, text = _verify(capsys, plan_path, "--env", env, *flags)
        assert code != 0, flags
        assert data.get("verdict") != "safe", flags
        assert "not a number" in text, flags
        outcomes.append((code, data.get("verdict")))
    assert outcomes[0] == outcomes[1]


# ---------------------------------------------------------------- a choice left open

NEVER_B = (
    "sort place\nplace A, B\n"
    + HEADER
    + ONE_VALUE
    + "[time] !HoldsAt(ReturnVal(B),time).\n"  # Look returns A, or nothing
    + "safety NeverB: [time] !HoldsAt(At(B),time).\n"
)
OPEN_CHOICE = (
    "(defun main ()\n"
    "  (let ((?p (exe:perform (desig:a motion (type look)))))\n"
    "    (if (eq ?p :a)\n"
    "        (exe:perform (desig:an action (type go) (place :a)))\n"
    "        (exe:perform (desig:an action (type go) (place ?p))))))\n"
)


@pytest.mark.parametrize("flags", [[], ["--no-merge"]], ids=["merge", "no-merge"])
def test_the_last_open_option_is_not_forced(tmp_path: Path, capsys, flags) -> None:
    """On the else side ReturnVal(A) is known false, which leaves B, but B is not
    known true: it is infeasible (no model returns B). The side is pruned (one path,
    Safe); taking B as forced would go on with no model and end as an
    inconsistency."""
    plan, env = _files(tmp_path, NEVER_B, OPEN_CHOICE)
    code, data, _ = _verify(capsys, plan, "--env", env, *flags)
    assert (code, data["verdict"], data["paths"], data["infeasible_branches"]) == (
        0,
        "safe",
        1,
        1,
    )


# ---------------------------------------------------------------- no feasible path

NO_VALUE = (
    "sort place\nplace A, B\n"
    + HEADER
    + "[place,time] !HoldsAt(ReturnVal(place),time).\n"  # Look never returns a place
    + "safety NeverB: [time] !HoldsAt(At(B),time).\n"
)
LOOK_GO = (
    "(defun main ()\n"
    "  (let ((?p (exe:perform (desig:a motion (type look)))))\n"
    "    (exe:perform (desig:an action (type go) (place ?p)))))\n"
)


@pytest.mark.parametrize("flags", [[], ["--no-merge"]], ids=["merge", "no-merge"])
def test_no_feasible_path_is_unknown(tmp_path: Path, capsys, flags) -> None:
    plan, env = _files(tmp_path, NO_VALUE, LOOK_GO)
    code, data, _ = _verify(capsys, plan, "--env", env, *flags)
    assert (code, data["verdict"], data["paths"]) == (3, "unknown", 0)
    assert data["infeasible_branches"] == 1
    assert "no feasible path" in data["reasons"]


# ---------------------------------------------------------------- --jobs and limits


def _record(end: PathEnd, *chosen: int) -> PathRecord:
    return PathRecord(end, [Decision("d", 2, c) for c in chosen])


@pytest.mark.parametrize("cut", [0, 1])
def test_merge_keeps_a_task_cut_by_a_limit_incomplete(cut: int) -> None:
    """Two tasks; the one at index `cut` ended incomplete with no violation: the
    merged search is incomplete with its reason, and stops there (as one process
    would have stopped at the limit)."""
    top = Exploration(tasks=[(0, [0]), (0, [1])])
    parts = [
        Exploration(records=[_record(PathEnd.DONE, i, 0), _record(PathEnd.DONE, i, 1)])
        for i in range(2)
    ]
    parts[cut].complete = False
    parts[cut].stop_reason = "timeout after 3 s"
    used: list[int] = []
    merged = parallel.merge(top, parts, lambda r: r.end is PathEnd.VIOLATED, used)
    assert not merged.complete
    assert merged.stop_reason == "timeout after 3 s"
    assert used == list(range(cut + 1))
    assert merged.paths == 2 * (cut + 1)


def test_jobs_with_a_task_at_the_path_limit_is_unknown() -> None:
    """split_at=0: the whole tree (4 paths, the vacuum plan's branches split, not
    merged) is one task, which stops at --max-paths 2.
    The merged count is not above the limit, so only the task's own
    incompleteness can make the answer Unknown."""
    from test_verify import _run

    one = _run(VAC / "vacuum.lisp", VAC / "vacuum_plan.e", max_paths=2, merge_assignments=False)
    two = _run(
        VAC / "vacuum.lisp",
        VAC / "vacuum_plan.e",
        max_paths=2,
        jobs=2,
        split_at=0,
        merge_assignments=False,
    )
    for result in (one, two):
        assert result.verdict is Verdict.UNKNOWN
        assert not result.exploration.complete
        assert "path limit reached (2 paths)" in result.reasons
    assert two.paths == one.paths == 2


def test_shelf_filling_mod1_with_jobs_and_a_timeout_is_never_safe(capsys) -> None:
    """Really Unsafe; with a 3 s timeout on two processes the search may be cut
    anywhere (in the top or in a task): Unsafe or Unknown, never Safe."""
    code, data, _ = _verify(
        capsys,
        str(SUPER / "shelf_filling_mod1.lisp"),
        "--env",
        str(SUPER / "shelf_filling.e"),
        "--jobs",
        "2",
        "--timeout",
        "3",
    )
    assert (code, data["verdict"]) in ((1, "unsafe"), (3, "unknown"))


def test_jobs_with_a_timeout_far_off_is_complete() -> None:
    """The workers' shared deadline lies ahead of now: with a timeout no run comes
    near, --jobs 2 gives the complete answer (Safe, all 4 paths)."""
    from test_verify import _run

    result = _run(
        VAC / "vacuum.lisp",
        VAC / "vacuum_plan.e",
        jobs=2,
        split_at=0,
        timeout=3600,
        merge_assignments=False,
    )
    assert (result.verdict, result.paths, result.exploration.complete) == (Verdict.SAFE, 4, True)
    assert result.reasons == []


def test_deadline_after() -> None:
    import time

    before = time.perf_counter()
    deadline = parallel.deadline_after(60)
    assert deadline is not None and before + 60 <= deadline <= time.perf_counter() + 60
    assert parallel.deadline_after(None) is None


def test_default_jobs_follows_this_process_cpu_affinity() -> None:
    """--jobs 0 means one worker per core this process may run on (not the machine's)."""
    import os
    import subprocess
    import sys

    if not hasattr(os, "sched_setaffinity"):
        pytest.skip("no CPU affinity on this platform")
    code = (
        "import os\nfrom seecer.verify.parallel import default_jobs\n"
        "os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})\nprint(default_jobs())\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "1"


T0_ENV = """\
load foundations/Root.e
load foundations/EC.e
fluent Bad
event Go
HoldsAt(Bad,0).
safety NeverBad: [time] !HoldsAt(Bad,time).
"""


@pytest.mark.parametrize("flags", [[], ["--jobs", "2"], ["--no-merge"]])
def test_a_safety_property_failing_at_timepoint_0_is_one_counterexample(
    tmp_path: Path, capsys, flags: list[str]
) -> None:
    """Whatever the plan does, the environment's initial state already breaks the
    property: Unsafe with a counterexample at timepoint 0 and no action (this was an
    internal error, exit 70)."""
    go = "(defun main () (exe:perform (desig:an action (type go))))"
    plan, env = _files(tmp_path, T0_ENV, go)
    code, data, err = _verify(capsys, plan, "--env", env, *flags)
    assert (code, data["verdict"]) == (1, "unsafe"), err
    (cx,) = data["counterexamples"]
    assert cx["violations"] == [
        {"property": "NeverBad", "kind": "safety", "instance": {"time": 0}, "time": 0}
    ]
    assert cx["actions"] == {} and cx["initial_state"] == ["Bad()"]
    assert data["paths"] == 1
