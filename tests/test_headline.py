"""Constructs of the 2019 CRAM Shopping Demo, in plans written for these tests: a call of a
known function with the wrong number of arguments is a warning and a run-time error (as in
SBCL), not an error of the whole file; inside a designator such a call is data, as CRAM
reads it."""

from __future__ import annotations

import json
from pathlib import Path

from seecer.cli import main
from seecer.cpl.interp import run
from seecer.cpl.load import load_plan_files
from seecer.symex.engine import NOT_HANDLED

ROOT = Path(__file__).resolve().parent.parent
VAC_ENV = str(ROOT / "examples" / "vacuum" / "vacuum_plan.e")

ARITY_PLAN = """\
(defpackage :arity (:use :cl :desig :exe))
(in-package :arity)
(defun main ()
  (perform (an action (type left)))
  (when (cram-tf:robot-moved-p)
    (let ((q (cl-transforms:make-quaternion)))
      (perform (an action (type looking) (target (a location (pose q)))))))
  (perform (an action (type right))))
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_wrong_arity_of_a_builtin_is_a_warning_for_check(tmp_path, capsys) -> None:
    plan = write(tmp_path, "a.lisp", ARITY_PLAN)
    assert main(["check", str(plan)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [
        f"{plan}:6:14: warning: MAKE-QUATERNION expects 4 arguments, got 0: "
        "it signals an error when run",
        f"{plan}:5:9: note: external function cram-tf:robot-moved-p",
        "supported: 1 of 1 functions expand, 0 errors, 1 warning, 1 external",
    ]


def test_wrong_arity_fails_when_run_and_only_there(tmp_path, capsys) -> None:
    plan = write(tmp_path, "a.lisp", ARITY_PLAN)
    assert main(["verify", str(plan), "--env", VAC_ENV, "--entry", "arity::main", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["verdict"] == "unsafe"
    failing = [
        cex
        for cex in data["counterexamples"]
        if any("PROGRAM-ERROR MAKE-QUATERNION" in v.get("detail", "") for v in cex["violations"])
    ]
    assert failing
    for cex in failing:
        # the error needs the branch that builds the designator, after LEFT, before RIGHT
        assert cex["path"][0]["outcome"] == "external cram-tf:robot-moved-p: true"
        happened = [e for events in cex["happens"].values() for e in events]
        assert happened == ["Left()"]
    # without that branch, the plan runs to its end: no failure
    fixed = ARITY_PLAN.replace("(cram-tf:robot-moved-p)", "nil")
    plan2 = write(tmp_path, "b.lisp", fixed)
    main(["verify", str(plan2), "--env", VAC_ENV, "--entry", "arity::main", "--json"])
    data2 = json.loads(capsys.readouterr().out)
    details = [
        v.get("detail", "") for c in data2.get("counterexamples", []) for v in c["violations"]
    ]
    assert not any("PROGRAM-ERROR" in d for d in details)


DATA_PLAN = """\
(in-package :shop)
(defun main ()
  (exe:perform
   (desig:an action (type looking)
     (target (desig:a location
               (pose (cl-transforms-stamped:make-pose-stamped
                      "map" 0 (cl-transforms:make-3d-vector 1 0.5 0.7)
                      (cl-transforms:make-quaternion)))))))
  (exe:perform
   (desig:an action (type going)
     (target (desig:a location
               (pose (cl-transforms:make-3d-vector 1 2 3)))))))
