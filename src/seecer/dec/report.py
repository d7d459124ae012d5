"""What the reports of a reasoner run say about it: the files' sizes, the model
listings, why there is no model (the report package writes the text and JSON reports)."""

from __future__ import annotations

from pathlib import Path

from seecer.dec.domain import Domain
from seecer.dec.model import listing_lines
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
