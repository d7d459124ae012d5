"""The expander's contract with the special forms (`seecer.cpl.context`) and the one list
of top-level-only forms (`seecer.cpl.toplevel`): every such form nested in a body gives
the same located error, through the expander API and through `seecer check` (exit 2)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from seecer.cli import main
from seecer.cpl.context import ExpansionContext
from seecer.cpl.errors import CplError
from seecer.cpl.expand import Expander, expand_program
from seecer.cpl.reader import read_text
from seecer.cpl.toplevel import TOP_LEVEL_ONLY

CPL = Path(__file__).resolve().parents[1] / "src" / "seecer" / "cpl"


def nested(name: str) -> str:
    return f"(defun f ()\n  ({name.lower()} x 1))\n"


@pytest.mark.parametrize("name", TOP_LEVEL_ONLY)
def test_a_nested_top_level_form_is_a_located_error(name: str) -> None:
    with pytest.raises(CplError) as info:
        expand_program(read_text(nested(name), "t.lisp"))
    assert str(info.value) == f"t.lisp:2:3: {name} is only allowed at top level"


def test_the_list_names_every_definition_the_expander_knows() -> None:
    expected = {
        "DEFUN", "DEF-CRAM-FUNCTION", "DEF-TOP-LEVEL-CRAM-FUNCTION",
        "DEFVAR", "DEFPARAMETER", "DEFCONSTANT",
        "DEFMACRO", "DEFCLASS", "DEFGENERIC", "DEFMETHOD", "DEFSTRUCT", "DEFINE-CONDITION",
        "DEFPACKAGE", "IN-PACKAGE", "DECLAIM", "DEFTYPE", "PROCLAIM",
    }  # fmt: skip
    assert set(TOP_LEVEL_ONLY) == expected and len(TOP_LEVEL_ONLY) == len(expected)


def test_nested_defconstant_and_defvar_give_the_same_error_in_check(tmp_path, capsys) -> None:
    """`seecer check` reads leniently (unknown macros, externals); the two used to differ
    there: DEFCONSTANT was taken for an unknown macro, DEFVAR was top-level only."""
    lines = {}
    for name in ("defconstant", "defvar"):
        plan = tmp_path / f"{name}.lisp"
        plan.write_text(f"(defun main ()\n  ({name} *x* 1)\n  *x*)\n", encoding="utf-8")
        assert main(["check", str(plan)]) == 2
        out = capsys.readouterr().out.splitlines()
        assert out[0] == f"{plan}:2:3: {name.upper()} is only allowed at top level"
        lines[name] = out[0].replace(str(plan), "P").replace(name.upper(), "FORM")
    assert lines["defconstant"] == lines["defvar"] == "P:2:3: FORM is only allowed at top level"


def test_the_expander_implements_the_context() -> None:
    assert isinstance(Expander([]), ExpansionContext)


def _protocol_members() -> set[str]:
    own = vars(ExpansionContext)
    methods = {n for n, v in own.items() if callable(v) and not n.startswith("_")}
    return methods | set(own.get("__annotations__", {}))


def test_the_context_lists_exactly_what_the_special_forms_use() -> None:
    """Every `ex.member` the special-form modules use is in the protocol, and every
    member of the protocol is used by one (else the contract drifts either way)."""
    used: set[str] = set()
    for path in CPL.glob("*.py"):
        if path.name in ("expand.py", "load.py", "context.py"):
            continue  # the implementation, its lenient subclass, the protocol
        used |= set(re.findall(r"\b(?:self\.)?ex\.([a-z_]+)\b", path.read_text("utf-8")))
    assert used == _protocol_members()
    assert len(used) == 14


def test_no_special_form_module_imports_the_expander() -> None:
    importers = sorted(
        p.name
        for p in CPL.glob("*.py")
        if re.search(r"^\s*from seecer\.cpl\.expand import", p.read_text("utf-8"), re.M)
    )
    assert importers == ["__init__.py", "load.py"]
