"""The shared `--json` schema: one golden object per command, each checked against
docs/json-schema.json; errors as JSON; the deprecated aliases.

Golden files are the output with the volatile keys (timings, solver calls,
version) taken out; `SEECER_UPDATE_GOLDEN=1` rewrites them.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import jsonschema
import pytest

from seecer import __version__
from seecer.cli import main

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden"
SCHEMA = json.loads((ROOT / "docs" / "json-schema.json").read_text())
VOLATILE = {"seconds", "time_s", "grounding_s", "solving_s", "timings", "solver_calls", "version"}

CASES = {
    "dec": ["dec", "examples/dec/robot_delivery.e", "--models", "2"],
    "sequence": ["sequence", "examples/vacuum/vacuum.e", "Left", "Clean", "Right", "Clean"],
    "verify": [
        "verify",
        "examples/vacuum/vacuum_mutant_no_second_clean.lisp",
        "--env",
        "examples/vacuum/vacuum_plan.e",
    ],
}


def run_json(capsys, argv: list[str]) -> tuple[int, dict]:
    code = main([*argv, "--json"])
    data = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    return code, data


def stable(data: dict) -> dict:
    """The output without timings, and with seecer's own files named relative to the
    checkout (the built-in foundations are read from wherever seecer is installed)."""
    text = json.dumps({k: v for k, v in data.items() if k not in VOLATILE})
    return json.loads(text.replace(str(ROOT) + "/", ""))


@pytest.mark.parametrize("command", sorted(CASES))
def test_golden(command: str, capsys, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    code, data = run_json(capsys, CASES[command])
    assert code == {"dec": 0, "sequence": 1, "verify": 1}[command]
    assert data["version"] == __version__
    assert isinstance(data["seconds"], float)
    path = GOLDEN / f"{command}.json"
    if os.environ.get("SEECER_UPDATE_GOLDEN"):
        path.write_text(json.dumps(stable(data), indent=2, sort_keys=True) + "\n")
    assert stable(data) == json.loads(path.read_text())


def test_shared_keys_agree_with_the_old_ones(capsys, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    _, v = run_json(capsys, CASES["verify"])
    assert v["seconds"] == v["time_s"] and v["deprecated"] == {"time_s": "seconds"}
    assert [(p["name"], p["status"], p["location"]) for p in v["properties"]] == [
        ("AllClean", "fails", "examples/vacuum/vacuum.e:41:1"),
        ("NoCleanWhenClean", "holds", "examples/vacuum/vacuum.e:43:1"),
        ("NoRuntimeError", "holds", ""),
        ("NoUncaughtFailure", "holds", ""),
    ]
    assert v["counterexamples"][0]["action_locations"]["2"] == [
        "examples/vacuum/vacuum_mutant_no_second_clean.lisp:7:5"
    ]
    _, s = run_json(capsys, CASES["sequence"])
    assert s["reason"] is None and s["reasons"] == []
    _, d = run_json(capsys, CASES["dec"])
    assert d["verdict"] == "satisfiable" and d["seconds"] == d["timings"]["total_s"]


def test_safe_verify_proves_every_property(capsys, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    code, data = run_json(
        capsys, ["verify", "examples/vacuum/vacuum.lisp", "--env", "examples/vacuum/vacuum_plan.e"]
    )
    assert code == 0 and data["verdict"] == "safe"
    assert {p["status"] for p in data["properties"]} == {"holds"}


def test_errors_come_out_as_json(tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.e"
    bad.write_text("sort room\nfluent Dirty(room\n")
    code = main(["dec", str(bad), "--json"])
    out, err = capsys.readouterr()
    assert code == 2
    data = json.loads(out)
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    assert data["error"]["file"] == str(bad) and data["error"]["line"] == 2
    assert isinstance(data["error"]["col"], int) and data["error"]["message"]
    assert err.startswith(f"{bad}:2:")  # the text on stderr is kept

    code = main(["sequence", str(ROOT / "examples/vacuum/vacuum.e"), "Jump", "--json"])
    out, _ = capsys.readouterr()
    assert code == 2
    data = json.loads(out)
    assert data["error"]["file"] is None and "unknown event 'Jump'" in data["error"]["message"]


def test_an_inconsistency_is_one_json_object(tmp_path: Path, capsys) -> None:
    env = tmp_path / "env.e"
    env.write_text(
        "load foundations/Root.e\nload foundations/EC.e\nfluent On\nevent Go\n"
        "[time] !HoldsAt(On,time).\n[time] Initiates(Go,On,time).\n"
        "safety Off: [time] !HoldsAt(On,time).\n"
    )
    code = main(["sequence", str(env), "Go", "--json"])
    out, _ = capsys.readouterr()
    assert code == 2
    data = json.loads(out)  # exactly one object: no error object after it
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    assert data["verdict"] == "inconsistent"


def test_argument_errors_come_out_as_json(capsys) -> None:
    code = main(["verify", "plan.lisp", "--format", "json"])
    out, err = capsys.readouterr()
    assert code == 2
    data = json.loads(out)
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    assert data["error"]["message"] == "the following arguments are required: --env"
    assert "usage: seecer verify" in err
