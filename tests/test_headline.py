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
        if any("PROGRAM-ERROR MAKE-QUATERNION" in v["detail"] for v in cex["violations"])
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
