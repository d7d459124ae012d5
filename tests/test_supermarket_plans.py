"""The supermarket plans (examples/supermarket/*.lisp): read, expand, and run concretely.

`SupermarketWorld` is a concrete simulation of examples/supermarket/supermarket.e for one
fixed initial state: it maps performed designators to DEC events through binding.toml (the
conventions of docs/binding.md) and applies the effects of supermarket.e.  The tests pin the
exact event sequence each plan performs, and check a few of them with `seecer sequence`
(`verify_sequence`) against the environment, so the symbolic verifier can be cross-checked.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from seecer.cpl import expand_program, read_file, run
from seecer.cpl.forms import Keyword
from seecer.cpl.natives import NATIVES, NativeError
from seecer.cpl.values import Pose
from seecer.dec.reasoner import load_domain
from seecer.verify.sequence import Verdict, verify_sequence

HERE = Path(__file__).resolve().parent
SUPERMARKET = HERE.parent / "examples" / "supermarket"
PLANS = [
    "shopping_demo",
    "shopping_demo_mod1",
    "shopping_demo_mod2",
    "shelf_filling",
    "shelf_filling_mod1",
    "shelf_filling_mod2",
]

BINDING = tomllib.loads((SUPERMARKET / "binding.toml").read_text())
_TABLE_RE = re.compile(r"\b([YZ])\((\w+)\)=(-?\d+)\.")
TABLES: dict[str, dict[str, int]] = {"Y": {}, "Z": {}}
# supermarket.e, plus the table sections TableE, TableF of the scaling scenarios
for _file in ("supermarket.e", "scaling/shopping_6.e"):
    for _fn, _const, _value in _TABLE_RE.findall((SUPERMARKET / _file).read_text()):
        TABLES[_fn][_const] = int(_value)
# binding.toml's poses, plus those of TableE, TableF (scaling/binding.toml)
POSES = tomllib.loads((SUPERMARKET / "scaling" / "binding.toml").read_text())["poses"]
assert BINDING["poses"].items() <= POSES.items()
TABLE_SECTIONS = [c for c in TABLES["Z"] if c.startswith("Table")]
SHELF_SECTIONS = [c for c in TABLES["Z"] if not c.startswith("Table")]


def camel(name: str) -> str:
    """`:top-far-left` / `TOP-FAR-LEFT` -> `TopFarLeft` (docs/binding.md)."""
    return "".join(part.capitalize() for part in name.lstrip(":").split("-"))


def keyword(const: str) -> str:
    """`TopFarLeft` -> `:TOP-FAR-LEFT`, the plain form of the keyword the plan sees."""
    return ":" + re.sub(r"(?<!^)(?=[A-Z])", "-", const).upper()


def dec_function(plan_name: str, native):
    """A plan accessor that reads the DEC table of a constant, as binding.toml says."""
    entry = BINDING["functions"][plan_name]
    table = TABLES[entry["dec"]]
    scale = Fraction(str(entry["scale"]))

    def accessor(value: Any) -> Any:
        if isinstance(value, Keyword):
            const = camel(value.name)
            if const not in table:
                raise NativeError(f"{entry['dec']}({const}) is not defined")
            return table[const] * scale
        return native(value)

    return accessor


@pytest.fixture(autouse=True)
def _bound_accessors(monkeypatch: pytest.MonkeyPatch) -> None:
    """`(y :top-left)`, `(z :top-left)` read supermarket.e's tables (the binding)."""
    for name in ("y", "z"):
        native = NATIVES[name.upper()]
        monkeypatch.setitem(NATIVES, name.upper(), dec_function(name, native))


def pose_constant(pose: Pose) -> str:
    """The constant whose [poses] coordinates match the pose's origin (within 1e-6)."""
    xyz = (pose.origin.x, pose.origin.y, pose.origin.z)
    for const, coords in POSES.items():
        if all(
            abs(Fraction(str(c)) - v) <= Fraction(1, 10**6)
            for c, v in zip(coords, xyz, strict=True)
        ):
            return const
    raise AssertionError(f"no pose constant at {xyz}")


def arg_value(value: Any) -> str:
    """A designator property value as a DEC constant (docs/binding.md)."""
    if isinstance(value, dict):
        if value["kind"] == "location":
            return arg_value(value["pose"])
        return arg_value(value.get("name", value.get("type")))
    if isinstance(value, Pose):
        return pose_constant(value)
    if isinstance(value, str) and value.startswith(":"):
        return camel(value)
    raise AssertionError(f"cannot map {value!r} to a constant")


