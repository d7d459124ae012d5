"""Text and JSON reports of `verify_sequence` results."""

from __future__ import annotations

from seecer.verify.counterexample import Counterexample
from seecer.verify.properties import property_text
from seecer.verify.sequence import SequenceResult, Verdict


def _plural(n: int, word: str, many: str | None = None) -> str:
    return f"{n} {word if n == 1 else (many or word + 's')}"


def _counterexample_lines(k: int, c: Counterexample) -> list[str]:
    out = [f"counterexample {k}:"]
    for v in c.violations:
        out.append(f"  {v.describe()}")
        if v.sentence is not None:
            out.append(f"    {v.sentence.span}: {property_text(v.sentence)}")
    init = c.initial_state()
    out.append(f"  initial state: {', '.join(init) if init else '(no fluent true)'}")
    out.append("  timeline (true fluents at 0, then -F/+F changes and events):")
    out.extend(f"  {line}" for line in c.listing())
    return out


def text_report(result: SequenceResult) -> str:
    """A readable report: the verdict, every property's status, the counterexamples."""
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
            status = f"fails (counterexample {p.counterexample + 1})"  # type: ignore[operator]
        out.append(f"  {p.name} ({p.kind}): {status}")
    for k, c in enumerate(result.counterexamples, start=1):
        out.append("")
        out.extend(_counterexample_lines(k, c))
    return "\n".join(out)


def json_report(result: SequenceResult) -> dict:
    """One JSON object: verdict, properties, horizon, actions, counterexample(s)."""
    first = result.counterexample
    data: dict = {
        "verdict": result.verdict.label,
        "environment": result.files[0] if result.files else None,
        "horizon": result.horizon,
        "actions": [a.to_json() for a in result.actions],
        "properties": [p.to_json() for p in result.properties],
        "counterexample": first.to_json() if first is not None else None,
        "counterexamples": [c.to_json() for c in result.counterexamples],
        "violations": [v.to_json() for v in result.violations],
        "warnings": result.warnings,
        "reason": result.reason,
        "variables": result.variables,
        "clauses": result.clauses,
        "solver_calls": result.solver_calls,
        "seconds": round(result.seconds, 6),
    }
    if first is not None:
        cx = first.to_json()
        for key in ("initial_state", "states", "changes", "happens"):
            data[key] = cx[key]
    return data