"""


class _Recorder:
    """A world that records the designators performed."""

    def __init__(self) -> None:
        self.performed: list[dict] = []

    def perform(self, designator: dict, step: int | None = None, span: object = None) -> object:
        self.performed.append(designator)
        return True

    def perform_options(self, options, step, span) -> object:
        return NOT_HANDLED

    def call_function(self, name, args, span) -> object:
        return NOT_HANDLED


def test_a_call_that_cannot_succeed_in_a_designator_is_data(tmp_path, capsys) -> None:
    plan = write(tmp_path, "d.lisp", DATA_PLAN)
    assert main(["check", str(plan)]) == 0
    out = capsys.readouterr().out
    assert "warning:" not in out
    assert out.splitlines()[-1] == (
        "supported: 1 of 1 functions expand, 0 errors, 0 warnings, 0 externals"
    )
    loaded = load_plan_files([plan])
    world = _Recorder()
    run(loaded.program, loaded.resolved.function_name("shop::main"), [], world)
    looking, going = world.performed
    # CRAM's reading: the whole value is a list of keywords and numbers, nothing is called
    pose = looking["target"]["pose"]
    assert pose[0] == ":MAKE-POSE-STAMPED"
    assert pose[1:3] == ("map", 0)
    assert pose[4] == (":MAKE-QUATERNION",)
    # a call that takes its arguments is still a call (plans written for seecer)
    assert going["target"]["pose"] != (":MAKE-3D-VECTOR", 1, 2, 3)
    assert not isinstance(going["target"]["pose"], tuple)


# ---------------------------------------------------------------- the 2019 Shopping Demo
BASKET = ROOT / "tests" / "plans" / "basket_demo.lisp"
ENV_2019 = str(ROOT / "examples" / "supermarket" / "shopping_2019.e")
BINDING_2019 = str(ROOT / "examples" / "supermarket" / "binding_2019.toml")
VERIFY_2019 = ["--env", ENV_2019, "--binding", BINDING_2019, "--entry", "basket-demo::demo"]


def verify_json(plan: Path, capsys) -> tuple[int, dict]:
    code = main(["verify", str(plan), *VERIFY_2019, "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_basket_demo_checks_with_its_externals(capsys) -> None:
    assert main(["check", str(BASKET)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1] == "supported: 3 of 3 functions expand, 0 errors, 0 warnings, 8 externals"
    assert not any("warning:" in line for line in out)


def test_basket_demo_detects_from_where_the_world_sees_nothing(capsys) -> None:
    """As the 2019 plan: it detects from the pose it drops from (TablePose here), and in
    the supermarket world only DetectionPose sees the shelf: Error right after Detecting."""
    code, data = verify_json(BASKET, capsys)
    assert code == 1 and data["verdict"] == "unsafe"
    cex = data["counterexamples"][0]
    assert cex["actions"] == {
        "0": ["Transporting(Heitmann, TopFarLeft)"],
        "1": ["Going(TablePose)"],
        "2": ["Detecting(Dove)"],
    }
    failed = {v["property"]: v.get("time") for v in cex["violations"]}
    assert failed["NoError"] == 3
    assert "IntendedEffects" in failed
    assert "Error()" in cex["changes"]["3"]["+"]


def _fixed(text: str) -> str:
    """The basket demo with the two steps the supermarket world needs: detect from the
    detection pose, then go back and lower the torso to the table's height."""
    text = text.replace(
        "    (shelve :heitmann *shelf-spot-a*)\n",
        "    (shelve :heitmann *shelf-spot-a*)\n"
        "    (shelve :denkmit (cl-transforms-stamped:make-pose-stamped\n"
        '                      "map" 0 (cl-transforms:make-3d-vector -1.2 1 1.2)\n'
        "                      (cl-transforms:make-identity-rotation)))\n",
    )
    detect = "    (setf ?seen (exe:perform"
    look = (
        "    (let ((?there (cl-transforms-stamped:make-pose-stamped\n"
        '                   "map" 0 (cl-transforms:make-3d-vector -1.5 1 0)\n'
        "                   (cl-transforms:make-identity-rotation))))\n"
        "      (exe:perform (desig:an action (type going)"
        " (target (desig:a location (pose ?there))))))\n"
    )
    text = text.replace(detect, look + detect)
    fetch = "    (setf (btr:joint-state"
    back = (
        "    (exe:perform (desig:an action (type going)"
        " (target (desig:a location (pose ?base)))))\n"
        "    (exe:perform (desig:an action (type moving-torso) (joint-angle :low)))\n"
    )
    return text.replace(fetch, back + fetch)