EVENT_ARGS = {"Going": ["target"], "MovingTorso": ["joint-angle"], "Detecting": ["object"]}
EVENT_ARGS |= {"PickingUp": ["arm", "object"], "Placing": ["arm", "object", "target"]}
for _event, _entry in BINDING["events"].items():
    assert EVENT_ARGS[_event] == _entry["args"], _event


def event_of(designator: dict[str, Any]) -> str:
    """The DEC event term of a performed designator: `PickingUp(Left, Dove)`."""
    name = camel(designator["type"])
    args = [arg_value(designator[prop]) for prop in EVENT_ARGS[name]]
    return f"{name}({', '.join(args)})"


def y_of(place: str) -> int:
    return TABLES["Y"][place]


def z_of(place: str) -> int:
    return TABLES["Z"][place]


def reach(arm: str, pose: str, place: str) -> bool:
    """Reach(arm, robotpose, place) of supermarket.e."""
    if place in TABLE_SECTIONS:
        return pose == "TablePose"
    y = y_of(place)
    return (
        (pose == "GraspPoseLeft" and arm == "Left" and y >= 80)
        or (pose == "GraspPoseCentral" and arm == "Left" and 0 <= y < 80)
        or (pose == "GraspPoseCentral" and arm == "Right" and -80 < y < 0)
        or (pose == "GraspPoseRight" and arm == "Right" and y <= -80)
    )


def torso_fits(height: str, place: str) -> bool:
    z = z_of(place)
    return (
        (height == "Low" and z < 85)
        or (height == "Medium" and 85 <= z < 115)
        or (height == "High" and z >= 115)
    )


def row_of(place: str) -> str | None:
    if place in TABLE_SECTIONS:
        return None
    z = z_of(place)
    return "Bottom" if z < 85 else "Middle" if z < 115 else "Top"


@dataclass
class SupermarketWorld:
    """supermarket.e for one initial state; `events` records what happened."""

    at: dict[str, str]
    robot: str = "GraspPoseCentral"
    torso: str = "Low"
    holding: dict[str, str] = field(default_factory=dict)
    detected: set[str] = field(default_factory=set)
    error: bool = False
    collision: bool = False
    events: list[str] = field(default_factory=list)
    errors: list[int] = field(default_factory=list)

    def _fail(self) -> None:
        self.error = True
        self.errors.append(len(self.events) - 1)

    def _can_reach(self, arm: str, place: str) -> bool:
        return reach(arm, self.robot, place) and torso_fits(self.torso, place)

    def perform(self, designator: dict[str, Any]) -> Any:
        event = event_of(designator)
        self.events.append(event)
        name, args = event.split("(", 1)
        args = args.rstrip(")").split(", ")
        if name == "Going":
            self.robot = args[0]
        elif name == "MovingTorso":
            self.torso = args[0]
        elif name == "Detecting":
            (obj,) = args
            if self.robot != "DetectionPose":
                self._fail()
            if self.robot == "DetectionPose" and obj in self.at:
                self.detected.add(obj)
                return keyword(self.at[obj])
            return ":NOWHERE"
        elif name == "PickingUp":
            arm, obj = args
            place = self.at.get(obj)
            if (
                place is not None
                and obj in self.detected
                and self._can_reach(arm, place)
                and arm not in self.holding
            ):
                del self.at[obj]
                self.holding[arm] = obj
            else:
                self._fail()
        elif name == "Placing":
            arm, obj, place = args
            ok = self.holding.get(arm) == obj and self._can_reach(arm, place)
            occupied = any(o != obj and p == place for o, p in self.at.items())
            if ok:
                del self.holding[arm]
                self.at[obj] = place
                self.collision |= occupied
            if not ok or occupied:
                self._fail()
        else:  # pragma: no cover
            raise AssertionError(event)
        return None


def load(plan: str):
    return expand_program(read_file(str(SUPERMARKET / f"{plan}.lisp")))


def execute(plan: str, **state: Any) -> SupermarketWorld:
    world = SupermarketWorld(**state)
    trace = run(load(plan), "main", [], world)
    assert trace.failure is None
    assert [event_of(d) for d in trace.designators] == world.events
    return world


# ---------------------------------------------------------------- reading


SCALING = sorted(f"scaling/{p.stem}" for p in (SUPERMARKET / "scaling").glob("*.lisp"))


@pytest.mark.parametrize("plan", PLANS + SCALING)
def test_plan_reads_and_expands(plan: str) -> None:
    program = load(plan)
    assert "MAIN" in program.functions


