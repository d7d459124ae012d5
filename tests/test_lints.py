"""Lints (warnings only) and messages without Python reprs."""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.cli import main
from seecer.cpl.reader import read_text
from seecer.dec.reasoner import load_domain
from seecer.verify.binding import Binding
from seecer.verify.lints import lint_plan

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"

PLAN = """(defun main ()
  (let ((place (exe:perform (desig:a motion (type detect) (speed :fast)))))
    (when (eq place :hal-shelf)
      (exe:perform (desig:an action (type clean))))
    (when (eq place 'quoted) nil)
    (print '(eq x :not-a-comparison))))
"""


def lints(text: str, env: Path, binding: Binding | None = None) -> list[str]:
    return lint_plan(read_text(text, "p.lisp"), load_domain(str(env)), binding or Binding())


def test_keyword_naming_no_constant_and_unread_property() -> None:
    found = lints(PLAN, VAC / "vacuum_plan.e")
    assert found == [
        "p.lisp:2:59: warning: designator property 'speed' is read by no argument of event "
        "Detect() (it has no effect on the verification; map it with [events.Detect] args = "
        "[...] in the binding, or list it there under ignore)",
        "p.lisp:3:21: warning: :HAL-SHELF names no constant of the environment (looked for "
        "HalShelf), so (EQ ... :HAL-SHELF) is false for every value the environment gives",
    ]


def test_close_constant_is_suggested_and_known_ones_pass() -> None:
    text = "(defun main () (list (eq x :midle-right) (eq x :middle-right) (eql y :dove)))"
    (found,) = lints(text, SUPER / "shopping.e")
    assert "p.lisp:1:28:" in found and "did you mean MiddleRight?" in found


def test_binding_args_and_ignore_are_read() -> None:
    text = "(defun main () (exe:perform (desig:a motion (type detect) (speed :fast))))"
    assert len(lints(text, VAC / "vacuum_plan.e")) == 1
    ignore = Binding(ignored={"Detect": ["speed"]})
    assert lints(text, VAC / "vacuum_plan.e", ignore) == []


@pytest.mark.parametrize(
    "plan",
    sorted(p.name for p in SUPER.glob("*.lisp")) + sorted(p.name for p in VAC.glob("*.lisp")),
)
def test_shipped_plans_have_no_warnings(plan: str) -> None:
    if (VAC / plan).exists():
        env, binding = VAC / "vacuum_plan.e", Binding()
    else:
        env = SUPER / ("shopping.e" if plan.startswith("shopping") else "shelf_filling.e")
        binding = Binding.load(str(SUPER / "binding.toml"))
    base = VAC if (VAC / plan).exists() else SUPER
    assert lints((base / plan).read_text(), env, binding) == []


def test_warnings_go_to_stderr_and_change_no_verdict(tmp_path: Path, capsys) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text(PLAN)
    code = main(["verify", str(plan), "--env", str(VAC / "vacuum_plan.e"), "--only", "AllClean"])
    out, err = capsys.readouterr()
    assert code == 1 and out.startswith("Unsafe: a property can fail: AllClean")
    assert f"{plan}:3:21: warning: :HAL-SHELF names no constant" in err


def test_type_errors_print_lisp_values(tmp_path: Path, capsys) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text(
        "(defun main ()\n  (let ((x (+ :hall-shelf 1)))\n"
        "    (exe:perform (desig:an action (type left)))))\n"
    )
    # A reachable run-time error fails the built-in property NoRuntimeError (exit 1).
    assert main(["verify", str(plan), "--env", str(VAC / "vacuum_plan.e")]) == 1
    captured = capsys.readouterr()
    out = captured.out + captured.err
    assert f"{plan}:2:12: +: not a number: :HALL-SHELF" in out
    assert "Keyword(" not in out and "Span(" not in out


def test_only_naming_no_property_is_a_warning(capsys) -> None:
    """`verify --only` with a name of no property: a warning naming the properties and
    the built-ins; the run goes on (the other names, or every property) and the exit
    code is the verdict's."""
    plan, env = str(VAC / "vacuum_mutant_blind.lisp"), str(VAC / "vacuum_plan.e")
    has = (
        "(the environment has: AllClean, NoCleanWhenClean; built-in: NoRuntimeError, "
        "NoUncaughtFailure)"
    )
    code = main(["verify", plan, "--env", env, "--only", "Typo"])
    out, err = capsys.readouterr()
    assert code == 1
    assert f"warning: --only: no property named 'Typo' {has}; checking every property" in err
    assert out.startswith("Unsafe: a property can fail: NoCleanWhenClean\n")
    code = main(["verify", plan, "--env", env, "--only", "Typo", "--only", "Oops"])
    assert "no properties named 'Typo', 'Oops'" in capsys.readouterr().err
    safe = str(VAC / "vacuum.lisp")
    code = main(["verify", safe, "--env", env, "--only", "Typo", "--only", "NoRuntimeError"])
    out, err = capsys.readouterr()
    assert code == 0
    assert f"'Typo' {has}; it is ignored" in err
    assert "properties: NoRuntimeError (built-in)\n" in out


def test_only_lint_keeps_known_names() -> None:
    from seecer.verify.lints import only_lint

    dom = load_domain(str(VAC / "vacuum.e"))
    assert only_lint(dom, None) == (None, [])
    assert only_lint(dom, []) == (None, [])
    assert only_lint(dom, ["AllClean"]) == (["AllClean"], [])
    kept, warnings = only_lint(dom, ["X", "AllClean", "X"])
    assert kept == ["AllClean"] and len(warnings) == 1 and "named 'X' (" in warnings[0]
