"""The JSON renderer: one function per result kind, each the object `--json` prints.

One schema for `dec`, `sequence` and `verify` (documented in docs/json.md): every
object has the shared keys `verdict`, `properties` (each with `name`, `kind`,
`location`, `status`), `counterexamples`, `seconds`, `reasons` and `version`,
checked against `docs/json-schema.json`. The keys each command printed before
stay, as deprecated aliases where a shared key replaces them (`verify`:
`time_s`; `sequence`: `reason`), so existing readers keep working.

Errors with `--json` are one object `{"error": {"file", "line", "col",
"message"}}` on stdout (file/line/col null when the error has no position).

The result objects do not serialise themselves: their JSON is written here,
so verify/dec/cpl know nothing of the output formats.
"""

from __future__ import annotations

import json
from typing import Any

from seecer import __version__
from seecer.dec.ir import format_atom, format_value

DEPRECATED = {
    "verify": {"time_s": "seconds"},
    "sequence": {"reason": "reasons"},
    "dec": {},
}

# ------------------------------------------------------------------ pieces


def model(m: Any) -> dict:
    """A reasoner model (`DecModel`): true fluents and events per timepoint, other true atoms."""
    times = range(m.tmin, m.tmax + 1)
    return {
        "fluents": {str(t): [format_value(f) for f in m.true_fluents(t)] for t in times},
        "happens": {str(t): [format_value(e) for e in m.happens(t)] for t in times},
        "atoms": sorted(
            format_atom(k[0], k[1])
            for k, v in m.values.items()
            if v and k[0] not in ("HoldsAt", "Happens")
        ),
    }


def _value(v: Any) -> str | int:
    return v if isinstance(v, (int, str)) else format_value(v)


def violation(v: Any) -> dict:
    """One failing property instance (`Violation`)."""
    data = {
        "property": v.property,
        "kind": v.kind,
        "instance": {k: _value(x) for k, x in v.instance.items()},
        "time": v.time,
    }
    if v.detail:
        data["detail"] = v.detail
    return data


def counterexample(c: Any) -> dict:
    """A `Counterexample`: its violations and the model's timeline."""
    return {
        "violations": [violation(v) for v in c.violations],
        "initial_state": c.initial_state(),
        "states": c.states(),
        "changes": c.changes(),
        "happens": c.happens(),
    }


def action(a: Any) -> dict:
    """An action of a sequence (`Action`)."""
    return {"index": a.index, "time": a.time, "text": a.text, "event": a.shown}


def property_status(p: Any) -> dict:
    """A property of a sequence result (`PropertyStatus`)."""
    return {
        "name": p.name,
        "kind": p.kind,
        "location": str(p.span),
        "status": p.status,
        "counterexample": p.counterexample,
    }


def property_row(p: Any) -> dict:
    """A property as the reports show it (`PropertyRow`, whose keys are these)."""
    return p.to_json()


def plan_counterexample(cx: Any) -> dict:
    """A `PlanCounterexample`: the counterexample, the inputs, the path, the actions."""
    data = counterexample(cx.counterexample)
    data["inputs"] = cx.inputs
    data["path"] = [p.to_json() for p in cx.path]
    data["actions"] = {str(t): a for t, a in sorted(cx.actions.items())}
    return data


# ------------------------------------------------------------------ results


def dec(result: Any, solver: str) -> dict:
    """`seecer dec --json`: the reasoner's keys plus the shared ones.

    The reasoner checks no property: its verdict is `satisfiable` (some model)
    or `unsatisfiable`, the domain's properties are listed as `unchecked`, and
    `counterexamples` is empty (the models are under `models`)."""
    from seecer.dec.report import describe_origin
    from seecer.report.view import from_dec

    dom = result.domain
    enc = result.encoding
    data: dict = {
        "files": dom.files,
        "count": result.count,
        "exhausted": result.exhausted,
        "variables": enc.num_vars,
        "clauses": len(enc.clauses),
        "solver": solver,
        "models": [model(m) for m in result.models],
        "timings": {
            "encoding_s": round(result.encode_seconds, 6),
            "solving_s": round(result.solve_seconds, 6),
            "total_s": round(result.encode_seconds + result.solve_seconds, 6),
        },
    }
    if result.count == 0:
        data["unsat_core"] = [describe_origin(result, o) for o in result.core]
    view = from_dec(result, solver)
    data["verdict"] = view.verdict
    data["properties"] = [property_row(p) for p in view.properties]
    data["counterexamples"] = []
    data["seconds"] = data["timings"]["total_s"]
    data["reasons"] = view.reasons
    data["version"] = __version__
    data["deprecated"] = DEPRECATED["dec"]
    return data


