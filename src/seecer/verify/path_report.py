"""A path as the reports show it: its decisions, its actions, its inputs, and,
when the environment contradicts it, why."""

from __future__ import annotations

from seecer.dec import ir
from seecer.symex.path import PathState
from seecer.symex.search import Decision
from seecer.symex.values import TRUE
from seecer.verify.plan_result import MergedStep, PathStep
from seecer.verify.store import ScopeReplay, SessionStore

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


def merged_steps(path: PathState, holds) -> list[MergedStep]:
    """The branches and performs the path merged, each with the side that holds in
    a model (`holds(cond)`)."""
    out = []
    for kind, span, time, options in path.merges:
        taken = next((t for t, c in options if c is TRUE or holds(c)), None)
        if taken is not None:
            out.append(
                MergedStep(
                    span.file if span else "?",
                    span.line if span else 0,
                    span.column if span else 0,
                    kind,
                    taken,
                    source_line(span),
                    time,
                )
            )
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
    impossible timepoint, the actions, the path, and an unsatisfiable core of the
    session's own clauses (the environment's sentences and the path's scopes that
    cannot all hold)."""

    def __init__(self) -> None:
        self.last: dict | None = None  # the latest explanation given

    def __call__(
        self, store: SessionStore, path: PathState, step: int, assumptions: list[int]
    ) -> dict:
        replay = store.replay
        replay.sync()
        s = store.session
        first = None  # the first scope with which the path has no model
        for k in range(replay.pos):
            if s.solve_at(k + 1, replay.horizons[k], assumptions) is False:
                first = k
                break
        depth = replay.pos if first is None else first + 1
        horizon = s.horizon if first is None else replay.horizons[first]
        core = s.unsat_core(_tag, depth, horizon, assumptions) or []
        time = step if first is None else _time_of(replay, first, step)
        self.last = {
            "time": time,
            "actions": {str(t): a for t, a in actions_text(path).items()},
            "path": [p.to_json() for p in path_steps(path.taken)],
            "core": _core_lines(core, s, replay),
        }
        return self.last


def _tag(group: tuple | None, origin: int) -> tuple[int, int]:
    """A clause's part of a core: the open scope it belongs to (the path's
    actions and decisions), an extra assumption, or else its source sentence."""
    if group is not None and group[0] == "scope" and group[1]:
        return (1, group[1])
    if group is not None and group[0] == "assumption":
        return (2, 0)
    return (0, origin)


def _core_lines(core: list[tuple[int, int]], session, replay: ScopeReplay) -> list[str]:
    lines = []
    for kind, n in core:
        if kind == 0:
            lines.append(session.describe_origin(n))
        elif kind == 1:
            lines.append(replay.labels[n - 1] or "a scope of the path")
        else:
            lines.append("the condition of the option of a symbolic perform that was lost")
    return lines


def _time_of(replay: ScopeReplay, k: int, default: int) -> int:
    """The timepoint of the path's k-th scope: its own for a timepoint, else that of
    the last timepoint before it."""
    for key in reversed(replay.applied[: k + 1]):
        if key and key[0] == "time":
            return key[1]
    return default
