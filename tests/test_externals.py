"""Externals are abstracted soundly: a plan that depends on a function defined nowhere is
never Safe when some value of that function breaks a property.

Oracle: every way of replacing the external calls by concrete values (NIL / T, or two
keywords), each variant run concretely from every initial state (`plan_oracle`, which
shares nothing with the symbolic executor but the designator conventions).  The
symbolic verdict of the plan with the externals must be Unsafe iff some variant fails,
or Unknown where the plan needs more of the value than its truth (never Safe then).
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest
from plan_oracle import oracle

from seecer.cli import main
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parent.parent
ENV = ROOT / "examples" / "vacuum" / "vacuum_plan.e"

HELPERS = """
(defun clean-if-dirty ()
  (when (exe:perform (desig:a motion (type detect)))
    (exe:perform (desig:an action (type clean)))))
(defun go-left () (exe:perform (desig:an action (type left))))
(defun go-right () (exe:perform (desig:an action (type right))))
(defun clean () (exe:perform (desig:an action (type clean))))
"""

# Each "@" is one call of an external; the variants put a value in each.
TEMPLATES = {
    "guarded-clean": "(go-left) (when @ (clean)) (go-right) (clean-if-dirty)",
    "one-value-used-twice": (
        "(let ((v @)) (go-left) (if v (clean-if-dirty) (clean)) (go-right) (when v (clean)))"
    ),
    "two-calls": "(go-left) (when @ (clean-if-dirty)) (go-right) (when @ (clean-if-dirty))",
    "ignored": "@ (go-left) (clean-if-dirty) (go-right) (list @ (clean-if-dirty))",
    "skips-the-work": "(go-left) (unless @ (clean-if-dirty)) (go-right) (clean-if-dirty)",
    # kept in a list and taken out again: list functions do not look at the elements
    "inside-a-list": (
        "(let ((l (list 1 @))) (go-left) (when (second l) (clean))"
        " (go-right) (unless (null (rest l)) (clean-if-dirty)))"
    ),
    # a pure branch that could be merged into one value: the external's side may be NIL
    "merged-branch": (
        "(go-left) (let ((v (if (exe:perform (desig:a motion (type detect))) :dirty @)))"
        " (unless v (clean)))"
    ),
}


def _plan(body: str, values: list[str]) -> str:
    parts = body.split("@")
    text = parts[0]
    for value, rest in zip(values, parts[1:], strict=True):
        text += value + rest
    return HELPERS + f"(defun main () {text})\n"


def _symbolic(tmp_path: Path, name: str, text: str, capsys) -> tuple[int, dict]:
    plan = tmp_path / f"{name}.lisp"
    plan.write_text(text, encoding="utf-8")
    code = main(["verify", str(plan), "--env", str(ENV), "--json", "--all"])
    captured = capsys.readouterr()
    assert "note: external function btr:simulate" in captured.err
    return code, json.loads(captured.out)


def _variants(tmp_path: Path, name: str, body: str, values: tuple[str, ...]) -> list:
    runs = []
    for combo in itertools.product(values, repeat=body.count("@")):
        plan = tmp_path / f"{name}-{'-'.join(v.strip(':') for v in combo)}.lisp"
        plan.write_text(_plan(body, list(combo)), encoding="utf-8")
        runs.extend(oracle(plan, ENV))
    return runs


@pytest.mark.parametrize("name", sorted(TEMPLATES))
def test_a_branch_on_an_external_explores_both_sides(tmp_path, capsys, name: str) -> None:
    body = TEMPLATES[name]
    code, data = _symbolic(
        tmp_path, name, _plan(body, ["(btr:simulate 1)"] * body.count("@")), capsys
    )
    runs = _variants(tmp_path, name, body, ("nil", "t"))
    concrete_unsafe = any(r.verdict is Verdict.UNSAFE for r in runs)
    expected = "unsafe" if concrete_unsafe else "safe"
    assert data["verdict"] == expected, (data.get("reasons"), [r.failing for r in runs])
    assert code == (1 if concrete_unsafe else 0)
    if concrete_unsafe:
        failing = {v["property"] for cx in data["counterexamples"] for v in cx["violations"]}
        # (a path ends at its first violation, so it may show fewer than the variants)
        assert failing and failing <= {p for r in runs for p in r.failing}
        # the counterexample names the external's decision on the path
        steps = [step for cx in data["counterexamples"] for step in cx["path"]]
        assert any("external btr:simulate" in str(step) for step in steps) or name == "ignored"


def test_the_templates_cover_both_answers(tmp_path) -> None:
    """The oracle agrees some templates fail and some do not (the test can fail)."""
    outcomes = {}
    for name in ("ignored", "skips-the-work"):
        runs = _variants(tmp_path, name, TEMPLATES[name], ("nil", "t"))
        outcomes[name] = any(r.verdict is Verdict.UNSAFE for r in runs)
    assert outcomes == {"ignored": False, "skips-the-work": True}


def test_a_value_the_plan_inspects_is_never_safe(tmp_path, capsys) -> None:
    # the plan compares the external's value: it cannot branch on truth alone
    body = "(go-left) (when (eq @ :dirty) (clean-if-dirty)) (go-right) (clean-if-dirty)"
    code, data = _symbolic(tmp_path, "inspect", _plan(body, ["(btr:simulate 1)"]), capsys)
    runs = _variants(tmp_path, "inspect", body, (":dirty", ":clean"))
    assert any(r.verdict is Verdict.UNSAFE for r in runs)  # :clean leaves room 1 dirty
    assert data["verdict"] in ("unknown", "unsafe") and code in (1, 3)
    if data["verdict"] == "unknown":
        assert any("depends on the external btr:simulate" in r for r in data["reasons"])


def test_recursion_through_another_package_is_unknown_never_a_crash(tmp_path, capsys) -> None:
    plan = tmp_path / "rec.lisp"
    plan.write_text(
        "(defpackage :demo (:use :cl :cram-executive :cram-designators))\n"
        "(in-package :demo)\n"
        "(defun park-arms () (pp-plans::park-arms))\n"
        "(defun spin (n) (spin (+ n 1)))\n"
        "(defun main () (park-arms) (perform (an action (type left))) (spin 0))\n",
        encoding="utf-8",
    )
    assert main(["verify", str(plan), "--env", str(ENV)]) == 3
    captured = capsys.readouterr()
    assert "calls nested deeper than 5000" in captured.out
    assert "internal error" not in captured.err


def _verdict(tmp_path: Path, capsys, name: str, body: str, binding: str | None = None) -> dict:
    plan = tmp_path / f"{name}.lisp"
    plan.write_text(HELPERS + f"(defun main () {body})\n", encoding="utf-8")
    argv = ["verify", str(plan), "--env", str(ENV), "--json", "--all"]
    if binding is not None:
        toml = tmp_path / f"{name}.toml"
        toml.write_text(binding, encoding="utf-8")
        argv += ["--binding", str(toml)]
    main(argv)
    data = json.loads(capsys.readouterr().out)
    return {
        "verdict": data["verdict"],
        "actions": [cx["actions"] for cx in data["counterexamples"]],
    }


@pytest.mark.parametrize(
    ("spec", "value"),
    [('"t"', "t"), ('"nil"', "nil"), ("{ value = false }", "nil"), ("3", "3")],
)
def test_binding_fixes_an_external_value(tmp_path, capsys, spec: str, value: str) -> None:
    body = "(go-left) (when @ (clean)) (go-right) (clean-if-dirty)"
    fixed = _verdict(
        tmp_path,
        capsys,
        "fixed",
        body.replace("@", "(btr:simulate 1)"),
        f'[externals]\n"btr:simulate" = {spec}\n',
    )
    assert fixed == _verdict(tmp_path, capsys, "literal", body.replace("@", value))


def test_binding_makes_an_external_an_event(tmp_path, capsys) -> None:
    body = "(go-left) @ (go-right) (clean-if-dirty)"
    as_event = _verdict(
        tmp_path,
        capsys,
        "event",
        body.replace("@", "(pp-plans::wipe)"),
        '[externals]\n"PP-PLANS::WIPE" = { event = "Clean" }\n',
    )
    performed = _verdict(tmp_path, capsys, "perform", body.replace("@", "(clean)"))
    assert as_event == performed and performed["verdict"] == "unsafe"


def test_binding_externals_are_checked(tmp_path, capsys) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text(HELPERS + "(defun main () (btr:simulate) (go-left))\n", encoding="utf-8")
    for toml, message in [
        ('[externals]\n"btr:other" = 1\n', "the plan calls no such external"),
        ('[externals]\n"btr:simulate" = { dec = "X", event = "Y" }\n', "exactly one of"),
        ('[externals]\n"btr:simulate" = "(unclosed"\n', "never closed"),
        ('[externals]\n"btr:simulate" = [1, 2]\n', "give a string, number or table"),
    ]:
        path = tmp_path / "b.toml"
        path.write_text(toml, encoding="utf-8")
        assert main(["verify", str(plan), "--env", str(ENV), "--binding", str(path)]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err


ROOMS = """\
load foundations/Root.e
load foundations/EC.e
sort place
place Kitchen, Hall, Lab
fluent At(place)
event GoTo(place)
[place1,place2,time] HoldsAt(At(place1),time) & HoldsAt(At(place2),time) -> place1=place2.
[place,time] Initiates(GoTo(place),At(place),time).
[place1,place2,time] HoldsAt(At(place1),time) & place1!=place2 ->
  Terminates(GoTo(place2),At(place1),time).
