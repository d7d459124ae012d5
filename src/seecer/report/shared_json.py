"""One JSON schema for `dec`, `sequence` and `verify` (documented in docs/json.md).

Every `--json` object has the shared keys `verdict`, `properties` (each with
`name`, `kind`, `location`, `status`), `counterexamples`, `seconds`, `reasons`
and `version`, checked against `docs/json-schema.json`. The keys each command
printed before stay, as deprecated aliases where a shared key replaces them
(`verify`: `time_s`; `sequence`: `reason`), so existing readers keep working.

Errors with `--json` are one object `{"error": {"file", "line", "col",
"message"}}` on stdout (file/line/col null when the error has no position).
"""

from __future__ import annotations

from typing import Any

from seecer import __version__
from seecer.report.view import plan_properties

DEPRECATED = {
    "verify": {"time_s": "seconds"},
    "sequence": {"reason": "reasons"},
    "dec": {},
}


def verify_json(result: Any) -> dict:
    """`seecer verify --json`: the plan report's keys plus the shared ones."""
    from seecer.verify.plan_report import json_report

    data = json_report(result)
    rows = {p.name: p for p in plan_properties(result)}
    data["properties"] = [
        {**p, **rows[p["name"]].to_json()} if p["name"] in rows else p for p in data["properties"]
    ]
    for cx, out in zip(result.counterexamples, data["counterexamples"], strict=True):
        out["action_locations"] = _action_locations(cx)
    if data.get("counterexample") is not None and data["counterexamples"]:
        data["counterexample"]["action_locations"] = data["counterexamples"][0]["action_locations"]
    data["seconds"] = data["time_s"]
    data["version"] = __version__
    data["deprecated"] = DEPRECATED["verify"]
    return data


def _action_locations(cx: Any) -> dict[str, list[str]]:
    spans = getattr(cx, "action_spans", {}) or {}
    return {str(t): [str(s) for s in spans[t] if s is not None] for t in sorted(spans)}


def sequence_json(result: Any) -> dict:
    """`seecer sequence --json`: the sequence report's keys plus the shared ones."""
    from seecer.verify.report import json_report

    data = json_report(result)
    data["reasons"] = [result.reason] if result.reason else []
    data["version"] = __version__
    data["deprecated"] = DEPRECATED["sequence"]
    return data


def dec_json(result: Any, solver: str) -> dict:
    """`seecer dec --json`: the reasoner's keys plus the shared ones.

    The reasoner checks no property: its verdict is `satisfiable` (some model)
    or `unsatisfiable`, the domain's properties are listed as `unchecked`, and
    `counterexamples` is empty (the models are under `models`)."""
    from seecer.dec.report import json_report
    from seecer.report.view import from_dec

    data = json_report(result, solver)
    view = from_dec(result, solver)
    data["verdict"] = view.verdict
    data["properties"] = [p.to_json() for p in view.properties]
    data["counterexamples"] = []
    data["seconds"] = data["timings"]["total_s"]
    data["reasons"] = view.reasons
    data["version"] = __version__
    data["deprecated"] = DEPRECATED["dec"]
    return data


def error_json(exc: Exception) -> dict:
    """An input error as the shared JSON error object."""
    span = getattr(exc, "span", None)
    message = getattr(exc, "message", None) or str(exc)
    return {
        "error": {
            "file": None if span is None else span.file,
            "line": None if span is None else span.line,
            "col": None if span is None else span.column,
            "message": message,
        },
        "version": __version__,
    }
