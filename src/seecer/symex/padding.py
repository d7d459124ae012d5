"""Performs inside merged branches: the two sides as one sequence of timepoints.

A branch whose sides perform different numbers of actions (`(when c (go-to p))`)
is merged by padding the shorter side with empty timepoints (no event happens
there), so both sides have the same length and what follows runs at the same
timepoints on both. At the j-th timepoint of the merged branch the then-side's
j-th event happens under the branch's condition, the else-side's under its
negation, and nothing where the side that runs has no j-th action.

That is exact only when the environment and the properties cannot see an empty
timepoint; the world decides that (`seecer.dec.stutter`) before it lets the
interpreter merge such branches. Options of one timepoint never overlap: the
sides' conditions exclude each other, and a side's own performs are concrete.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from seecer.errors import Span
from seecer.symex.values import FALSE, TRUE, Expr, conj, disj


@dataclass(frozen=True)
class PendingPerform:
    """One timepoint of a side evaluated for merging: the designators (as plain
    data) that may be performed there, each with its condition, and the condition
    under which nothing is performed there."""

    step: int
    options: tuple[tuple[dict[str, Any], Expr], ...]
    empty: Expr
    span: Span | None


def single(plain: dict[str, Any], step: int, span: Span | None) -> PendingPerform:
    """A concrete perform of a side: it happens whenever the side runs."""
    return PendingPerform(step, ((plain, TRUE),), FALSE, span)


def joined(
    start: int,
    when_then: Expr,
    when_else: Expr,
    then_log: list[PendingPerform],
    else_log: list[PendingPerform],
) -> list[PendingPerform]:
    """The timepoints of a merged branch from its sides' (each side's j-th perform
    is at `start + j`); the shorter side is empty at the timepoints it lacks."""
    out = []
    for j in range(max(len(then_log), len(else_log))):
        parts = []
        empty = []
        for cond, log in ((when_then, then_log), (when_else, else_log)):
            if j >= len(log):
                empty.append(cond)
                continue
            pending = log[j]
            assert pending.step == start + j, "a side's performs are consecutive"
            parts += [(plain, conj((cond, c))) for plain, c in pending.options]
            empty.append(conj((cond, pending.empty)))
        span = (then_log[j] if j < len(then_log) else else_log[j]).span
        options = tuple((p, c) for p, c in parts if c is not FALSE)
        out.append(PendingPerform(start + j, options, disj(empty), span))
    return out
