"""SARIF 2.1.0 logs of `verify` and `sequence` results, for CI systems and editors.

Each property is a rule; each failing property is one result (`level: error`),
located where the failure is caused, so an editor shows it on that line:

- `verify`: the plan line of the perform whose event leads to the failure: the
  action at the violation's timepoint t when the property is about events
  (`Happens(e,t)`), else the last action before t, which led into the failing
  state; with no timepoint, the last action; failing that, the path's last decision;
- `sequence`: the line of that action in the `--actions` file, or the property's
  own line when the actions came from the command line.

The property's `.e` line is always a related location, and so are the path's
decisions. A verdict of Unknown adds the reasons as tool notifications; Safe has
no results.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from seecer.report.view import CounterexampleView, Decision, Event, PropertyRow, ReportView

SCHEMA_URI = (
    "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
)


def _uri(path: str) -> str:
    """A relative path stays a relative URI (resolved against the checkout); an
    absolute one becomes a file URI."""
    if os.path.isabs(path):
        return Path(path).as_uri()
    return Path(path).as_posix()


def _physical(file: str, line: int, column: int = 0) -> dict:
    region: dict[str, int] = {"startLine": max(1, line)}
    if column > 0:
        region["startColumn"] = column
    return {"artifactLocation": {"uri": _uri(file)}, "region": region}


def _location(file: str, line: int, column: int, message: str, ident: int | None = None) -> dict:
    loc: dict[str, Any] = {"physicalLocation": _physical(file, line, column)}
    if message:
        loc["message"] = {"text": message}
    if ident is not None:
        loc["id"] = ident
    return loc


def cause(cx: CounterexampleView, prop: str) -> Event | Decision | None:
    """The action (or, without one, the decision) that leads to `prop`'s failure."""
    failure = next((f for f in cx.failures if f.property == prop), None)
    located = [e for e in cx.grid.events if e.line > 0]
    if failure is not None and failure.time is not None:
        # A property about events (`Happens(e,t)`) fails by the action at its
        # timepoint; one about the state at t by the action that led into it.
        upto = failure.time + 1 if "Happens(" in failure.formula else failure.time
        before = [e for e in located if e.time < upto]
        if before:
            last = max(e.time for e in before)
            return next(e for e in before if e.time == last)
    elif located:
        return located[-1]
    decisions = [d for d in cx.decisions if d.line > 0]
    return decisions[-1] if decisions else None


def _rule(p: PropertyRow) -> dict:
    rule: dict[str, Any] = {
        "id": p.name,
        "name": p.name,
        "shortDescription": {"text": f"{p.kind} property {p.name}"},
        "properties": {"kind": p.kind},
    }
    if p.formula:
        rule["fullDescription"] = {"text": p.formula}
    return rule


def _result(view: ReportView, index: int, p: PropertyRow) -> dict:
    assert p.counterexample is not None
    cx = view.counterexamples[p.counterexample]
    failure = next((f for f in cx.failures if f.property == p.name), None)
    text = failure.describe if failure is not None else f"{p.name} ({p.kind}) fails"
    related = []
    if p.line:
        related.append(_location(p.file, p.line, p.column, f"the {p.kind} property {p.name}", 1))
    for d in cx.decisions:
        if d.line > 0:
            related.append(
                _location(d.file, d.line, d.column, f"decision {d.index}: {d.what}", 1 + d.index)
            )
    where = cause(cx, p.name)
    if isinstance(where, Event):
        text += f" (action at timepoint {where.time}: {where.text})"
        locations = [_location(where.file, where.line, where.column, "")]
    elif isinstance(where, Decision):
        text += f" (after decision {where.index}: {where.what})"
        locations = [_location(where.file, where.line, where.column, "")]
    elif p.line:
        locations = [_location(p.file, p.line, p.column, "")]
    else:
        locations = []
    result: dict[str, Any] = {
        "ruleId": p.name,
        "ruleIndex": index,
        "level": "error",
        "kind": "fail",
        "message": {"text": text},
        "locations": locations,
        "properties": {"counterexample": p.counterexample + 1, "verdict": view.verdict},
    }
    if related:
        result["relatedLocations"] = related
    return result


def sarif_log(view: ReportView, exit_code: int) -> dict:
    """The SARIF 2.1.0 log of a `verify` or `sequence` view."""
    rules = [_rule(p) for p in view.properties]
    results = [
        _result(view, i, p)
        for i, p in enumerate(view.properties)
        if p.status == "fails" and p.counterexample is not None
    ]
    invocation: dict[str, Any] = {"executionSuccessful": True, "exitCode": exit_code}
    if view.reasons:
        invocation["toolExecutionNotifications"] = [
            {"level": "warning", "message": {"text": f"unknown because: {r}"}} for r in view.reasons
        ]
    run: dict[str, Any] = {
        "tool": {
            "driver": {
                "name": "seecer",
                "version": view.version,
                "semanticVersion": view.version,
                "rules": rules,
            }
        },
        "invocations": [invocation],
        "results": results,
        "properties": {"verdict": view.verdict, "command": view.command},
    }
    if view.files:
        run["artifacts"] = [{"location": {"uri": _uri(f)}} for f in view.files]
    return {"$schema": SCHEMA_URI, "version": "2.1.0", "runs": [run]}


def render(out: Any) -> str | None:
    """What `--format sarif` prints for a command's output (`seecer.report.formats.Output`):
    the log, indented, and a newline; None for an output without a report view."""
    if out.make_view is None:
        return None
    return json.dumps(sarif_log(out.view(), out.exit_code), indent=2) + "\n"
