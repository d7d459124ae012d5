"""The scaling sweep's instances (examples/supermarket/scaling/, written by make.py).

They are generated, never edited by hand: `make.py --check` must pass on the
committed tree. Every instance reads (`seecer check`), its scenario loads, and
its plan runs concretely through the real binding. Shelf Filling with 6 objects
is Unsafe: a concrete run (tests/plan_oracle.py, no symbolic executor) from the
deadlock state its header names ends with objects out of their rows.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from plan_oracle import ConcreteInterpreter, _fluent_text, _run_from

from seecer.cli import main as seecer
from seecer.dec.ir import format_value
from seecer.dec.reasoner import load_domain
from seecer.verify.binding import Binding, Mapper
from seecer.verify.plan import load_plan
from seecer.verify.sequence import Verdict

SCALING = Path(__file__).resolve().parents[1] / "examples" / "supermarket" / "scaling"
MAKE = SCALING / "make.py"
BINDING = str(SCALING / "binding.toml")
ARTICLES = ["Dove", "Heitmann", "Denkmit", "Milk", "Cereal", "Juice", "Coffee", "Tea", "Honey"]
ARTICLES += ["Soap"]
SHOPPING = [(f"shopping_demo_{n}.lisp", f"shopping_{n}.e", n) for n in range(2, 11)]
FILLING = [(f"shelf_filling_{n}.lisp", f"shelf_filling_{n}.e", n) for n in range(3, 7)]
FILLING_PROPS = ["NoError", "IntendedEffects", "NoCollision", "AllInAssignedRow"]


def make_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("scaling_make", MAKE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ---------------------------------------------------------------- generated, not edited


def test_make_check_passes_on_the_committed_tree() -> None:
    out = subprocess.run(
        [sys.executable, str(MAKE), "--check"], capture_output=True, text=True, timeout=60
    )
    assert (out.returncode, out.stderr, out.stdout) == (0, "", "")


def test_make_check_names_a_file_that_differs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = tmp_path / "scaling"
    shutil.copytree(SCALING, copy)
    (copy / "shelf_filling_6.lisp").write_text("; edited by hand\n")
    (copy / "shopping_10.e").unlink()
    make = make_module()
    monkeypatch.setattr(make, "HERE", copy)
    assert make.main(["--check"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == [
        f"make.py --check: {copy / 'shopping_10.e'} is missing",
        f"make.py --check: {copy / 'shelf_filling_6.lisp'} differs from what make.py writes",
        "run: python examples/supermarket/scaling/make.py",
    ]
    # without --check it writes them back, identical to the committed ones
    assert make.main([]) == 0
    for name in ("shelf_filling_6.lisp", "shopping_10.e"):
        assert (copy / name).read_text() == (SCALING / name).read_text()


def test_the_sweep_is_every_instance_and_nothing_else() -> None:
    names = {name for name, _ in make_module().instances()}
    expected = {f for plan, env, _ in SHOPPING + FILLING for f in (plan, env)}
    assert names == expected | {"binding.toml"}
    on_disk = {p.name for p in SCALING.iterdir() if p.suffix in (".lisp", ".e")}
    assert on_disk == expected


# ---------------------------------------------------------------- benchmarks/table1.py --sweep


def test_table1_sweeps_every_instance() -> None:
    from benchmarks.table1 import SWEEP, sweep_cases

    assert SWEEP == SHOPPING + FILLING
    assert [c[0] for c in sweep_cases(3)] == [
        "shopping_demo_2.lisp",
        "shopping_demo_3.lisp",
        "shelf_filling_3.lisp",
    ]
    assert sweep_cases(None) == SWEEP and sweep_cases(1) == []


def test_table1_sweep_only_with_max_objects_runs_just_the_small_instance() -> None:
    script = MAKE.parents[3] / "benchmarks" / "table1.py"
    cmd = [sys.executable, str(script), "--sweep-only", "--max-objects", "2", "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=True)
    rows = json.loads(out.stdout)
    assert [(r["plan"], r["objects"], r["verdict"], r["sweep"]) for r in rows] == [
        ("shopping_demo_2.lisp", 2, "safe", True)
    ]
    keys = {"plan", "objects", "jobs", "verdict", "paths", "time_s", "solver_calls", "merges"}
    assert set(rows[0]) == keys | {"sweep"}


# ---------------------------------------------------------------- every instance reads


@pytest.mark.parametrize("plan,env,n", SHOPPING + FILLING, ids=[c[0] for c in SHOPPING + FILLING])
def test_instance_reads_and_loads(
    plan: str, env: str, n: int, capsys: pytest.CaptureFixture[str]
) -> None:
    assert seecer(["check", str(SCALING / plan), "--entry", "main"]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert last.startswith("supported: ") and "0 errors, 0 warnings, 0 externals" in last
    dom = load_domain(str(SCALING / env))
    assert list(dom.domain("object")) == ARTICLES[:n]
    tables = [c for c in dom.domain("tablesection")]
    assert len(tables) == (max(4, n) if plan.startswith("shopping") else 4)


class DetectingWorld:
    """Answers detecting with the object's place; records every event (via the binding)."""

    def __init__(self, mapper: Mapper, at: dict[str, str]) -> None:
        self.mapper, self.at = mapper, at
        self.events: list[str] = []

    def perform(self, designator: dict) -> Any:
        event = self.mapper.event_for(designator, "test")
        self.events.append(format_value(event))
        if event[0] == "Detecting":
            return self.mapper.to_plan(self.at[event[1]])
        return None


