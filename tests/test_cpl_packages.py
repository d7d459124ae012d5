"""Packages: defpackage options, in-package, per-package symbol resolution, and the
canonical names the expander sees (a plan's own functions never clash with built-ins or
with other packages' functions of the same name)."""

from __future__ import annotations

import pytest

from seecer.cpl.builtins import BUILTINS
from seecer.cpl.errors import CplError
from seecer.cpl.forms import SList, Symbol
from seecer.cpl.interp import run
from seecer.cpl.load import load_plan_files
from seecer.cpl.packages import MODELLED, Packages, resolve
from seecer.cpl.reader import read_text
from seecer.cpl.specials import SPECIALS

IMPLEMENTED = frozenset(BUILTINS) | frozenset(SPECIALS)


def resolved(*texts: str):
    return resolve([read_text(t, f"f{i}.lisp") for i, t in enumerate(texts)], IMPLEMENTED)


def names(form) -> list[str]:
    out: list[str] = []

    def walk(f) -> None:
        if isinstance(f, Symbol):
            out.append(f.name)
        elif isinstance(f, SList):
            for i in f.items:
                walk(i)

    walk(form)
    return out


def load(tmp_path, *texts: str, entry: str | None = None, strict: bool = False):
    paths = []
    for i, text in enumerate(texts):
        p = tmp_path / f"f{i}.lisp"
        p.write_text(text, encoding="utf-8")
        paths.append(p)
    return load_plan_files(paths, entry=entry, strict=strict)


def test_the_modelled_packages_are_one_table_with_nicknames() -> None:
    packages = Packages()
    for nick, full in [
        ("CPL", "CRAM-LANGUAGE"),
        ("DESIG", "CRAM-DESIGNATORS"),
        ("EXE", "CRAM-EXECUTIVE"),
        ("CL-TF", "CL-TRANSFORMS"),
        ("BTR", "CRAM-BULLET-REASONING"),
        ("CL", "COMMON-LISP"),
    ]:
        found = packages.find(nick)
        assert found is not None and found.name == full
    assert "ROSLISP" in MODELLED and "CRAM-TF" in MODELLED
    assert "PERFORM" in MODELLED["CRAM-EXECUTIVE"][1]


def test_own_make_pose_is_not_cl_transforms_make_pose(tmp_path) -> None:
    text = """
    (defpackage :plan (:use :cl :desig))
    (in-package :plan)
    (defun make-pose (x) (list :mine x))
    (defun main ()
      (list (make-pose 1)
            (cl-transforms:x (cl-transforms:origin
              (cl-transforms:make-pose (cl-transforms:make-3d-vector 7 8 9)
                                       (cl-transforms:make-identity-rotation))))))
    """
    loaded = load(tmp_path, text, entry="main")
    assert not loaded.errors
    assert "PLAN::MAKE-POSE" in loaded.program.functions
    trace = run(loaded.program, loaded.entry, [], world=None)
    from seecer.cpl.forms import Keyword

    assert trace.result == ((Keyword("MINE"), 1), 7)


def test_a_file_without_defpackage_keeps_the_old_meaning(tmp_path) -> None:
    # no package defined: an open package using CL and every modelled one
    loaded = load(tmp_path, "(in-package :shopping-demo)\n(defun car (x) x)\n")
    assert [e.message for e in loaded.errors] == ["cannot redefine the builtin CAR"]
    loaded = load(
        tmp_path, "(in-package :demo)\n(defun make-pose (x) x)\n(defun main () (make-pose 2))"
    )
    assert not loaded.errors and "DEMO::MAKE-POSE" in loaded.program.functions
    assert run(loaded.program, "DEMO::MAKE-POSE", [3], world=None).result == 3


