"""`seecer check` and reading several files / ASDF systems: every problem located, the
externals listed once, the summary line, the JSON contract, exit 0/2; the reader's
hostile inputs end in a located exit 2, never a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seecer.cli import main

PLAN = """\
(defpackage :demo (:use :cl :cram-designators :cram-executive))
(in-package :demo)
(defun go-to (?pose)
  (roslisp:ros-info "going")
  (perform (an action (type going) (target ?pose))))
(defun broken-1 () (unwind-protect-ish 1))
(defun unused-broken () (with-frobs (x) x))
(defun main ()
  (go-to (cram-tf:robot-pose))
  (broken-1)
  (when *enabled* (perform (an action (type parking)))))
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def test_check_lists_every_problem_then_externals_then_a_summary(tmp_path, capsys) -> None:
    plan = write(tmp_path, "p.lisp", PLAN.replace("unwind-protect-ish", "with-foo"))
    assert main(["check", str(plan)]) == 2
    out = capsys.readouterr().out.splitlines()
    assert out == [
        f"{plan}:6:20: unsupported form WITH-FOO: an unknown macro (in (WITH-FOO 1))",
        f"{plan}:7:25: unsupported form WITH-FROBS: an unknown macro (in (WITH-FROBS (X) X))",
        f"{plan}:4:3: note: external function roslisp:ros-info",
        f"{plan}:9:10: note: external function cram-tf:robot-pose",
        f"{plan}:11:9: note: external variable *enabled*",
        "not supported: 2 of 4 functions expand, 2 errors, 0 warnings, 3 externals",
    ]


def test_with_an_entry_unreachable_problems_are_warnings(tmp_path, capsys) -> None:
    plan = write(tmp_path, "p.lisp", PLAN.replace("(broken-1)", "").replace("ish", ""))
    assert main(["check", str(plan), "--entry", "demo::main"]) == 0
    out = capsys.readouterr().out
    assert f"{plan}:7:25: warning: unsupported form WITH-FROBS" in out
    assert "(not reachable from the entry)" in out
    last = out.splitlines()[-1]
    assert last == "supported: 3 of 4 functions expand, 0 errors, 1 warning, 4 externals"
    # reachable: the same problem is an error
    assert main(["check", str(plan), "--entry", "unused-broken"]) == 2


