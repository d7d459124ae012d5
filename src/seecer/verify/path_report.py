"""A path as the reports show it: its decisions, its actions, its inputs, and,
when the environment contradicts it, why."""

from __future__ import annotations

from seecer.dec import ir
from seecer.errors import SeecerError
from seecer.symex.path import PathState
from seecer.symex.search import Decision
from seecer.symex.values import TRUE
from seecer.verify.plan_result import PathStep

_LINES: dict[str, list[str]] = {}


def path_steps(taken: list[Decision]) -> list[PathStep]:
    """The decisions of a path, each with where it was made and its plan line."""
    steps = []
    for d in taken:
        span = d.span
        steps.append(
            PathStep(
                span.file if span else "?",
                span.line if span else 0,
                span.column if span else 0,
                f"{d.label}: {d.text}",
                source_line(span),
            )
        )
    return steps


def inputs_text(taken: list[Decision]) -> dict[str, str]:
    """The entry function's inputs as the path chose them."""
    out = {}
    for d in taken:
        if d.label.startswith("input "):
            out[d.label[len("input ") :]] = d.text
    return out


def actions_text(path: PathState, holds=None) -> dict[int, list[str]]:
    """The events of each timepoint: those whose condition `holds(cond)` says hold
    (in a model); without `holds`, every event a symbolic perform may stand for."""
    out = {}
    for t, entries in sorted(path.actions.items()):
        out[t] = [ir.format_value(e) for e, c in entries if c is TRUE or holds is None or holds(c)]
    return out


def source_line(span) -> str:
    """The text of the plan line a decision was made on (for reports)."""
    if span is None:
        return ""
    lines = _LINES.get(span.file)
    if lines is None:
        try:
            with open(span.file) as fh:
                lines = fh.read().splitlines()
        except OSError:
            lines = []
        _LINES[span.file] = lines
    return lines[span.line - 1].strip() if 0 < span.line <= len(lines) else ""


class InconsistencyExplainer:
    """What a report says of a path the environment contradicts: the first
    impossible timepoint, the actions, the path, and the clashing sentences."""

    def __init__(self, domain_path: str = "") -> None:
        self.domain_path = domain_path
        self.last: dict | None = None  # the latest explanation given

    def __call__(self, path: PathState, step: int) -> dict:
        clash, first = self._clash(path)
        self.last = {
            "time": first if first is not None else step,
            "actions": {str(t): a for t, a in actions_text(path).items()},
            "path": [p.to_json() for p in path_steps(path.taken)],
            "core": clash,
        }
        return self.last

    def _clash(self, path: PathState) -> tuple[list[str], int | None]:
        """The clashing source sentences and the first impossible timepoint, from a
        one-shot encoding of the path's actions (when each timepoint has one
        unconditional event)."""
        from seecer.dec.reasoner import load_domain
        from seecer.verify.sequence import InconsistentSequence, verify_sequence

        actions = path.actions
        steps = [actions.get(t, []) for t in range(max(actions, default=-1) + 1)]
        if not self.domain_path or any(len(evs) != 1 or evs[0][1] is not TRUE for evs in steps):
            return [], None
        texts = [ir.format_value(evs[0][0]) for evs in steps]
        try:
            verify_sequence(load_domain(self.domain_path), texts)
        except InconsistentSequence as exc:
            return list(exc.core), exc.time
        except SeecerError:
            return [], None
        return [], None
