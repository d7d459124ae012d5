"""Text and JSON reports of a plan verification."""

from __future__ import annotations

from seecer.stopping import INTERRUPTED
from seecer.verify.plan import PlanCounterexample, PlanResult
from seecer.verify.properties import property_text


def _counterexample_lines(k: int, cx: PlanCounterexample) -> list[str]:
    c = cx.counterexample
    out = [f"counterexample {k}:"]
    for v in c.violations:
        out.append(f"  {v.describe()}")
        if v.sentence is not None:
            out.append(f"    {v.sentence.span}: {property_text(v.sentence)}")
        if v.detail:
            out.append(f"    {v.detail}")
    if cx.inputs:
        out.append("  inputs: " + ", ".join(f"{k}={v}" for k, v in cx.inputs.items()))
    out.append("  initial state: " + (", ".join(c.initial_state()) or "(no fluent holds)"))
    if cx.path:
        out.append("  path through the plan:")
        for step in cx.path:
            out.append(f"    {step.file}:{step.line}:{step.column}: {step.what}")
            if step.source:
                out.append(f"      {step.source}")
    out.append(
        "  actions: " + "; ".join(f"{t}: {', '.join(evs)}" for t, evs in sorted(cx.actions.items()))
        if cx.actions
        else "  actions: (none)"
    )
    out.append("  timeline (true fluents at 0, then -F/+F changes and events):")
    out.extend(f"  {line}" for line in c.listing())
    return out


def text_report(result: PlanResult) -> str:
    ex = result.exploration
    if interrupted(result):
        lines = ["Interrupted: no verdict (the search was stopped before it finished)"]
    else:
        lines = [f"{result.verdict.title}: " + _headline(result)]
    lines.append(
        f"paths: {result.paths} explored ({ex.count_infeasible()} infeasible branches pruned), "
        f"solver calls: {result.solver_calls}"
    )
    lines.append(
        f"time: {result.total_seconds:.2f} s (grounding {result.ground_seconds:.2f} s, "
        f"solving {result.solve_seconds:.2f} s)"
    )
    names = [f"{p.name} ({p.kind})" for p in result.properties]
    names += [f"{name} (built-in)" for name in result.builtins]
    lines.append("properties: " + ", ".join(names))
    for reason in result.reasons:
        lines.append(f"unknown because: {reason}")
    for note in result.notes:
        lines.append(f"note: {note}")
    for k, cx in enumerate(result.counterexamples, start=1):
        lines.append("")
        lines.extend(_counterexample_lines(k, cx))
    return "\n".join(lines)


def interrupted(result: PlanResult) -> bool:
    """Was the search stopped by Ctrl-C (not by a limit)?"""
    return result.exploration.interrupted and result.exploration.stop_reason == INTERRUPTED


def _headline(result: PlanResult) -> str:
    if result.counterexamples:
        names = sorted(
            {v.property for cx in result.counterexamples for v in cx.counterexample.violations}
        )
        return "a property can fail: " + ", ".join(names)
    if result.reasons:
        return "not every path could be checked"
    return "no path violates a property"


def json_report(result: PlanResult) -> dict:
    return {
        "verdict": result.verdict.label,
        "paths": result.paths,
        "infeasible_branches": result.exploration.count_infeasible(),
        "solver_calls": result.solver_calls,
        "time_s": round(result.total_seconds, 6),
        "grounding_s": round(result.ground_seconds, 6),
        "solving_s": round(result.solve_seconds, 6),
        "properties": [{"name": p.name, "kind": p.kind} for p in result.properties]
        + [{"name": name, "kind": "built-in"} for name in result.builtins],
        "reasons": result.reasons,
        "interrupted": interrupted(result),
        "notes": result.notes,
        "counterexample": result.counterexample.to_json() if result.counterexample else None,
        "counterexamples": [cx.to_json() for cx in result.counterexamples],
    }
