"""The Python API at the package top: `seecer.verify_plan`, `verify_sequence`,
`load_domain`, typed reports; the README's API examples; the pdoc reference."""

from __future__ import annotations

import importlib.util
import json
import re
import warnings
from pathlib import Path

import jsonschema
import pytest

import seecer
from seecer import SeecerError, Verdict

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"
SCHEMA = json.loads((ROOT / "docs" / "json-schema.json").read_text())


def test_verdict_prints_its_name_and_keeps_its_order(capsys) -> None:
    print(Verdict.UNSAFE, Verdict.UNKNOWN, Verdict.SAFE)
    assert capsys.readouterr().out == "unsafe unknown safe\n"
    assert f"{Verdict.SAFE:>6}" == "  safe"
    assert Verdict.UNSAFE < Verdict.UNKNOWN < Verdict.SAFE
    assert min(Verdict.SAFE, Verdict.UNSAFE) is Verdict.UNSAFE


def test_sequence_actions_as_strings_or_tuples() -> None:
    as_text = seecer.verify_sequence(VAC / "vacuum.e", ["Left", "Clean", "Right", "Clean"])
    as_tuples = seecer.verify_sequence(
        str(VAC / "vacuum.e"), [("Left",), ("Clean",), ["Right"], "Clean()"]
    )
    for r in (as_text, as_tuples):
        assert r.verdict is Verdict.UNSAFE and str(r.verdict) == "unsafe"
        assert r.failing == ["NoCleanWhenClean"]
        assert [p.status for p in r.properties] == ["holds", "fails"]
        assert len(r.counterexamples) == 1
        assert r.counterexamples[0].violations[0].time == 1
    # Tuples with arguments, against the supermarket (its events take constants).
    r = seecer.verify_sequence(
        SUPER / "shopping.e", [("Going", "DetectionPose"), ("Detecting", "Dove")], only=["NoError"]
    )
    assert r.verdict is Verdict.SAFE
    assert [a.shown for a in r.result.actions] == ["Going(DetectionPose)", "Detecting(Dove)"]


def test_sequence_on_a_loaded_domain_and_bad_tuples() -> None:
    dom = seecer.load_domain(VAC / "vacuum.e")
    assert (
        seecer.verify_sequence(dom, ["Left", "Clean"], only=["AllClean"]).verdict is Verdict.UNSAFE
    )
    assert (
        seecer.verify_sequence(dom, ["Left", "Clean"], only=["AllClean"]).verdict is Verdict.UNSAFE
    )
    with pytest.raises(SeecerError, match="action 1"):
        seecer.verify_sequence(dom, [(1, 2)])
    with pytest.raises(SeecerError, match="unknown event 'Jump'"):
        seecer.verify_sequence(dom, [("Jump",)])
    # The lower-level function takes tuples too (it used to crash on them).
    from seecer.verify.sequence import verify_sequence

    assert (
        verify_sequence(dom, [("Left",), ("Clean",)], only=["AllClean"]).verdict is Verdict.UNSAFE
    )


def test_verify_plan_reports() -> None:
    r = seecer.verify_plan(
        VAC / "vacuum_mutant_no_second_clean.lisp", VAC / "vacuum_plan.e", merge_assignments=False
    )
    assert r.verdict is Verdict.UNSAFE and r.exit_code == 1
    assert r.failing == ["AllClean"]
    assert r.counterexamples[0].actions[4] == ["Detect()"]
    data = r.to_json()
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    assert data["verdict"] == "unsafe"
    html = r._repr_html_()
    assert html.startswith("<!DOCTYPE html>") and 'data-verdict="unsafe"' in html
    assert r.to_sarif()["runs"][0]["results"][0]["ruleId"] == "AllClean"
    assert str(r) == "Unsafe: a property can fail: AllClean"
    safe = seecer.verify_plan(VAC / "vacuum.lisp", VAC / "vacuum_plan.e", only=["AllClean"])
    assert safe.verdict is Verdict.SAFE and safe.paths == 1 and safe.counterexamples == []
    split = seecer.verify_plan(
        VAC / "vacuum.lisp", VAC / "vacuum_plan.e", only=["AllClean"], merge_assignments=False
    )
    assert split.verdict is Verdict.SAFE and split.paths == 4


def test_verify_plan_limits_give_unknown() -> None:
    r = seecer.verify_plan(
        VAC / "vacuum.lisp", VAC / "vacuum_plan.e", max_paths=1, merge_assignments=False
    )
    assert r.verdict is Verdict.UNKNOWN
    assert {p.status for p in r.properties} == {"unknown"}


def test_verify_plan_finds_the_binding_beside_the_environment() -> None:
    r = seecer.verify_plan(SUPER / "shopping_demo_mod2.lisp", SUPER / "shopping.e")
    assert r.verdict is Verdict.UNSAFE
    assert r.failing == ["NoError", "IntendedEffects", "AllOnTable"]  # in file order


def test_an_inconsistency_is_an_error_without_python_reprs(tmp_path: Path) -> None:
    env = tmp_path / "broken.e"
    env.write_text(
        f"load {VAC / 'vacuum_plan.e'}\n"
        "[time] Happens(Clean,time) -> HoldsAt(Dirty(1),time+1) & !HoldsAt(Dirty(1),time+1).\n"
    )
    with pytest.raises(SeecerError) as info:
        seecer.verify_plan(VAC / "vacuum_mutant_blind.lisp", env)
    text = str(info.value)
    assert "contradicts the plan's actions at timepoint 1" in text
    assert "(actions 0: Left(); 1: Clean(); 2: Right(); 3: Clean())" in text
    assert "{" not in text  # it printed the Python dict of the actions


def readme_api_examples() -> list[str]:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Reports: HTML, JSON, SARIF, Python", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_readme_api_examples_run(monkeypatch, capsys) -> None:
    examples = readme_api_examples()
    assert examples, "the README section has Python examples"
    monkeypatch.chdir(ROOT)
    for code in examples:
        exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    out = capsys.readouterr().out
    assert "unsafe" in out


def test_pdoc_reference_builds(tmp_path: Path) -> None:
    pytest.importorskip("pdoc", reason="pdoc not installed (pip install -e '.[test]')")
    spec = importlib.util.spec_from_file_location("build_api", ROOT / "docs" / "build_api.py")
    assert spec is not None and spec.loader is not None
    build_api = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(build_api)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # pdoc on annotations it cannot resolve
        index = build_api.build(tmp_path)
    assert index.exists()
    top = (tmp_path / "seecer.html").read_text()
    for name in ("verify_plan", "verify_sequence", "load_domain", "Verdict", "PlanReport"):
        assert name in top