def sequence(result: Any) -> dict:
    """`seecer sequence --json`: verdict, properties, horizon, actions, counterexamples,
    the first counterexample's timeline at the top level, and the shared keys."""
    first = result.counterexample
    data: dict = {
        "verdict": result.verdict.label,
        "environment": result.files[0] if result.files else None,
        "horizon": result.horizon,
        "actions": [action(a) for a in result.actions],
        "properties": [property_status(p) for p in result.properties],
        "counterexample": counterexample(first) if first is not None else None,
        "counterexamples": [counterexample(c) for c in result.counterexamples],
        "violations": [violation(v) for v in result.violations],
        "warnings": result.warnings,
        "reason": result.reason,
        "variables": result.variables,
        "clauses": result.clauses,
        "solver_calls": result.solver_calls,
        "seconds": round(result.seconds, 6),
    }
    if first is not None:
        cx = counterexample(first)
        for key in ("initial_state", "states", "changes", "happens"):
            data[key] = cx[key]
    data["reasons"] = [result.reason] if result.reason else []
    data["version"] = __version__
    data["deprecated"] = DEPRECATED["sequence"]
    return data


def plan(result: Any) -> dict:
    """`seecer verify --json`: the plan search's keys plus the shared ones."""
    from seecer.report.text import interrupted
    from seecer.report.view import plan_properties

    rows = {p.name: p for p in plan_properties(result)}
    listed = [{"name": p.name, "kind": p.kind} for p in result.properties]
    listed += [{"name": name, "kind": "built-in"} for name in result.builtins]
    first = result.counterexample
    data: dict = {
        "verdict": result.verdict.label,
        "paths": result.paths,
        "infeasible_branches": result.exploration.count_infeasible(),
        "solver_calls": result.solver_calls,
        "time_s": round(result.total_seconds, 6),
        "grounding_s": round(result.ground_seconds, 6),
        "solving_s": round(result.solve_seconds, 6),
        "properties": [
            {**p, **property_row(rows[p["name"]])} if p["name"] in rows else p for p in listed
        ],
        "reasons": result.reasons,
        "interrupted": interrupted(result),
        "notes": result.notes,
        "counterexample": plan_counterexample(first) if first else None,
        "counterexamples": [plan_counterexample(cx) for cx in result.counterexamples],
    }
    for cx, out in zip(result.counterexamples, data["counterexamples"], strict=True):
        out["action_locations"] = _action_locations(cx)
    if data["counterexample"] is not None and data["counterexamples"]:
        data["counterexample"]["action_locations"] = data["counterexamples"][0]["action_locations"]
    data["seconds"] = data["time_s"]
    data["version"] = __version__
    data["deprecated"] = DEPRECATED["verify"]
    return data


def _action_locations(cx: Any) -> dict[str, list[str]]:
    spans = getattr(cx, "action_spans", {}) or {}
    return {str(t): [str(s) for s in spans[t] if s is not None] for t in sorted(spans)}


def check(loaded: Any, ok: bool) -> dict:
    """`seecer check --json`: `{"ok", "errors", "externals", "functions", "supported"}`."""
    return {
        "ok": ok,
        "errors": [
            {
                "file": e.span.file if e.span else None,
                "line": e.span.line if e.span else None,
                "col": e.span.column if e.span else None,
                "message": e.message,
            }
            for e in loaded.errors
        ],
        "externals": [
            {
                "name": x.shown.lower(),
                "file": x.span.file,
                "line": x.span.line,
                "col": x.span.column,
            }
            for x in loaded.externals
        ],
        "functions": loaded.functions,
        "supported": loaded.supported,
    }


def sequence_inconsistency(exc: Any) -> dict:
    """An environment that contradicts the sequence (`InconsistentSequence`)."""
    return {
        "verdict": "inconsistent",
        "error": str(exc),
        "prefix": exc.prefix,
        "time": exc.time,
        "core": exc.core,
        "warnings": exc.warnings,
        "actions": [action(a) for a in exc.actions],
    }


def plan_inconsistency(result: Any) -> dict:
    """An environment that contradicts a plan's actions (`PlanResult.inconsistency`)."""
    return {"verdict": "inconsistent", "inconsistency": result.inconsistency}


def error(exc: Exception) -> dict:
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


# ------------------------------------------------------------------ the format


def document(out: Any) -> dict:
    """The JSON object of a command's output (`seecer.report.formats.Output`)."""
    if out.kind == "dec":
        return dec(out.result, out.solver)
    if out.kind == "check":
        return check(*out.result)
    return KINDS[out.kind](out.result)


KINDS = {
    "sequence": sequence,
    "plan": plan,
    "sequence_inconsistency": sequence_inconsistency,
    "plan_inconsistency": plan_inconsistency,
    "error": error,
}


def render(out: Any) -> str:
    """What `--json` prints: the object, indented, and a newline."""
    return json.dumps(document(out), indent=2) + "\n"