HoldsAt(At(Kitchen),0).
safety NeverInLab: [time] !HoldsAt(At(Lab),time).
"""


def test_an_external_as_a_designator_property_ranges_over_the_sort(tmp_path, capsys) -> None:
    env = tmp_path / "rooms.e"
    env.write_text(ROOMS, encoding="utf-8")

    def verify(body: str, binding: str | None = None) -> tuple[int, dict]:
        plan = tmp_path / "p.lisp"
        plan.write_text(f"(defun main () {body})\n", encoding="utf-8")
        argv = ["verify", str(plan), "--env", str(env), "--json", "--all"]
        if binding is not None:
            (tmp_path / "b.toml").write_text(binding, encoding="utf-8")
            argv += ["--binding", str(tmp_path / "b.toml")]
        code = main(argv)
        return code, json.loads(capsys.readouterr().out)

    go = "(exe:perform (desig:an action (type go-to) (place {})))"
    # the oracle: each constant written in the plan
    literal = {p: verify(go.format(p))[1]["verdict"] for p in (":kitchen", ":hall", ":lab")}
    assert literal == {":kitchen": "safe", ":hall": "safe", ":lab": "unsafe"}
    # CRAM reads a list in a designator as data, so the external's value is bound first
    picked = "(let ((?p (cram-tf:pick-a-place))) {})".format(go.format("?p"))
    code, data = verify(picked)
    assert (code, data["verdict"]) == (1, "unsafe")
    assert data["counterexamples"][0]["actions"] == {"0": ["GoTo(Lab)"]}
    # pinned by the binding to a safe place, it is Safe
    code, data = verify(picked, '[externals]\n"cram-tf:pick-a-place" = ":hall"\n')
    assert (code, data["verdict"]) == (0, "safe")
    # the same external value twice: one choice, so going there twice is still one place
    twice = "(let ((?p (cram-tf:pick-a-place))) {} {})".format(go.format("?p"), go.format("?p"))
    code, data = verify(twice)
    assert data["verdict"] == "unsafe" and data["paths"] == 3


def test_a_builtin_on_an_external_value_gives_another_one(tmp_path, capsys) -> None:
    # EQ of a symbolic detection result and an external's value: never decided by
    # identity; its result is a fresh external value, so both sides are explored
    body = "(go-left) (when (eq (exe:perform (desig:a motion (type detect))) @) (clean))"
    code, data = _symbolic(tmp_path, "eq", _plan(body, ["(btr:simulate)"]), capsys)
    runs = _variants(tmp_path, "eq", body, ("nil", "t"))
    assert any(r.verdict is Verdict.UNSAFE for r in runs)  # NIL: cleans a clean room
    assert (code, data["verdict"]) == (1, "unsafe")
    steps = [str(step) for cx in data["counterexamples"] for step in cx["path"]]
    assert any("external btr:simulate via eq" in step for step in steps), steps