def test_check_json_contract(tmp_path, capsys) -> None:
    plan = write(tmp_path, "p.lisp", PLAN.replace("unwind-protect-ish", "with-foo"))
    assert main(["check", str(plan), "--json"]) == 2
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"ok", "errors", "externals", "functions", "supported"}
    assert data["ok"] is False and data["functions"] == 4 and data["supported"] == 2
    assert data["errors"][0] == {
        "file": str(plan),
        "line": 6,
        "col": 20,
        "message": "unsupported form WITH-FOO: an unknown macro (in (WITH-FOO 1))",
    }
    assert data["externals"] == [
        {"name": "roslisp:ros-info", "file": str(plan), "line": 4, "col": 3},
        {"name": "cram-tf:robot-pose", "file": str(plan), "line": 9, "col": 10},
        {"name": "*enabled*", "file": str(plan), "line": 11, "col": 9},
    ]
    ok = write(tmp_path, "ok.lisp", "(defun main () (list 1 2))")
    assert main(["check", str(ok), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == {"ok": True, "errors": [], "externals": [], "functions": 1, "supported": 1}


def test_strict_makes_externals_errors(tmp_path, capsys) -> None:
    plan = write(tmp_path, "p.lisp", "(defun main ()\n  (btr:simulate 1))\n")
    assert main(["check", str(plan)]) == 0
    assert main(["check", str(plan), "--strict"]) == 2
    out = capsys.readouterr().out
    assert f"{plan}:2:3: external function BTR:SIMULATE (--strict)" in out


def test_features_flags(tmp_path, capsys) -> None:
    plan = write(tmp_path, "p.lisp", "(defun main () #+ros (ros-only) #-sbcl (not-sbcl) 1)")
    assert main(["check", str(plan), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["externals"] == []
    assert main(["check", str(plan), "--json", "--feature", "ros", "--no-feature", "sbcl"]) == 0
    names = [x["name"] for x in json.loads(capsys.readouterr().out)["externals"]]
    assert names == ["ros-only", "not-sbcl"]


def test_several_files_in_order(tmp_path, capsys) -> None:
    a = write(
        tmp_path,
        "package.lisp",
        "(defpackage :shop (:nicknames :shopping-demo) (:use :cl :desig :exe))",
    )
    b = write(
        tmp_path,
        "util.lisp",
        "(in-package :shop)\n(defparameter *n* 2)\n(defun twice (x) (* *n* x))",
    )
    c = write(tmp_path, "plans.lisp", "(in-package :shopping-demo)\n(defun main () (twice 3))")
    assert main(["check", str(a), str(b), str(c), "--entry", "shopping-demo::main", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["externals"] == [] and data["functions"] == 2
    # without the middle file, TWICE and *N* are externals
    assert main(["check", str(a), str(c), "--json"]) == 0
    assert [x["name"] for x in json.loads(capsys.readouterr().out)["externals"]] == ["twice"]


ASD = """\
(in-package :asdf)
(defsystem "shop-demo"
  :depends-on (cram-language roslisp)
  :components
  ((:module "src"
    :components
    ((:file "plans" :depends-on ("package" "setup"))
     (:file "package")
     (:file "setup" :depends-on ("package"))
     (:module "extra" :serial t :components ((:file "b") (:file "a")))))))
"""


def test_asdf_system_reads_components_in_dependency_order(tmp_path, capsys) -> None:
    from seecer.cpl.asdf import system_files

    asd = write(tmp_path, "shop-demo.asd", ASD)
    write(tmp_path, "src/package.lisp", "(defpackage :shop (:use :cl))")
    write(tmp_path, "src/setup.lisp", "(in-package :shop)\n(defparameter *x* 1)")
    write(
        tmp_path, "src/plans.lisp", "(in-package :shop)\n(defun main () (list *x* (b-fn) (a-fn)))"
    )
    write(tmp_path, "src/extra/b.lisp", "(in-package :shop)\n(defun b-fn () 2)")
    write(tmp_path, "src/extra/a.lisp", "(in-package :shop)\n(defun a-fn () (b-fn))")
    files = [p.relative_to(tmp_path).as_posix() for p in system_files(asd)]
    assert files == [
        "src/package.lisp",
        "src/setup.lisp",
        "src/plans.lisp",
        "src/extra/b.lisp",
        "src/extra/a.lisp",
    ]
    assert main(["check", str(asd), "--entry", "shop::main", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["externals"] == [] and data["functions"] == 3
    write(tmp_path, "bad.asd", '(defsystem "bad" :components ((:file "missing")))')
    assert main(["check", str(tmp_path / "bad.asd")]) == 2
    assert "the component file" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("data", "where", "message"),
    [
        ("(defun f ()\n  ;; caf\u00e9\n  1)\n".encode("latin-1"), ":2:9:", "invalid UTF-8"),
        (b"(" * 100_000, ":1:1001:", "nested deeper than 1000"),
        (b"(progn " * 100_000, ":1:7001:", "nested deeper than 1000"),
        (b"(defun main () 1e999999999)", ":1:16:", "out of range"),
        (b'(defun main () #.(delete-file "x"))', ":1:16:", "never evaluated"),
    ],
)
def test_hostile_input_is_a_located_exit_2(tmp_path, capsys, data, where, message) -> None:
    plan = tmp_path / "bad.lisp"
    plan.write_bytes(data)
    for argv in (
        ["check", str(plan)],
        ["verify", str(plan), "--env", "examples/vacuum/vacuum_plan.e"],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert f"{plan}{where} " in err and message in err and "Traceback" not in err


def test_top_level_calls_of_externals_are_ignored_with_a_warning(tmp_path, capsys) -> None:
    plan = write(
        tmp_path,
        "setup.lisp",
        "(defun init () 1)\n"
        "(roslisp-utilities:register-ros-init-function init)\n"
        "(man-int:def-object-type-to-gripper-transforms :cup :left)\n"
        "(defun main () (init))\n",
    )
    assert main(["check", str(plan)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"{plan}:2:1: warning: top-level form (ROSLISP-UTILITIES:")
    assert out[0].endswith("of an external ignored (an external has no effect on the environment)")
    assert out[1].startswith(f"{plan}:3:1: warning: top-level form (MAN-INT:DEF-OBJECT")
    assert out[-1] == "supported: 2 of 2 functions expand, 0 errors, 2 warnings, 0 externals"
    # a top-level call of the plan's own function is not ignored: it is not supported
    write(tmp_path, "own.lisp", "(defun init () 1)\n(init)\n")
    assert main(["check", str(tmp_path / "own.lisp")]) == 2


VAC_ENV = str(Path(__file__).resolve().parent.parent / "examples" / "vacuum" / "vacuum_plan.e")


def test_verify_reads_a_system_and_skips_unreachable_problems(tmp_path, capsys) -> None:
    write(
        tmp_path,
        "vac.asd",
        '(defsystem "vac" :serial t\n'
        '  :components ((:file "package") (:file "facts") (:file "plan")))',
    )
    write(tmp_path, "package.lisp", "(defpackage :vac (:use :cl :cram-prolog :desig :exe))")
    write(
        tmp_path,
        "facts.lisp",
        "(in-package :vac)\n"
        "(def-fact-group rooms ()\n  (<- (room-of ?r) (member ?r (1 2))))\n"
        "(defun unused () (with-odd-macro (x) x))\n",
    )
    write(
        tmp_path,
        "plan.lisp",
        "(in-package :vac)\n"
        "(defun clean-if-dirty ()\n"
        "  (when (perform (a motion (type detect))) (perform (an action (type clean)))))\n"
        "(defun main ()\n"
        "  (perform (an action (type left)))\n"
        "  (clean-if-dirty)\n"
        "  (perform (an action (type right)))\n"
        "  (when (prolog:prolog '(room-of 2)) (clean-if-dirty)))\n",
    )
    asd = str(tmp_path / "vac.asd")
    assert main(["check", asd]) == 2  # every function: UNUSED is not supported
    capsys.readouterr()
    # the query is an external: both its answers are explored, so the plan can skip room 2
    assert main(["verify", asd, "--env", VAC_ENV, "--entry", "vac::main", "--json"]) == 1
    captured = capsys.readouterr()
    assert "facts.lisp:4:18: warning: unsupported form WITH-ODD-MACRO" in captured.err
    assert "note: external function prolog:prolog" in captured.err
    data = json.loads(captured.out)
    assert data["verdict"] == "unsafe"
    path = data["counterexamples"][0]["path"]
    assert any(step["outcome"] == "external prolog:prolog: false" for step in path)


def test_an_entry_that_is_defined_nowhere_is_an_error(tmp_path, capsys) -> None:
    plan = write(tmp_path, "p.lisp", "(defun main () (with-x 1))\n(defun other () 1)")
    assert main(["check", str(plan), "--entry", "nosuch"]) == 2
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "seecer: error: the plan has no function nosuch (use --entry)"
    assert out[1].startswith(f"{plan}:1:16: warning: unsupported form WITH-X")
    assert out[1].endswith("(not reachable from the entry)")