SHELF = ["TopFarLeft", "MiddleLeft", "BottomRight", "TopFarRight", "MiddleFarLeft"]
SHELF += ["TopRight", "BottomFarLeft", "MiddleRight", "TopLeft", "BottomLeft"]


@pytest.mark.parametrize("plan,env,n", SHOPPING, ids=[c[0] for c in SHOPPING])
def test_shopping_demo_places_article_k_on_table_section_k(plan: str, env: str, n: int) -> None:
    """Through the real binding, the k-th placement (y = 0.2 + 0.15 k) is the k-th table
    section of the scenario: enough sections, and the binding names each one."""
    dom = load_domain(str(SCALING / env))
    mapper = Mapper(dom, Binding.load(BINDING))
    world = DetectingWorld(mapper, dict(zip(ARTICLES, SHELF, strict=False)))
    ConcreteInterpreter(load_plan(str(SCALING / plan)), world, mapper).run("main", [])
    placings = [e for e in world.events if e.startswith("Placing(")]
    targets = [e.rsplit(", ", 1)[1].rstrip(")") for e in placings]
    assert targets == ["Table" + chr(ord("A") + k) for k in range(n)]
    # detected articles come back reversed (push): the last one is carried first
    assert [e.split(", ")[1] for e in placings] == ARTICLES[:n][::-1]
    assert len(world.events) == 1 + n + 6 * n + sum(1 for p in SHELF[:n] if "Far" in p)


# ---------------------------------------------------------------- Shelf Filling, 6 objects

# The header of shelf_filling_6.lisp: the 5-object deadlock, Denkmit and Juice in their row.
DEADLOCK_6 = {
    "Dove": "MiddleLeft",
    "Heitmann": "TableD",
    "Denkmit": "BottomFarRight",
    "Milk": "MiddleFarLeft",
    "Cereal": "TopFarLeft",
    "Juice": "BottomRight",
}


def pinned_initial_state(env: Path, at: dict[str, str]) -> dict[str, bool]:
    """The one initial state with the objects at `at`, the robot at the central grasp
    pose with its torso low, nothing held or detected, ReturnVal Nowhere."""
    dom = load_domain(str(env))
    true = {f"At({o}, {p})" for o, p in at.items()}
    true |= {"RobotAt(GraspPoseCentral)", "Torso(Low)", "ReturnVal(Nowhere)"}
    fluents = [_fluent_text(f) for f in dom.domain("fluent") if f[0] not in dom.noninertial]
    assert true <= set(fluents)
    return {f: f in true for f in fluents}


def test_shelf_filling_6_deadlocks_from_the_header_state(tmp_path: Path) -> None:
    env = SCALING / "shelf_filling_6.e"
    header = (SCALING / "shelf_filling_6.lisp").read_text().split("(in-package")[0]
    flat = " ".join(header.replace(";;;", " ").split())
    assert "Expected: UNSAFE (AllInAssignedRow)" in flat
    for obj, place in DEADLOCK_6.items():  # "Dove MiddleLeft", "Milk (Top) MiddleFarLeft"
        assert re.search(rf"\b{obj} (\(\w+\) )?{place}\b", flat), (obj, place)
    program = load_plan(str(SCALING / "shelf_filling_6.lisp"))
    s0 = pinned_initial_state(env, DEADLOCK_6)
    run = _run_from(program, env, s0, BINDING, FILLING_PROPS, tmp_path)
    assert run.verdict is Verdict.UNSAFE
    assert run.failing == ["AllInAssignedRow"]  # no error, no collision: only the goal
    detect = ["Going(DetectionPose)", *(f"Detecting({o})" for o in DEADLOCK_6)]
    # Dove and Heitmann move into their rows (Denkmit and Juice are in theirs), onto the
    # sections Cereal and Milk would need; then those two wait for each other until
    # *max-rounds* runs out
    assert run.actions == [
        *detect,
        *("Going(GraspPoseCentral)", "MovingTorso(Medium)", "PickingUp(Left, Dove)"),
        *("Going(GraspPoseCentral)", "MovingTorso(High)", "Placing(Left, Dove, TopLeft)"),
        *("Going(TablePose)", "MovingTorso(Low)", "PickingUp(Left, Heitmann)"),
        *("Going(GraspPoseCentral)", "MovingTorso(Medium)"),
        "Placing(Left, Heitmann, MiddleLeft)",
    ]
    assert not any("Milk" in a or "Cereal" in a for a in run.actions[len(detect) :])