def test_basket_demo_fixed_for_the_world_is_safe(tmp_path, capsys) -> None:
    fixed = _fixed(BASKET.read_text(encoding="utf-8"))
    assert fixed.count("moving-torso") == 1 and fixed.count(":denkmit") == 1
    plan = write(tmp_path, "fixed.lisp", fixed)
    code, data = verify_json(plan, capsys)
    assert data["verdict"] == "safe", data.get("counterexamples")
    assert code == 0
    # without lowering the torso the drop onto the table fails: the torso starts anywhere
    plan2 = write(
        tmp_path,
        "high.lisp",
        fixed.replace(
            "    (exe:perform (desig:an action (type moving-torso) (joint-angle :low)))\n", ""
        ),
    )
    code, data = verify_json(plan2, capsys)
    assert code == 1 and data["verdict"] == "unsafe"
    cex = data["counterexamples"][0]
    last = max(cex["actions"], key=int)
    assert cex["actions"][last] == ["PlacingHeld(Right, TableA)"]
    assert not any("Torso(Low)" == f for f in cex["initial_state"])


UNREAD_CLASS = """\
(defpackage :occ (:use :cl :desig :exe))
(in-package :occ)
(defclass mine () ((x :initarg :x :reader x-of)))
(defun main ()
  (let ((own (make-instance 'mine :x 2))
        (event (make-instance 'cpoe:object-attached-object :object-name :cup)))
    (perform (an action (type left)))
    (when (cram-occasions-events:on-event event)
      (perform (an action (type right))))
    (x-of own)))
"""


def test_make_instance_of_a_class_no_file_defines_is_external(tmp_path, capsys) -> None:
    plan = write(tmp_path, "o.lisp", UNREAD_CLASS)
    assert main(["check", str(plan)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert f"{plan}:6:16: note: external function make-instance" in out
    assert out[-1] == "supported: 1 of 1 functions expand, 0 errors, 0 warnings, 2 externals"
    # the external's value flows into another external, whose answer splits the path:
    # ending in room 1 or room 2 (Right) are both possible, so the goal is not Safe
    code = main(["verify", str(plan), "--env", VAC_ENV, "--entry", "occ::main", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 1 and data["verdict"] == "unsafe"
    outcomes = [s["outcome"] for c in data["counterexamples"] for s in c["path"]]
    assert any(o.startswith("external cram-occasions-events:on-event") for o in outcomes)


WITH_FIELDS = """\
(in-package :tut)
(defun main ()
  (with-fields (x (b (pose y)))
      (progn (exe:perform (desig:an action (type left))) (roslisp:wait-for-message "/pose"))
    (list x b)
    (exe:perform (desig:an action (type right)))))
(defun bad () (with-fields ((1 2)) msg nil))
"""


def test_with_fields_binds_message_fields_as_externals(tmp_path, capsys) -> None:
    plan = write(tmp_path, "w.lisp", WITH_FIELDS)
    assert main(["check", str(plan), "--entry", "tut::main"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [
        f"{plan}:7:29: warning: a with-fields spec is NAME, (VAR FIELD) or (VAR (FIELD ...))"
        " (not reachable from the entry)",
        f"{plan}:4:58: note: external function roslisp:wait-for-message",
        f"{plan}:3:17: note: external function roslisp:msg-slot-value",
        "supported: 1 of 2 functions expand, 0 errors, 1 warning, 2 externals",
    ]
    # the message is read once, before the body, which runs: Left, then Right (and the
    # vacuum world's AllClean fails, since nothing is cleaned)
    code = main(["verify", str(plan), "--env", VAC_ENV, "--entry", "tut::main", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 1 and data["verdict"] == "unsafe"
    for cex in data["counterexamples"]:
        assert [e for es in cex["happens"].values() for e in es] == ["Left()", "Right()"]
