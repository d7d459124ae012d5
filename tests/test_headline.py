"""Constructs of the 2019 CRAM Shopping Demo, in plans written for these tests: a call of a
known function with the wrong number of arguments is a warning and a run-time error (as in
SBCL), not an error of the whole file."""

from __future__ import annotations

import json
from pathlib import Path

from seecer.cli import main

ROOT = Path(__file__).resolve().parent.parent
VAC_ENV = str(ROOT / "examples" / "vacuum" / "vacuum_plan.e")

ARITY_PLAN = """\
(defpackage :arity (:use :cl :desig :exe))
(in-package :arity)
(defun main ()
  (perform (an action (type left)))
  (when (cram-tf:robot-moved-p)
    (an action (type looking) (target (a location (pose (cl-transforms:make-quaternion))))))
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
        f"{plan}:6:57: warning: MAKE-QUATERNION expects 4 arguments, got 0: "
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
    details = [v.get("detail", "") for c in data2.get("counterexamples", []) for v in c["violations"]]
    assert not any("PROGRAM-ERROR" in d for d in details)
