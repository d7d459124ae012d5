"""`--format sarif`: SARIF 2.1.0 logs of verify and sequence, validated against the
published OASIS schema (tests/data/sarif-schema-2.1.0.json, see tests/data/README.md)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from seecer.cli import main

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
SUPER = ROOT / "examples" / "supermarket"
SCHEMA = json.loads((ROOT / "tests" / "data" / "sarif-schema-2.1.0.json").read_text())


def sarif(capsys, *argv: str) -> tuple[int, dict]:
    code = main([*argv, "--format", "sarif"])
    log = json.loads(capsys.readouterr().out)
    jsonschema.Draft4Validator(SCHEMA).validate(log)
    return code, log


def where(loc: dict) -> tuple[str, int]:
    p = loc["physicalLocation"]
    return p["artifactLocation"]["uri"], p["region"]["startLine"]


def test_schema_is_the_published_one() -> None:
    assert SCHEMA["title"].startswith("Static Analysis Results Format (SARIF) Version 2.1.0")
    jsonschema.Draft4Validator.check_schema(SCHEMA)
    with pytest.raises(jsonschema.ValidationError):  # the schema rejects a broken log
        jsonschema.Draft4Validator(SCHEMA).validate({"version": "2.1.0", "runs": [{}]})


def test_verify_vacuum_mutant(capsys) -> None:
    plan = VAC / "vacuum_mutant_no_second_clean.lisp"
    code, log = sarif(
        capsys, "verify", str(plan), "--env", str(VAC / "vacuum_plan.e"), "--no-merge-assignments"
    )
    assert code == 1
    run = log["runs"][0]
    assert [r["id"] for r in run["tool"]["driver"]["rules"]] == [
        "AllClean",
        "NoCleanWhenClean",
        "NoRuntimeError",
        "NoUncaughtFailure",
    ]
    assert run["invocations"][0]["exitCode"] == 1
    (result,) = run["results"]
    assert result["ruleId"] == "AllClean" and result["level"] == "error"
    # The goal fails at the end: located at the last perform (line 9), the
    # property's own line is a related location, and so is the path's decision.
    assert where(result["locations"][0]) == (plan.as_uri(), 9)
    related = [where(r) for r in result["relatedLocations"]]
    assert related == [((VAC / "vacuum.e").as_uri(), 41), (plan.as_uri(), 6)]


def test_verify_supermarket_mutant_lands_on_the_perform(capsys) -> None:
    plan = SUPER / "shopping_demo_mod1.lisp"
    code, log = sarif(
        capsys, "verify", str(plan), "--env", str(SUPER / "shopping.e"), "--no-merge-assignments"
    )
    assert code == 1
    results = {r["ruleId"]: r for r in log["runs"][0]["results"]}
    # Every property that can fail (AllOnTable too: the search goes on past the
    # first counterexample; `seecer sequence` confirms its actions break it).
    assert sorted(results) == ["AllOnTable", "IntendedEffects", "NoError"]
    lines = plan.read_text().splitlines()
    for r in results.values():
        uri, line = where(r["locations"][0])
        assert uri == plan.as_uri()
        assert "exe:perform" in lines[line - 1] or "(perform" in lines[line - 1]
    # Error holds at 15: raised by the action at 14, PickingUp(Left, Dove).
    assert "action at timepoint 14: PickingUp(Left, Dove)" in results["NoError"]["message"]["text"]


def test_safe_has_no_results(capsys) -> None:
    code, log = sarif(
        capsys, "verify", str(VAC / "vacuum.lisp"), "--env", str(VAC / "vacuum_plan.e")
    )
    assert code == 0
    assert log["runs"][0]["results"] == []
    assert log["runs"][0]["properties"]["verdict"] == "safe"


def test_sequence_from_an_actions_file(tmp_path: Path, capsys) -> None:
    acts = tmp_path / "acts.txt"
    acts.write_text("Left\n; then clean room 1\nClean\n\nRight\nClean\n")
    code, log = sarif(capsys, "sequence", str(VAC / "vacuum.e"), "--actions", str(acts))
    assert code == 1
    (result,) = log["runs"][0]["results"]
    assert result["ruleId"] == "NoCleanWhenClean"
    # Cleaning the clean room 1 at timepoint 1 is the action on line 3 of the file.
    uri, line = where(result["locations"][0])
    assert uri == acts.as_uri() and line == 3
    assert where(result["relatedLocations"][0]) == ((VAC / "vacuum.e").as_uri(), 43)


def test_sequence_from_the_command_line_is_located_at_the_property(capsys) -> None:
    code, log = sarif(capsys, "sequence", str(VAC / "vacuum.e"), "Left", "Clean", "Right", "Clean")
    assert code == 1
    (result,) = log["runs"][0]["results"]
    assert where(result["locations"][0]) == ((VAC / "vacuum.e").as_uri(), 43)


def test_relative_paths_stay_relative(capsys, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    code, log = sarif(capsys, "sequence", "examples/vacuum/vacuum.e", "Left", "Clean")
    assert code == 1
    results = {r["ruleId"]: r for r in log["runs"][0]["results"]}
    assert sorted(results) == ["AllClean", "NoCleanWhenClean"]
    assert where(results["NoCleanWhenClean"]["locations"][0]) == ("examples/vacuum/vacuum.e", 43)
    assert where(results["AllClean"]["locations"][0]) == ("examples/vacuum/vacuum.e", 41)
