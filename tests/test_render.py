"""The renderers: one module per output format, found by name; data flows one way.

`seecer.report.formats` maps a format's name to its module; each module's
`render(out)` gives exactly what the CLI writes to stdout (None: no document for
that kind of output). verify/dec/cpl/symex import nothing from the report layer.
"""

from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest

import seecer
from seecer.cli import main
from seecer.report import formats
from seecer.report import json as render_json
from seecer.report import text as render_text

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "seecer"
VAC = ROOT / "examples" / "vacuum"

LOWER = ("verify", "dec", "cpl", "symex")
UPPER = ("seecer.report", "seecer.api", "seecer.cli")


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
    return names


@pytest.mark.parametrize("layer", LOWER)
def test_lower_layers_import_no_renderer(layer: str) -> None:
    bad = {
        f"{path.relative_to(SRC)}: {name}"
        for path in (SRC / layer).rglob("*.py")
        for name in _imports(path)
        if name.startswith(UPPER) or name == "seecer.report"
    }
    assert bad == set()


def test_every_format_is_a_module_with_render() -> None:
    assert sorted(formats.FORMATS) == ["html", "json", "sarif", "text"]
    for name in formats.FORMATS:
        assert callable(formats.renderer(name))


def test_text_and_json_have_no_document_for_errors_in_text() -> None:
    out = formats.Output("error", seecer.SeecerError("bad"))
    assert formats.renderer("text")(out) is None
    assert formats.renderer("html")(out) is None and formats.renderer("sarif")(out) is None
    assert json.loads(formats.renderer("json")(out))["error"]["message"] == "bad"


def test_cli_prints_what_the_renderers_give(capsys) -> None:
    """stdout of `seecer sequence` is the text renderer's document, and `--json`
    the JSON renderer's (the API's `to_json`/`to_text` are the same functions)."""
    env = str(VAC / "vacuum.e")
    report = seecer.verify_sequence(env, ["Left", "Clean"])
    assert main(["sequence", env, "Left", "Clean"]) == 1
    out = capsys.readouterr().out
    assert out == render_text.sequence(report.result) + "\n" == report.to_text() + "\n"
    assert main(["sequence", env, "Left", "Clean", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    mine = report.to_json()
    assert mine.keys() == render_json.sequence(report.result).keys()
    assert data.pop("seconds") >= 0 and mine.pop("seconds") >= 0
    assert data == mine
    assert data["counterexamples"][0]["violations"][0]["property"] == "AllClean"


def test_one_counterexample_listing_for_sequences_and_plans() -> None:
    """`counterexample_lines` writes both: a plan's adds inputs, path and actions."""
    seq = seecer.verify_sequence(str(VAC / "vacuum.e"), ["Left", "Clean"]).result
    lines = render_text.counterexample_lines(1, seq.counterexamples[0])
    assert lines[0] == "counterexample 1:" and lines[1].startswith("  AllClean (goal) fails")
    assert not any(line.startswith("  actions:") for line in lines)
    plan = seecer.verify_plan(
        VAC / "vacuum_mutant_blind.lisp", VAC / "vacuum_plan.e", only=["NoCleanWhenClean"]
    ).result
    cx = plan.counterexamples[0]
    lines = render_text.counterexample_lines(1, cx.counterexample, cx)
    assert "  actions: 0: Left(); 1: Clean()" in lines  # the path stops at the violation
    assert lines[-len(cx.counterexample.listing()) - 1] == (
        "  timeline (true fluents at 0, then -F/+F changes and events):"
    )


def test_check_renders_in_both_formats(capsys) -> None:
    plan = str(VAC / "vacuum.lisp")
    assert main(["check", plan]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[-1].startswith("supported: ")
    assert main(["check", plan, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["ok"] is True and data["errors"] == [] and data["functions"] >= 1