# ---------------------------------------------------------------- concrete runs

STATES = SUPERMARKET / "states"
SHOPPING_PROPS = ["NoError", "IntendedEffects", "NoCollision", "AllOnTable"]
FILLING_PROPS = ["NoError", "IntendedEffects", "NoCollision", "AllInAssignedRow"]

# states/shopping_a.e
SHOPPING_A = {"Dove": "BottomFarRight", "Heitmann": "TopLeft"}
# states/shopping_b.e
SHOPPING_B = {"Dove": "BottomLeft", "Heitmann": "TopFarLeft"}
# states/shelf_filling_a.e
FILLING_A = {"Dove": "MiddleFarLeft", "Heitmann": "TopFarLeft", "Denkmit": "TopLeft"}
# states/shelf_filling_b.e
FILLING_B = {"Dove": "TableA", "Heitmann": "TopFarLeft", "Denkmit": "BottomRight"}

DETECT_TWO = ["Going(DetectionPose)", "Detecting(Dove)", "Detecting(Heitmann)"]
DETECT_THREE = [*DETECT_TWO, "Detecting(Denkmit)"]


def carry(arm: str, obj: str, grasp: list[str], pick: str, place: str, table: str) -> list[str]:
    """The events of the Shopping Demo's move-object."""
    return [
        "Going(GraspPoseCentral)",
        *[f"Going({p})" for p in grasp],
        f"MovingTorso({pick})",
        f"PickingUp({arm}, {obj})",
        "Going(TablePose)",
        f"MovingTorso({place})",
        f"Placing({arm}, {obj}, {table})",
    ]


def shelve(arm: str, obj: str, src: tuple[str, str], dst: tuple[str, str], target: str):
    """The events of Shelf Filling's move-object: (pose, torso) to pick and to place."""
    return [
        f"Going({src[0]})",
        f"MovingTorso({src[1]})",
        f"PickingUp({arm}, {obj})",
        f"Going({dst[0]})",
        f"MovingTorso({dst[1]})",
        f"Placing({arm}, {obj}, {target})",
    ]


def sequence(state_file: str, events: list[str], only: list[str]):
    result = verify_sequence(load_domain(str(STATES / state_file)), events, only=only)
    return result.verdict, sorted(p.name for p in result.properties if p.status == "fails")


def test_shopping_demo() -> None:
    world = execute("shopping_demo", at=dict(SHOPPING_A))
    # detected articles come back reversed (push): Heitmann first
    assert world.events == [
        *DETECT_TWO,
        *carry("Left", "Heitmann", [], "High", "Low", "TableA"),
        *carry("Right", "Dove", ["GraspPoseRight"], "Low", "Low", "TableB"),
    ]
    assert world.at == {"Heitmann": "TableA", "Dove": "TableB"}
    assert not world.error
    assert sequence("shopping_a.e", world.events, SHOPPING_PROPS) == (Verdict.SAFE, [])


def test_shopping_demo_far_left() -> None:
    world = execute("shopping_demo", at=dict(SHOPPING_B))
    assert world.events == [
        *DETECT_TWO,
        *carry("Left", "Heitmann", ["GraspPoseLeft"], "High", "Low", "TableA"),
        *carry("Left", "Dove", [], "Low", "Low", "TableB"),
    ]
    assert not world.error and set(world.at.values()) == {"TableA", "TableB"}


def test_shopping_demo_mod1() -> None:
    world = execute("shopping_demo_mod1", at=dict(SHOPPING_B))
    # Heitmann (far left): left arm from the central pose; Dove: left arm from the left pose
    assert world.events == [
        *DETECT_TWO,
        *carry("Left", "Heitmann", [], "High", "Low", "TableA"),
        *carry("Left", "Dove", ["GraspPoseLeft"], "Low", "Low", "TableB"),
    ]
    assert world.at == SHOPPING_B
    assert world.errors == [5, 8, 12, 15]  # both picks and both placements fail
    expected = (Verdict.UNSAFE, ["AllOnTable", "IntendedEffects", "NoError"])
    assert sequence("shopping_b.e", world.events, SHOPPING_PROPS) == expected
    # far-right articles are still picked correctly
    right = execute("shopping_demo_mod1", at={"Dove": "TopFarRight", "Heitmann": "BottomFarRight"})
    assert not right.error and set(right.at.values()) == {"TableA", "TableB"}


