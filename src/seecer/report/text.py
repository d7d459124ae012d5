"""The text renderer: one function per result kind, each the report a command prints.

`dec` prints in the DEC reasoner's output format; `sequence` and `verify` print
the verdict, every property's status and one counterexample per failing
property; `check` prints the problems, the externals and a summary. Errors and
inconsistencies have no text document (their message goes to stderr).
"""

from __future__ import annotations

from typing import Any

from seecer.stopping import INTERRUPTED
from seecer.verify.properties import property_text
from seecer.verify.sequence import Verdict


def _plural(n: int, word: str, many: str | None = None) -> str:
    return f"{n} {word if n == 1 else (many or word + 's')}"


def counterexample_lines(k: int, c: Any, plan: Any = None) -> list[str]:
    """Counterexample `k` (a `Counterexample`): its violations, the initial state and
    the timeline; with `plan` (its `PlanCounterexample`) also the inputs, the path
    through the plan and the actions."""
    out = [f"counterexample {k}:"]
    for v in c.violations:
        out.append(f"  {v.describe()}")
        if v.sentence is not None:
            out.append(f"    {v.sentence.span}: {property_text(v.sentence)}")
        if v.detail:
            out.append(f"    {v.detail}")
    if plan is not None and plan.inputs:
        out.append("  inputs: " + ", ".join(f"{n}={v}" for n, v in plan.inputs.items()))
    none = "(no fluent true)" if plan is None else "(no fluent holds)"
    out.append("  initial state: " + (", ".join(c.initial_state()) or none))
    if plan is not None:
        out.extend(_plan_lines(plan))
    out.append("  timeline (true fluents at 0, then -F/+F changes and events):")
    out.extend(f"  {line}" for line in c.listing())
    return out


def _plan_lines(cx: Any) -> list[str]:
    out = []
    if cx.path:
        out.append("  path through the plan:")
        for step in cx.path:
            out.append(f"    {step.file}:{step.line}:{step.column}: {step.what}")
            if step.source:
                out.append(f"      {step.source}")
    joined = [m for m in getattr(cx, "merged", ()) if m.kind == "joined"]
    if joined:  # branches whose sides assigned or performed: the one this model takes
        out.append("  merged branches (the side this model takes):")
        for m in joined:
            truth = "holds" if m.taken == "then" else "fails"
            out.append(f"    {m.file}:{m.line}:{m.column}: {m.taken} (its test {truth} here)")
            if m.source:
                out.append(f"      {m.source}")
    if cx.actions:
        acts = "; ".join(
            f"{t}: {', '.join(evs) or 'none (a merged branch side without it)'}"
            for t, evs in sorted(cx.actions.items())
        )
        out.append("  actions: " + acts)
    else:
        out.append("  actions: (none)")
    return out


# ------------------------------------------------------------------ sequence


def sequence(result: Any) -> str:
    """A `SequenceResult`: the verdict, every property's status, the counterexamples."""
    out: list[str] = []
    if result.files:
        out.append(f"environment: {result.files[0]}")
    acts = ", ".join(f"{a.time}: {a.shown}" for a in result.actions) or "(none)"
    out.append(f"actions: {acts}  (horizon 0..{result.horizon})")
    props = result.properties
    failing = [p for p in props if p.status == "fails"]
    if result.verdict is Verdict.SAFE:
        out.append(
            f"Safe: {'the property holds' if len(props) == 1 else 'every property holds'} "
            "in every execution the environment allows"
        )
    elif result.verdict is Verdict.UNSAFE:
        names = ", ".join(p.name for p in failing)
        out.append(
            f"Unsafe: {len(failing)} of {_plural(len(props), 'property', 'properties')} "
            f"can fail: {names}"
        )
    else:
        out.append(f"Unknown: {result.reason or 'a limit was hit'}; nothing is proved")
    for p in props:
        status = p.status
        if status == "fails":
            status = f"fails (counterexample {p.counterexample + 1})"
        out.append(f"  {p.name} ({p.kind}): {status}")
    for k, c in enumerate(result.counterexamples, start=1):
        out.append("")
        out.extend(counterexample_lines(k, c))
    return "\n".join(out)


# ------------------------------------------------------------------ verify


def plan(result: Any) -> str:
    """A `PlanResult`: the verdict, the search's figures, the counterexamples."""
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
        lines.extend(counterexample_lines(k, cx.counterexample, cx))
    return "\n".join(lines)


def interrupted(result: Any) -> bool:
    """Was the plan search stopped by Ctrl-C (not by a limit)?"""
    return result.exploration.interrupted and result.exploration.stop_reason == INTERRUPTED


def _headline(result: Any) -> str:
    if result.counterexamples:
        names = sorted(
            {v.property for cx in result.counterexamples for v in cx.counterexample.violations}
        )
        return "a property can fail: " + ", ".join(names)
    if result.reasons:
        return "not every path could be checked"
    return "no path violates a property"


# ------------------------------------------------------------------ dec


def dec(result: Any, solver_name: str) -> str:
    """A reasoner `RunResult` in the DEC reasoner's format: loads, sizes, models (or
    why there are none), timings."""
    from seecer.dec.model import normal_diff
    from seecer.dec.report import explain_unsat, file_summaries, model_listings

    dom = result.domain
    enc = result.encoding
    out: list[str] = [f"loading {f}" for f in dom.files]
    out.append(f"{enc.num_vars} variables and {len(enc.clauses)} clauses")
    out.append(f"{solver_name} solver")
    n = result.count
    more = "" if result.exhausted else " (limit reached; there may be more)"
    out.append(f"{n} model{'s' if n != 1 else ''}{more}")
    modeldiff = dom.option_on("modeldiff")
    previous: list[str] | None = None
    for k, lines in enumerate(model_listings(result), start=1):
        out.append("---")
        if modeldiff and previous is not None:
            diff = normal_diff(previous, lines)
            out.append(f"model {k} diff:" + (diff[0] if diff else ""))
            out.extend(diff[1:])
            out.append("")
        else:
            out.append(f"model {k}:")
            out.extend(lines)
        previous = lines
    if n == 0:
        out.extend(explain_unsat(result))
    out.extend(file_summaries(dom))
    out.append(f"encoding {result.encode_seconds:.1f}s")
    out.append(f"solution {result.solve_seconds:.1f}s")
    out.append(f"total {result.encode_seconds + result.solve_seconds:.1f}s")
    return "\n".join(out)


# ------------------------------------------------------------------ check


def check(loaded: Any, ok: bool) -> str:
    """`seecer check`: every problem, every external, then the summary line."""
    from seecer.cpl.check import external_note, summary

    out = [str(e) if e.span else f"seecer: error: {e.message}" for e in loaded.errors]
    out += [f"{w.span}: warning: {w.message}" for w in loaded.warnings]
    out += [external_note(x) for x in loaded.externals]
    out.append(summary(loaded))
    return "\n".join(out)


# ------------------------------------------------------------------ the format


def document(out: Any) -> str | None:
    """The text report of a command's output (`seecer.report.formats.Output`);
    None for an error or an inconsistency (their message is on stderr)."""
    if out.kind == "dec":
        return dec(out.result, out.solver)
    if out.kind == "check":
        return check(*out.result)
    if out.kind == "sequence":
        return sequence(out.result)
    if out.kind == "plan":
        return plan(out.result)
    return None


def render(out: Any) -> str | None:
    """What a command prints in text: the report and a newline."""
    text = document(out)
    return None if text is None else text + "\n"
