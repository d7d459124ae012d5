"""How a plan's search ended, in words: the notes, the limits that cut paths, the
run-time errors and failures that ended them."""

from __future__ import annotations

from typing import Any

from seecer.cpl.errors import CplError
from seecer.symex.engine import SymbolicError
from seecer.symex.search import Exploration, PathEnd
from seecer.verify.plan_result import NO_RUNTIME_ERROR, Aborted, PlanOptions
from seecer.verify.verdict import Verdict


def decide_verdict(ex: Exploration, counterexamples: bool, reasons: list[str]) -> Verdict:
    """Unsafe with a counterexample; else Unknown when anything was left unseen
    (its reasons added to `reasons`); else Safe. Never Safe with no path."""
    if counterexamples:
        return Verdict.UNSAFE
    if ex.interrupted:
        reasons.append(f"{ex.stop_reason} ({explored(ex)})")
    elif not ex.complete:
        reasons.append(ex.stop_reason)
    reasons.extend(cut_reasons(ex))
    n = ex.count(PathEnd.UNKNOWN)
    if n:
        reasons.append(f"{n} solver calls without an answer")
    if reasons:
        return Verdict.UNKNOWN
    if ex.paths == 0:
        reasons.append("no feasible path")
        return Verdict.UNKNOWN
    return Verdict.SAFE


def searched_everything(
    ex: Exploration, options: PlanOptions, reasons: list[str], counterexamples: bool
) -> bool:
    """Was every property checked on every path until it had a counterexample?"""
    if not ex.complete or ex.interrupted or reasons or options.first:
        return False
    if options.all and counterexamples:
        return False  # each violated path stopped at its violation
    return not cut_reasons(ex) and not ex.count(PathEnd.UNKNOWN)


def notes(ex: Exploration, checked: list[str]) -> list[str]:
    """Paths that ended in a run-time error or an uncaught failure nobody checked:
    not a verdict, but the user should know the plan aborts there. (A path run
    again past a built-in's counterexample ends there too: that one is checked.)"""
    ended: dict[str, list[Aborted]] = {}
    for r in ex.records:
        aborted = r.detail if isinstance(r.detail, Aborted) else None
        if r.end is PathEnd.DONE and aborted is not None and aborted.builtin not in checked:
            ended.setdefault(r.detail.builtin, []).append(r.detail)
    out = []
    for builtin, items in ended.items():
        what = "a run-time error" if builtin == NO_RUNTIME_ERROR else "an uncaught failure"
        n = len(items)
        out.append(
            f"{n} path{'s' if n != 1 else ''} ended in {what} ({builtin} not checked), "
            f"the first: {items[0].text}"
        )
    return out


def explored(ex: Exploration) -> str:
    """What a stopped search explored: "3 paths explored, stopped inside path 4
    after 12 decisions"."""
    paths = f"{ex.paths} path{'s' if ex.paths != 1 else ''} explored"
    if ex.stopped_at is not None:
        return f"{paths}, stopped inside path {ex.paths + 1} after {ex.stopped_at} decisions"
    return paths


def cut_reasons(ex: Exploration) -> list[str]:
    """One reason per limit that cut paths, naming the limit and its flag:
    "1 path cut at depth 1000 (--max-depth)"."""
    cuts: dict[Any, int] = {}
    for r in ex.records:
        if r.end is PathEnd.CUT:
            cuts[r.detail] = cuts.get(r.detail, 0) + 1
    out = []
    for detail, n in cuts.items():
        paths = f"{n} path{'s' if n != 1 else ''} cut"
        if isinstance(detail, tuple) and len(detail) == 2:
            where, flag = detail
            out.append(f"{paths} {where}" + (f" ({flag})" if flag else ""))
        else:
            out.append(f"{paths} by a limit")
    return out


def error_text(exc: CplError) -> str:
    """A run-time error as reported: where, what, and on which values."""
    text = str(exc)
    values = getattr(exc, "values", ()) if isinstance(exc, SymbolicError) else ()
    if values:
        from seecer.cpl.values import lisp_text

        text += " (arguments: " + ", ".join(lisp_text(v) for v in values) + ")"
    return "run-time error: " + text


def failure_text(failure, span) -> str:
    """An uncaught plan failure as reported (where it was raised, when known)."""
    where = f"{span}: " if span is not None else ""
    message = f" {failure.message}" if failure.message else ""
    return f"uncaught failure: {where}{failure.type}{message}"
