"""The differential oracle (tests/plan_oracle.py) against `seecer verify` on the six
supermarket plans, on reduced instances.

The full instances are too open for the oracle, which runs the plan concretely from
every initial state.  Each instance here is generated in tmp_path from the real files:
the plan text with fewer objects (by substitution, checked to have happened) and an
environment that loads the real supermarket.e / shelf_filling.e and pins part of the
initial state.  Verdicts come from the environment and the plan only.

Instances (the torso pinned Low in all):
  shop1  one article (Dove) somewhere on the middle row, the robot at DetectionPose or
         GraspPoseCentral: 8 initial states; every arm/grasp-pose branch of the plan
         (y = 1.1, 0.4, -0.4, -1.1) and both start poses (for mutant 2) occur.
  shop3  the 3-article scaling instance: Dove on TopFarLeft, Heitmann on BottomFarRight,
         Denkmit on MiddleFarLeft or MiddleRight, the robot at DetectionPose: 2 initial
         states; the articles take the far-left, far-right and (Denkmit) far-left or
         central branches, each a merged `when` with a padded timepoint on the other side.
  fill2  Dove (Top) on TableB, MiddleFarLeft or TopLeft, Heitmann (Middle) on
         TopFarLeft: 3 initial states; Heitmann occupies the first top section, so
         mutant 2 (which forgets the occupied places) collides.
  fill3  all three objects: Heitmann on TopFarLeft, Denkmit on TopLeft (both top-left
         sections taken), Dove on MiddleFarLeft or MiddleRight: 2 initial states; from
         MiddleFarLeft Dove must wait for the others to leave (mutant 1 drops it).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import pytest
from plan_oracle import OracleRun, oracle

from seecer.cli import main
from seecer.verify.sequence import Verdict

SUPER = Path(__file__).resolve().parents[1] / "examples" / "supermarket"
BINDING = SUPER / "binding.toml"

T = TypeVar("T")

PIN_TORSO = "HoldsAt(Torso(Low),0).\n"


def substitute(text: str, old: str, new: str) -> str:
    """Replace the one occurrence of OLD in TEXT by NEW (it must be there exactly once)."""
    assert text.count(old) == 1, f"expected exactly one {old!r}"
    return text.replace(old, new)


def load_line(text: str, name: str) -> str:
    """TEXT with its `load NAME` pointing at the real file in examples/supermarket."""
    return substitute(text, f"load {name}\n", f"load {SUPER / name}\n")


# ------------------------------------------------------------------ reduced plans


def one_article(text: str) -> str:
    """A Shopping Demo plan carrying only Dove."""
    return substitute(
        text,
        "(defparameter *articles* '(:dove :heitmann))",
        "(defparameter *articles* '(:dove))",
    )


def two_objects(text: str) -> str:
    """A Shelf Filling plan for Dove (Top) and Heitmann (Middle) only."""
    text = substitute(
        text,
        "(defparameter *objects* '(:dove :heitmann :denkmit))",
        "(defparameter *objects* '(:dove :heitmann))",
    )
    return substitute(
        text,
        "(defparameter *assigned-rows* '((:dove :top) (:heitmann :middle) (:denkmit :bottom)))",
        "(defparameter *assigned-rows* '((:dove :top) (:heitmann :middle)))",
    )


def unchanged(text: str) -> str:
    """The plan as it is (the instance is reduced by the environment alone)."""
    return text


# ------------------------------------------------------------------ reduced environments


def shop1_env() -> str:
    """shopping.e with Dove only, on the middle row; the robot at one of two poses."""
    text = load_line((SUPER / "shopping.e").read_text(), "supermarket.e")
    text = substitute(text, "object Dove, Heitmann\n", "object Dove\n")
    return text + (
        "[place] HoldsAt(At(Dove,place),0) -> InRow(place,Middle).\n"
        "[robotpose] HoldsAt(RobotAt(robotpose),0) ->\n"
        "  robotpose=DetectionPose | robotpose=GraspPoseCentral.\n" + PIN_TORSO
    )


def shop3_env() -> str:
    """scaling/shopping_3.e with two articles pinned and Denkmit on the middle row."""
    text = (SUPER / "scaling" / "shopping_3.e").read_text()
    text = substitute(text, "load ../supermarket.e\n", f"load {SUPER / 'supermarket.e'}\n")
    return text + (
        "HoldsAt(At(Dove,TopFarLeft),0).\n"
        "HoldsAt(At(Heitmann,BottomFarRight),0).\n"
        "[place] HoldsAt(At(Denkmit,place),0) -> place=MiddleFarLeft | place=MiddleRight.\n"
        "HoldsAt(RobotAt(DetectionPose),0).\n" + PIN_TORSO
    )


def fill2_env() -> str:
    """shelf_filling.e without Denkmit; Heitmann on TopFarLeft, Dove on one of three."""
    text = load_line((SUPER / "shelf_filling.e").read_text(), "supermarket.e")
    text = substitute(text, "object Dove, Heitmann, Denkmit\n", "object Dove, Heitmann\n")
    text = substitute(text, "AssignedRow(Denkmit,Bottom).\n", "")
    return text + (
        "HoldsAt(At(Heitmann,TopFarLeft),0).\n"
        "[place] HoldsAt(At(Dove,place),0) ->\n"
        "  place=TableB | place=MiddleFarLeft | place=TopLeft.\n"
        "HoldsAt(RobotAt(GraspPoseCentral),0).\n" + PIN_TORSO
    )


def fill3_env() -> str:
    """shelf_filling.e with both top-left sections taken and Dove on the middle row."""
    return (
        f"load {SUPER / 'shelf_filling.e'}\n"
        "HoldsAt(At(Heitmann,TopFarLeft),0).\n"
        "HoldsAt(At(Denkmit,TopLeft),0).\n"
        "[place] HoldsAt(At(Dove,place),0) -> place=MiddleFarLeft | place=MiddleRight.\n"
        "HoldsAt(RobotAt(GraspPoseCentral),0).\n" + PIN_TORSO
    )


@dataclass(frozen=True)
class Instance:
    """A reduced instance: how to reduce the plan, the environment, its initial states."""

    reduce_plan: Callable[[str], str]
    env: Callable[[], str]
    states: int


INSTANCES = {
    "shop1": Instance(one_article, shop1_env, 8),
    "shop3": Instance(unchanged, shop3_env, 2),
    "fill2": Instance(two_objects, fill2_env, 3),
    "fill3": Instance(unchanged, fill3_env, 2),
}

# plan, instance, expected verdict, property the mutation breaks, failing initial states
CASES = [
    ("shopping_demo.lisp", "shop1", Verdict.SAFE, None, 0),
    # y <= 0.8 takes the left grasp pose: only Dove on MiddleFarRight is picked up.
    ("shopping_demo_mod1.lisp", "shop1", Verdict.UNSAFE, "NoError", 6),
    # detects from where the robot starts: wrong unless that is the detection pose.
    ("shopping_demo_mod2.lisp", "shop1", Verdict.UNSAFE, "NoError", 4),
    ("scaling/shopping_demo_3.lisp", "shop3", Verdict.SAFE, None, 0),
    ("shelf_filling.lisp", "fill2", Verdict.SAFE, None, 0),
    # puts Dove onto Heitmann unless Dove already stands in its row (TopLeft).
    ("shelf_filling_mod2.lisp", "fill2", Verdict.UNSAFE, "NoCollision", 2),
    ("shelf_filling.lisp", "fill3", Verdict.SAFE, None, 0),
    # drops Dove on MiddleFarLeft (no free top-left section yet).
    ("shelf_filling_mod1.lisp", "fill3", Verdict.UNSAFE, "AllInAssignedRow", 1),
]


def build(tmp_path: Path, plan: str, name: str) -> tuple[Path, Path]:
    """Write the reduced plan and environment (with binding.toml beside them)."""
    inst = INSTANCES[name]
    plan_path = tmp_path / Path(plan).name
    plan_path.write_text(inst.reduce_plan((SUPER / plan).read_text()))
    env_path = tmp_path / f"{name}.e"
    env_path.write_text(inst.env())
    shutil.copy(BINDING, tmp_path / "binding.toml")
    return plan_path, env_path


def verify_json(capsys: pytest.CaptureFixture[str], plan: Path, env: Path) -> tuple[int, dict]:
    """`seecer verify PLAN --env ENV --json`: the exit code and the parsed report."""
    capsys.readouterr()
    code = main(["verify", str(plan), "--env", str(env), "--binding", str(BINDING), "--json"])
    return code, json.loads(capsys.readouterr().out)


def in_fresh_thread(fn: Callable[[], T]) -> T:
    """FN() in a new thread, whose Python stack starts empty.

    CPython 3.11 frees and reallocates a data-stack chunk on every call that crosses
    a chunk boundary (python/cpython#142183); at pytest's stack depth the oracle's
    grounding recursion sits on one and spends a third of its time in mmap/munmap.
    """
    with ThreadPoolExecutor(max_workers=1) as pool:
        return pool.submit(fn).result()


def describe(runs: list[OracleRun]) -> str:
    """The concrete runs, one a line, for assertion messages."""
    return "\n".join(
        f"{r.verdict.name} {sorted(r.initial)} failing={r.failing} actions={r.actions}"
        for r in runs
    )


@pytest.mark.parametrize(
    "plan,name,expected,prop,failing_states",
    CASES,
    ids=[f"{c[0]}-{c[1]}" for c in CASES],
)
def test_oracle_agrees_on_reduced_instance(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    plan: str,
    name: str,
    expected: Verdict,
    prop: str | None,
    failing_states: int,
) -> None:
    plan_path, env_path = build(tmp_path, plan, name)
    runs = in_fresh_thread(lambda: oracle(plan_path, env_path, str(BINDING)))
    trace = describe(runs)
    assert len(runs) == INSTANCES[name].states, trace
    assert all(r.verdict in (Verdict.SAFE, Verdict.UNSAFE) for r in runs), trace
    unsafe = [r for r in runs if r.verdict is Verdict.UNSAFE]

    code, data = verify_json(capsys, plan_path, env_path)
    seecer_unsafe = data["verdict"] == "unsafe"
    # The differential check first, so a disagreement is reported as such.
    assert seecer_unsafe == bool(unsafe), f"seecer: {data['verdict']}; oracle:\n{trace}"
    assert data["verdict"] == expected.label
    assert code == {Verdict.SAFE: 0, Verdict.UNSAFE: 1}[expected]
    assert len(unsafe) == failing_states, trace
    if expected is Verdict.SAFE:
        assert data["counterexample"] is None
        return

    # The symbolic counterexample is a concrete failing run: same initial state, its
    # actions a prefix of the concrete ones (it stops at the first violation), and
    # every property it names fails concretely too.
    cx = data["counterexample"]
    init = frozenset(cx["initial_state"])
    same = [r for r in runs if r.initial == init]
    assert len(same) == 1, f"{sorted(init)} is not one of the initial states:\n{trace}"
    run = same[0]
    assert run.verdict is Verdict.UNSAFE, trace
    actions = [a for t in sorted(cx["actions"], key=int) for a in cx["actions"][t]]
    assert run.actions[: len(actions)] == actions, trace
    names = {v["property"] for v in cx["violations"]}
    assert names and names <= set(run.failing), trace
    assert prop in names, names