def test_qualified_call_of_the_same_name_is_the_other_package(tmp_path) -> None:
    text = """
    (defpackage :demo (:use :cl))
    (in-package :demo)
    (defun park-arms () (pp-plans::park-arms))
    (defun main () (park-arms))
    """
    loaded = load(tmp_path, text, entry="main")
    assert not loaded.errors
    assert set(loaded.program.functions) == {"DEMO::PARK-ARMS", "MAIN"}
    assert [(x.name, x.shown) for x in loaded.externals] == [("PARK-ARMS", "PP-PLANS:PARK-ARMS")]
    assert loaded.program.externals == {"PARK-ARMS": "pp-plans:park-arms"}
    # both read: each package has its own function, and the call goes across
    other = """
    (defpackage :cram-mobile-pick-place-plans (:nicknames :pp-plans) (:use :cl))
    (in-package :pp-plans)
    (defun park-arms () 42)
    """
    loaded = load(tmp_path, other, text, entry="demo::main")
    assert not loaded.errors and not loaded.externals
    assert set(loaded.program.functions) == {
        "CRAM-MOBILE-PICK-PLACE-PLANS::PARK-ARMS",
        "DEMO::PARK-ARMS",
        "MAIN",
    }
    assert run(loaded.program, loaded.entry, [], world=None).result == 42


def test_defpackage_options() -> None:
    res = resolved(
        """
        (defpackage :lib (:use :cl) (:export #:helper "SHARED"))
        (in-package :lib)
        (defun helper () 1)
        (defun shared () 2)
        (defun internal () 3)
        """,
        """
        (defpackage #:app
          (:nicknames #:application)
          (:use #:common-lisp #:lib)
          (:shadow #:shared)
          (:import-from #:lib #:internal)
          (:shadowing-import-from :cl-transforms #:x))
        (in-package :application)
        (defun shared () (list (helper) (internal) (x 1)))
        """,
    )
    packages = res.packages
    app = packages.find("APPLICATION")
    assert app is not None and app.name == "APP" and app.uses == ["COMMON-LISP", "LIB"]
    assert packages.home(app, "HELPER") == "LIB"  # inherited: exported by a used package
    assert packages.home(app, "INTERNAL") == "LIB"  # imported
    assert packages.home(app, "SHARED") == "APP"  # shadowed
    assert packages.home(app, "X") == "CL-TRANSFORMS"
    assert packages.home(app, "CAR") == "COMMON-LISP"
    last = res.forms[-1]
    # the two SHAREDs are different functions; HELPER and INTERNAL are LIB's
    assert names(last)[:2] == ["DEFUN", "APP::SHARED"]
    assert "HELPER" in names(last) and "INTERNAL" in names(last)
    assert res.function_name("shared") == "APP::SHARED"
    assert res.function_name("lib::shared") == "LIB::SHARED"
    assert res.function_name("lib:helper") == "HELPER"


def test_in_package_is_per_file_and_entry_uses_the_last_one() -> None:
    res = resolved(
        "(defpackage :a (:use :cl))\n(in-package :a)\n(defun main () 1)",
        "(defpackage :b (:use :cl))\n(in-package :b)\n(defun main () 2)",
    )
    assert res.current == "B"
    assert res.function_name("main") == "B::MAIN"
    assert res.function_name("a::main") == "A::MAIN"
    # a file that does not say in-package starts in cl-user again
    res = resolved("(defpackage :a (:use :cl))\n(in-package :a)", "(defun f () 1)")
    assert res.current == "COMMON-LISP-USER"


def test_unqualified_cpl_names_need_the_package_used(tmp_path) -> None:
    # a package that does not use cram-executive: `perform` is its own symbol, an external
    text = (
        "(defpackage :p (:use :cl))\n(in-package :p)\n"
        "(defun perform (x) x)\n(defun main () (perform 1))"
    )
    loaded = load(tmp_path, text, entry="main")
    assert not loaded.errors and "P::PERFORM" in loaded.program.functions


def test_bad_defpackage_is_located() -> None:
    with pytest.raises(CplError, match="unsupported DEFPACKAGE option :FROB") as info:
        resolved("(defpackage :p\n  (:frob 1))")
    assert info.value.span.line == 2
    with pytest.raises(CplError, match="IN-PACKAGE takes one package name"):
        resolved("(in-package)")