def test_shopping_demo_mod2() -> None:
    world = execute("shopping_demo_mod2", at=dict(SHOPPING_B))
    assert world.events == ["Detecting(Dove)", "Detecting(Heitmann)"]
    assert world.at == SHOPPING_B and world.errors == [0, 1]
    expected = (Verdict.UNSAFE, ["AllOnTable", "IntendedEffects", "NoError"])
    assert sequence("shopping_b.e", world.events, SHOPPING_PROPS) == expected
    # from the detection pose it works
    lucky = execute("shopping_demo_mod2", at=dict(SHOPPING_B), robot="DetectionPose")
    assert not lucky.error and set(lucky.at.values()) == {"TableA", "TableB"}


SHELVE_HEITMANN = shelve(
    "Left", "Heitmann", ("GraspPoseLeft", "High"), ("GraspPoseCentral", "Medium"), "MiddleLeft"
)
SHELVE_DENKMIT = shelve(
    "Left", "Denkmit", ("GraspPoseCentral", "High"), ("GraspPoseLeft", "Low"), "BottomFarLeft"
)


def test_shelf_filling() -> None:
    world = execute("shelf_filling", at=dict(FILLING_A))
    # Dove (Top) waits: the top row's left half is full until Heitmann and Denkmit leave
    assert world.events == [
        *DETECT_THREE,
        *SHELVE_HEITMANN,
        *SHELVE_DENKMIT,
        *shelve(
            "Left", "Dove", ("GraspPoseLeft", "Medium"), ("GraspPoseLeft", "High"), "TopFarLeft"
        ),
    ]
    assert world.at == {"Dove": "TopFarLeft", "Heitmann": "MiddleLeft", "Denkmit": "BottomFarLeft"}
    assert not world.error
    assert sequence("shelf_filling_a.e", world.events, FILLING_PROPS) == (Verdict.SAFE, [])


def test_shelf_filling_from_the_table() -> None:
    world = execute("shelf_filling", at=dict(FILLING_B))
    # Denkmit is already in its row; Dove is taken from the table to a free top section
    assert world.events == [
        *DETECT_THREE,
        *shelve("Left", "Dove", ("TablePose", "Low"), ("GraspPoseCentral", "High"), "TopLeft"),
        *shelve(
            "Left",
            "Heitmann",
            ("GraspPoseLeft", "High"),
            ("GraspPoseLeft", "Medium"),
            "MiddleFarLeft",
        ),
    ]
    assert not world.error and not world.collision
    assert sequence("shelf_filling_b.e", world.events, FILLING_PROPS) == (Verdict.SAFE, [])


def test_shelf_filling_mod1() -> None:
    world = execute("shelf_filling_mod1", at=dict(FILLING_A))
    assert world.events == [*DETECT_THREE, *SHELVE_HEITMANN, *SHELVE_DENKMIT]
    assert world.at["Dove"] == "MiddleFarLeft" and not world.error
    expected = (Verdict.UNSAFE, ["AllInAssignedRow"])
    assert sequence("shelf_filling_a.e", world.events, FILLING_PROPS) == expected


def test_shelf_filling_mod2() -> None:
    world = execute("shelf_filling_mod2", at=dict(FILLING_B))
    # Dove goes onto Heitmann (TopFarLeft), then Heitmann is moved away
    assert world.events == [
        *DETECT_THREE,
        *shelve("Left", "Dove", ("TablePose", "Low"), ("GraspPoseLeft", "High"), "TopFarLeft"),
        *shelve(
            "Left",
            "Heitmann",
            ("GraspPoseLeft", "High"),
            ("GraspPoseLeft", "Medium"),
            "MiddleFarLeft",
        ),
    ]
    assert world.collision and world.errors == [9]
    expected = (Verdict.UNSAFE, ["NoCollision", "NoError"])
    assert sequence("shelf_filling_b.e", world.events, FILLING_PROPS) == expected


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_shopping_demo_scaling(n: int) -> None:
    """The generated n-article plans carry every article to the table."""
    shelf = ["TopFarLeft", "MiddleLeft", "BottomRight", "TopFarRight", "MiddleFarLeft", "TopRight"]
    names = ["Dove", "Heitmann", "Denkmit", "Milk", "Cereal", "Juice"][:n]
    world = SupermarketWorld(at=dict(zip(names, shelf, strict=False)))
    trace = run(load(f"scaling/shopping_demo_{n}"), "main", [], world)
    assert trace.failure is None and not world.error
    tables = ["TableA", "TableB", "TableC", "TableD", "TableE", "TableF"][:n]
    assert sorted(world.at.values()) == tables
