"""Text and JSON reports of a reasoner run, in the DEC reasoner's output format."""

from __future__ import annotations

from pathlib import Path

from seecer.dec.domain import Domain
from seecer.dec.model import listing_lines, normal_diff
from seecer.dec.reasoner import RunResult


def file_summaries(dom: Domain) -> list[str]:
    """`Name: P predicates, F functions, Fl fluents, E events, A axioms` per loaded file."""
    rows = []
    for path in dom.files:
        stem = Path(path).stem
        syms = [s for s in dom.symbols.values() if s.span.file == path]
        preds = sum(1 for s in syms if s.kind == "predicate")
        funcs = sum(1 for s in syms if s.kind == "function")
        fluents = sum(1 for s in syms if s.kind == "ctor" and s.sort == "fluent")
        events = sum(1 for s in syms if s.kind == "ctor" and s.sort == "event")
        axioms = sum(1 for s in dom.sentences if s.span.file == path)
        rows.append(
            f"{stem}: {preds} predicates, {funcs} functions, {fluents} fluents, "
            f"{events} events, {axioms} axioms"
        )
    return sorted(rows)


def model_listings(result: RunResult) -> list[list[str]]:
    dom = result.domain
    return [
        listing_lines(m, dom.option_on("timediff"), dom.option_on("showpred"))
        for m in result.models
    ]


def text_report(result: RunResult, solver_name: str) -> str:
    """The full listing: loads, sizes, models (or why there are none), timings."""
    dom = result.domain
    enc = result.encoding
    out: list[str] = [f"loading {f}" for f in dom.files]
    out.append(f"{enc.num_vars} variables and {len(enc.clauses)} clauses")
    out.append(f"{solver_name} solver")
    n = result.count
    more = "" if result.exhausted else " (limit reached; there may be more)"
    out.append(f"{n} model{'s' if n != 1 else ''}{more}")
    listings = model_listings(result)
    modeldiff = dom.option_on("modeldiff")
    previous: list[str] | None = None
    for k, lines in enumerate(listings, start=1):
        out.append("---")
        if modeldiff and previous is not None:
            diff = normal_diff(previous, lines)
            out.append(f"model {k} diff:" + _first(diff))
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


def _first(lines: list[str]) -> str:
    return lines[0] if lines else ""


def explain_unsat(result: RunResult) -> list[str]:
    """Name the sentences of an unsatisfiable core with their source positions."""
    if not result.core:
        return ["no model: the encoding is unsatisfiable"]
    out = ["no model: these sentences cannot all hold (an unsatisfiable core):"]
    for origin in result.core:
        out.append("  " + describe_origin(result, origin))
    return out


def describe_origin(result: RunResult, origin: int) -> str:
    from seecer.dec.encode import BUILTIN_ORIGIN, DEC_ORIGIN

    if origin == DEC_ORIGIN:
        return "the DEC axioms (inertia, effects of events)"
    if origin == BUILTIN_ORIGIN:
        return "built-in conditions (ReleasedAt at the start, completions, mutex/xor)"
    s = result.encoding.origins_text[origin]
    text = ""
    if s.source is not None:
        text = " " + _short(s.source)
    elif s.name is not None:
        text = " " + s.name  # a generated sentence (mutex/xor)
    return f"{s.span}:{text}"


def _short(formula) -> str:
    from seecer.dec.pretty import show_formula

    shown = show_formula(formula)
    return shown if len(shown) <= 120 else shown[:117] + "..."


def json_report(result: RunResult, solver_name: str) -> dict:
    dom = result.domain
    enc = result.encoding
    data = {
        "files": dom.files,
        "count": result.count,
        "exhausted": result.exhausted,
        "variables": enc.num_vars,
        "clauses": len(enc.clauses),
        "solver": solver_name,
        "models": [m.to_json() for m in result.models],
        "timings": {
            "encoding_s": round(result.encode_seconds, 6),
            "solving_s": round(result.solve_seconds, 6),
            "total_s": round(result.encode_seconds + result.solve_seconds, 6),
        },
    }
    if result.count == 0:
        data["unsat_core"] = [describe_origin(result, o) for o in result.core]
    return data
