"""The supermarket environment (examples/supermarket/supermarket.e and its scenarios).

Model finding with the DEC reasoner checks the scenario files and a few facts of the world;
`verify_sequence` (what `seecer sequence` runs) checks hand-made action sequences that
correspond to correct and wrong plan executions.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.cli import main
from seecer.dec.reasoner import load_domain
from seecer.dec.reasoner import run as find_models
from seecer.verify.sequence import Verdict, verify_sequence

HERE = Path(__file__).resolve().parent
SUPERMARKET = HERE.parent / "examples" / "supermarket"
SCENARIOS = sorted(p.name for p in SUPERMARKET.glob("*.e") if p.name != "supermarket.e")
SCENARIOS += sorted(f"{p.parent.name}/{p.name}" for p in SUPERMARKET.glob("*/*.e"))

SHOPPING_PROPS = ["NoError", "IntendedEffects", "NoCollision", "AllOnTable"]
FILLING_PROPS = ["NoError", "IntendedEffects", "NoCollision", "AllInAssignedRow"]


def scenario(tmp_path: Path, base: str, *lines: str) -> str:
    """A file that loads a scenario and adds sentences (e.g. a fixed initial state)."""
    path = tmp_path / f"test_{base.replace('/', '_')}"
    text = f"load {SUPERMARKET / base}\n" + "".join(line + "\n" for line in lines)
    path.write_text(text)
    return str(path)


def count_models(tmp_path: Path, base: str, horizon: int, *lines: str, limit: int = 1) -> int:
    path = scenario(tmp_path, base, f"range time 0 {horizon}", "completion Happens", *lines)
    return find_models(load_domain(path), max_models=limit, explain=False).count


def check(path: str, actions: list[str], only: list[str] | None = None):
    result = verify_sequence(load_domain(path), actions, only=only)
    failing = sorted(p.name for p in result.properties if p.status == "fails")
    return result.verdict, failing


# ---------------------------------------------------------------- model finding


def test_scenarios_exist() -> None:
    assert {"shopping.e", "shelf_filling.e"} <= set(SCENARIOS)


@pytest.mark.parametrize("base", SCENARIOS)
def test_scenario_has_models(tmp_path: Path, base: str) -> None:
    assert count_models(tmp_path, base, 1) == 1


def test_seecer_dec_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = scenario(tmp_path, "shopping.e", "range time 0 1")
    assert main(["dec", path, "--models", "1"]) == 0
    assert "1 model" in capsys.readouterr().out


DETECT = ["Happens(Going(DetectionPose),0).", "Happens(Detecting(Dove),1)."]


def test_detecting_returns_the_place(tmp_path: Path) -> None:
    fact = "HoldsAt(At(Dove,MiddleFarRight),0)."
    assert count_models(tmp_path, "shopping.e", 2, fact, *DETECT) == 1
    # in every model ReturnVal names Dove's place, Dove is detected, and there is no error
    for negated in (
        "!HoldsAt(ReturnVal(MiddleFarRight),2).",
        "!HoldsAt(Detected(Dove),2).",
        "HoldsAt(Error(),2).",
        "HoldsAt(ReturnVal(Nowhere),2).",
    ):
        assert count_models(tmp_path, "shopping.e", 2, fact, *DETECT, negated) == 0, negated


def test_detecting_returns_exactly_one_value(tmp_path: Path) -> None:
    # wherever Dove is (open initial state), ReturnVal at 2 is its place, and only that
    wrong = "{place} HoldsAt(At(Dove,place),0) & !HoldsAt(ReturnVal(place),2)."
    two = (
        "{location1,location2} location1!=location2 & "
        "HoldsAt(ReturnVal(location1),2) & HoldsAt(ReturnVal(location2),2)."
    )
    assert count_models(tmp_path, "shopping.e", 2, *DETECT, wrong) == 0
    assert count_models(tmp_path, "shopping.e", 2, *DETECT, two) == 0


def test_detecting_from_the_grasp_pose_sees_nothing(tmp_path: Path) -> None:
    lines = ["HoldsAt(RobotAt(GraspPoseCentral),0).", "Happens(Detecting(Dove),0)."]
    assert count_models(tmp_path, "shopping.e", 1, *lines) == 1
    for negated in (
        "!HoldsAt(ReturnVal(Nowhere),1).",
        "!HoldsAt(Error(),1).",
        "HoldsAt(Detected(Dove),1).",
    ):
        assert count_models(tmp_path, "shopping.e", 1, *lines, negated) == 0, negated


def test_shopping_objects_start_on_the_shelf(tmp_path: Path) -> None:
    assert count_models(tmp_path, "shopping.e", 0, "HoldsAt(At(Dove,TableA),0).") == 0
    assert count_models(tmp_path, "shelf_filling.e", 0, "HoldsAt(At(Dove,TableA),0).") == 1


def test_initial_state_is_consistent(tmp_path: Path) -> None:
    # two objects never start at one place; the robot is at one pose
    same = "HoldsAt(At(Dove,TopLeft),0). HoldsAt(At(Heitmann,TopLeft),0)."
    assert count_models(tmp_path, "shopping.e", 0, same) == 0
    poses = "HoldsAt(RobotAt(TablePose),0). HoldsAt(RobotAt(DetectionPose),0)."
    assert count_models(tmp_path, "shopping.e", 0, poses) == 0


# ---------------------------------------------------------------- seecer sequence

DOVE_MIDDLE_LEFT = "HoldsAt(At(Dove,MiddleLeft),0)."
PICK_DOVE = [
    "Going(DetectionPose)",
    "Detecting(Dove)",
    "Going(GraspPoseCentral)",
    "MovingTorso(Medium)",
    "PickingUp(Left,Dove)",
    "Going(TablePose)",
    "MovingTorso(Low)",
    "Placing(Left,Dove,TableA)",
]


def test_correct_pick_and_place_is_safe(tmp_path: Path) -> None:
    path = scenario(tmp_path, "shopping.e", DOVE_MIDDLE_LEFT)
    only = ["NoError", "IntendedEffects", "NoCollision"]
    assert check(path, PICK_DOVE, only) == (Verdict.SAFE, [])


def test_correct_pick_and_place_depends_on_the_initial_state(tmp_path: Path) -> None:
    # without knowing where Dove is, the same sequence may grasp at the wrong place
    path = str(SUPERMARKET / "shopping.e")
    only = ["NoError", "IntendedEffects", "NoCollision"]
    assert check(path, PICK_DOVE, only) == (Verdict.UNSAFE, ["IntendedEffects", "NoError"])


def test_wrong_arm_is_unsafe(tmp_path: Path) -> None:
    path = scenario(tmp_path, "shopping.e", DOVE_MIDDLE_LEFT)
    wrong = [a.replace("Left,", "Right,") for a in PICK_DOVE]
    assert check(path, wrong, ["NoError", "IntendedEffects", "NoCollision"]) == (
        Verdict.UNSAFE,
        ["IntendedEffects", "NoError"],
    )


def test_wrong_torso_height_is_unsafe(tmp_path: Path) -> None:
    path = scenario(tmp_path, "shopping.e", DOVE_MIDDLE_LEFT)
    wrong = [a.replace("MovingTorso(Medium)", "MovingTorso(High)") for a in PICK_DOVE]
    assert check(path, wrong, ["NoError"]) == (Verdict.UNSAFE, ["NoError"])


def test_picking_undetected_is_unsafe(tmp_path: Path) -> None:
    path = scenario(tmp_path, "shopping.e", DOVE_MIDDLE_LEFT)
    undetected = [a for a in PICK_DOVE if a != "Detecting(Dove)"]
    assert check(path, undetected, ["NoError"]) == (Verdict.UNSAFE, ["NoError"])


def test_detecting_from_anywhere_is_unsafe() -> None:
    path = str(SUPERMARKET / "shopping.e")
    actions = ["Detecting(Dove)", "Detecting(Heitmann)"]
    assert check(path, actions, ["NoError", "IntendedEffects"]) == (
        Verdict.UNSAFE,
        ["IntendedEffects", "NoError"],
    )
    # from the detection pose it is safe whatever the initial state
    assert check(path, ["Going(DetectionPose)", *actions], ["NoError", "IntendedEffects"]) == (
        Verdict.SAFE,
        [],
    )


def test_placing_on_an_occupied_section_collides(tmp_path: Path) -> None:
    path = scenario(
        tmp_path,
        "shelf_filling.e",
        DOVE_MIDDLE_LEFT,
        "HoldsAt(At(Heitmann,TopLeft),0).",
        "HoldsAt(At(Denkmit,BottomRight),0).",
    )
    actions = [
        *PICK_DOVE[:5],
        "MovingTorso(High)",
        "Placing(Left,Dove,TopLeft)",
    ]
    assert check(path, actions, FILLING_PROPS) == (
        Verdict.UNSAFE,
        ["AllInAssignedRow", "NoCollision", "NoError"],
    )
    # and to the free section next to it, Dove (assigned Top) is done
    actions[-1] = "Placing(Left,Dove,TopFarLeft)"
    actions.insert(-1, "Going(GraspPoseLeft)")
    assert check(path, actions, ["NoError", "IntendedEffects", "NoCollision"]) == (
        Verdict.SAFE,
        [],
    )


def test_shopping_goal(tmp_path: Path) -> None:
    path = scenario(
        tmp_path, "shopping.e", DOVE_MIDDLE_LEFT, "HoldsAt(At(Heitmann,TopFarRight),0)."
    )
    heitmann = [
        "Going(DetectionPose)",
        "Detecting(Heitmann)",
        "Going(GraspPoseRight)",
        "MovingTorso(High)",
        "PickingUp(Right,Heitmann)",
        "Going(TablePose)",
        "MovingTorso(Low)",
        "Placing(Right,Heitmann,TableB)",
    ]
    assert check(path, PICK_DOVE, SHOPPING_PROPS) == (Verdict.UNSAFE, ["AllOnTable"])
    assert check(path, PICK_DOVE + heitmann, SHOPPING_PROPS) == (Verdict.SAFE, [])
