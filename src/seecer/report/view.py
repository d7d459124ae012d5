"""One neutral view of a verification result, shared by the HTML, SARIF and JSON reports.

`seecer verify`, `seecer sequence` and `seecer dec` produce three different result
objects (`PlanResult`, `SequenceResult`, `RunResult`). The report writers should
not know about all three, so this module reads each into the same few plain
dataclasses: the verdict, the properties with their status and source line, and
per counterexample (or, for `dec`, per model) a fluent-by-timepoint grid, the
events, the decisions of the path and the plan lines of the actions.

A property's status is never more optimistic than the search allows: `holds` only
when the verdict is Safe or the plan search checked every property on every path
until it had a counterexample (sequences: when the solver proved it), `fails` when
a counterexample shows it, `unknown` otherwise (a search that stopped at the first
counterexample, `--first`, or was cut did not check the others on every path).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from seecer import __version__
from seecer.dec.ir import format_value
from seecer.dec.model import DecModel

# ------------------------------------------------------------------ pieces


@dataclass
class PropertyRow:
    """A property as reports show it: where it is written and whether it holds."""

    name: str
    kind: str
    location: str  # file:line:col of the property in the .e file ("" if unknown)
    status: str  # holds, fails, unknown, unchecked
    formula: str = ""
    counterexample: int | None = None  # 0-based index of the counterexample showing it

    @property
    def file(self) -> str:
        return _split_location(self.location)[0]

    @property
    def line(self) -> int:
        return _split_location(self.location)[1]

    @property
    def column(self) -> int:
        return _split_location(self.location)[2]

    def to_json(self) -> dict:
        """The property as the JSON reports list it (`seecer.report.json`)."""
        return {
            "name": self.name,
            "kind": self.kind,
            "location": self.location,
            "status": self.status,
            "counterexample": self.counterexample,
        }


@dataclass
class Event:
    """An event of a timeline: it happens at `time` (between `time` and `time+1`)."""

    time: int
    text: str
    file: str = ""  # the plan file of the perform that caused it ("" for sequences)
    line: int = 0
    column: int = 0
    anchor: str = ""  # the id of its plan line in the report ("" if not shown)


@dataclass
class Row:
    """One fluent of the grid: its value and whether it changed, per timepoint."""

    name: str
    values: list[bool]
    changed: list[bool]
    instance: bool = False  # a fluent of the failing instance (its arguments name it)


@dataclass
class Failure:
    """A failing property instance, as marked on the grid."""

    property: str
    kind: str
    time: int | None
    instance: str
    describe: str
    location: str
    formula: str


@dataclass
class Grid:
    """Fluents x timepoints of one model, with its events and failures."""

    times: list[int]
    rows: list[Row]
    events: list[Event]
    failures: list[Failure]
    false_throughout: list[str] = field(default_factory=list)

    @property
    def fail_times(self) -> set[int]:
        return {f.time for f in self.failures if f.time is not None}


@dataclass
class Decision:
    """One decision of a path: where in the plan, what was decided."""

    index: int
    file: str
    line: int
    column: int
    what: str
    source: str = ""
    anchor: str = ""  # the id of its plan line in the report ("" if not shown)

    @property
    def shown(self) -> str:
        """The decision as the report shows it beside its line.

        A branch's decision is recorded as `<origin>: true|false`, where the
        value is the truth of the test written on that line and the origin the
        symbolic value it depends on (`ReturnVal at 4: true` beside `(unless (eq
        place :nowhere) ...)` means the test `(eq place :nowhere)` is true); a
        choice is `<origin>: <value taken>`."""
        origin, sep, value = self.what.rpartition(": ")
        if not sep:
            return self.what
        if value in ("true", "false"):
            if origin.startswith("("):
                return f"test {origin} is {value}"
            return f"test is {value} (depends on {origin})"
        return f"{origin} = {value}"


@dataclass
class Merged:
    """A branch or a symbolic perform the path merged instead of deciding it, with
    the side that held in the counterexample's model (see `PlanCounterexample.merged`)."""

    file: str
    line: int
    column: int
    kind: str  # branch, joined, perform
    taken: str  # then/else (a branch), the designator performed (a perform)
    source: str = ""
    anchor: str = ""  # the id of its plan line in the report ("" if not shown)

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"

    @property
    def shown(self) -> str:
        """What held in the model: `then (condition true in this model)`."""
        if self.kind in ("branch", "joined"):
            truth = {"then": "true", "else": "false"}.get(self.taken)
            return f"{self.taken} (condition {truth} in this model)" if truth else self.taken
        return f"{self.taken} (the option performed in this model)"


@dataclass
class SourceLine:
    number: int
    text: str
    decisions: list[Decision] = field(default_factory=list)
    actions: list[Event] = field(default_factory=list)
    merged: list[Merged] = field(default_factory=list)


@dataclass
class Source:
    """A plan file with the decisions and actions of one path on its lines."""

    file: str
    lines: list[SourceLine]


@dataclass
class CounterexampleView:
    title: str
    failures: list[Failure]
    initial_state: list[str]
    grid: Grid
    decisions: list[Decision] = field(default_factory=list)
    inputs: dict[str, str] = field(default_factory=dict)
    sources: list[Source] = field(default_factory=list)
    merged: list[Merged] = field(default_factory=list)


@dataclass
class TreeNode:
    """The decisions of the explored paths as a tree (for Safe plan results)."""

    label: str
    location: str = ""
    paths: int = 0
    ends: dict[str, int] = field(default_factory=dict)
    children: list[TreeNode] = field(default_factory=list)

    def child(self, label: str, location: str) -> TreeNode:
        for c in self.children:
            if c.label == label and c.location == location:
                return c
        node = TreeNode(label, location)
        self.children.append(node)
        return node


@dataclass
class ReportView:
    """Everything a report shows, whatever command produced it."""

    command: str  # verify, sequence, dec
    verdict: str  # safe, unsafe, unknown (dec: satisfiable, unsatisfiable)
    headline: str
    properties: list[PropertyRow]
    counterexamples: list[CounterexampleView]
    stats: list[tuple[str, str]]
    reasons: list[str]
    seconds: float
    files: list[str] = field(default_factory=list)
    tree: TreeNode | None = None
    tree_note: str = ""
    version: str = __version__

    @property
    def failing(self) -> list[PropertyRow]:
        return [p for p in self.properties if p.status == "fails"]


# ------------------------------------------------------------------ helpers


def _split_location(location: str) -> tuple[str, int, int]:
    """`file:line:col` into its parts (file names may contain colons)."""
    parts = location.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
        return parts[0], int(parts[1]), int(parts[2])
    return location, 0, 0


def _formula_text(sentence: Any) -> str:
    from seecer.verify.properties import property_text

    try:
        return property_text(sentence, limit=400)
    except Exception:  # noqa: BLE001 - a property of another origin (built-in) has no text
        return ""


def _location(obj: Any) -> str:
    span = getattr(obj, "span", None)
    return "" if span is None else str(span)


def _instance_values(violation: Any) -> list[str]:
    time_vars = set(getattr(violation, "time_vars", ()))
    return [format_value(v) for k, v in violation.instance.items() if k not in time_vars]


def _args_of(fluent: Any) -> list[str]:
    if isinstance(fluent, tuple):
        return [format_value(a) for a in fluent[1:]]
    return []


def grid_of(model: DecModel, violations: Iterable[Any] = (), spans: dict | None = None) -> Grid:
    """The fluent-by-timepoint grid of a model.

    Rows are the fluents true at some timepoint; fluents false throughout are
    listed apart (`false_throughout`), so a false value is always shown, never
    implied by absence. A row is marked as the failing instance's when its
    arguments include every non-time value of a failing instance.
    """
    times = list(range(model.tmin, model.tmax + 1))
    per_time = {t: set(model.true_fluents(t)) for t in times}
    seen: dict[str, Any] = {}
    all_fluents: dict[str, Any] = {}
    for key in model.values:
        if key[0] == "HoldsAt":
            f = key[1][0]
            all_fluents[format_value(f)] = f
    for t in times:
        for f in per_time[t]:
            seen[format_value(f)] = f
    failures = [_failure(v) for v in violations]
    wanted = [set(_instance_values(v)) for v in violations]
    rows = []
    for name in sorted(seen):
        f = seen[name]
        values = [f in per_time[t] for t in times]
        changed = [i > 0 and values[i] != values[i - 1] for i in range(len(times))]
        args = set(_args_of(f))
        instance = any(w and w <= args for w in wanted)
        rows.append(Row(name, values, changed, instance))
    events = []
    for t in times:
        for k, e in enumerate(model.happens(t)):
            ev = Event(t, format_value(e))
            where = (spans or {}).get(t) or []
            span = where[k] if k < len(where) else (where[0] if where else None)
            if span is not None:
                ev.file, ev.line, ev.column = span.file, span.line, span.column
            events.append(ev)
    hidden = sorted(n for n in all_fluents if n not in seen)
    return Grid(times, rows, events, failures, hidden)


def _failure(v: Any) -> Failure:
    sentence = getattr(v, "sentence", None)
    return Failure(
        v.property,
        v.kind,
        v.time,
        v.instance_text(),
        v.describe(),
        _location(sentence),
        _formula_text(sentence) if sentence is not None else "",
    )


_LINES: dict[str, list[str]] = {}


def _read_lines(path: str) -> list[str]:
    lines = _LINES.get(path)
    if lines is None:
        try:
            with open(path, encoding="utf-8") as fh:
                lines = fh.read().splitlines()
        except OSError:
            lines = []
        _LINES[path] = lines
    return lines


def sources_of(
    files: Iterable[str],
    decisions: list[Decision],
    events: list[Event],
    merged: Iterable[Merged] = (),
) -> list[Source]:
    """The plan files with the path's decisions, actions and merged branches on their lines."""
    out: list[Source] = []
    seen: set[str] = set()
    for path in files:
        if not path or os.path.abspath(path) in seen:
            continue
        same = os.path.abspath(path)
        seen.add(same)
        lines = [SourceLine(i, text) for i, text in enumerate(_read_lines(path), start=1)]
        if not lines:
            continue
        j = len(out)
        for item in [*decisions, *events, *merged]:
            if item.file and os.path.abspath(item.file) == same and 0 < item.line <= len(lines):
                item.anchor = f"s{j}-L{item.line}"
                line = lines[item.line - 1]
                if isinstance(item, Decision):
                    line.decisions.append(item)
                elif isinstance(item, Merged):
                    line.merged.append(item)
                else:
                    line.actions.append(item)
        out.append(Source(path, lines))
    return out


# ------------------------------------------------------------------ verify


def _plan_statuses(result: Any) -> dict[str, str]:
    failing = {v.property for cx in result.counterexamples for v in cx.counterexample.violations}
    out = {}
    for name in [p.name for p in result.properties] + list(getattr(result, "builtins", [])):
        if name in failing:
            out[name] = "fails"
        elif result.verdict.label == "safe" or getattr(result, "searched_all", False):
            out[name] = "holds"
        else:
            out[name] = "unknown"
    return out


# What the plan verifier's built-in properties say (they have no sentence in a file).
BUILTIN_MEANING = {
    "NoRuntimeError": "no run-time error (type error, error, failed assert) is reachable",
    "NoUncaughtFailure": "no CPL failure escapes the plan",
}


def plan_properties(result: Any) -> list[PropertyRow]:
    """The properties of a plan result, with their status (see the module docstring)."""
    statuses = _plan_statuses(result)
    first: dict[str, int] = {}
    for k, cx in enumerate(result.counterexamples):
        for v in cx.counterexample.violations:
            first.setdefault(v.property, k)
    rows = []
    for p in result.properties:
        name = p.name or "?"
        rows.append(
            PropertyRow(
                name,
                p.kind,
                _location(p),
                statuses.get(name, "unknown"),
                _formula_text(p),
                first.get(name),
            )
        )
    for name in getattr(result, "builtins", []):
        status = statuses.get(name, "unknown")
        meaning = BUILTIN_MEANING.get(name, "")
        rows.append(PropertyRow(name, "built-in", "", status, meaning, first.get(name)))
    return rows


def plan_counterexample(k: int, cx: Any, plan_path: str | None = None) -> CounterexampleView:
    c = cx.counterexample
    decisions = [
        Decision(i, s.file, s.line, s.column, s.what, s.source) for i, s in enumerate(cx.path, 1)
    ]
    grid = grid_of(c.model, c.violations, getattr(cx, "action_spans", {}))
    merged = [
        Merged(m.file, m.line, m.column, m.kind, m.taken, m.source)
        for m in getattr(cx, "merged", ())
    ]
    files = [plan_path or ""] + [d.file for d in decisions] + [e.file for e in grid.events]
    files += [m.file for m in merged]
    return CounterexampleView(
        f"counterexample {k}",
        grid.failures,
        c.initial_state(),
        grid,
        decisions,
        dict(cx.inputs),
        sources_of(files, decisions, grid.events, merged),
        merged,
    )


def path_tree(exploration: Any, limit: int = 400) -> tuple[TreeNode, str]:
    """The explored paths as a tree of decisions (at most `limit` paths drawn)."""
    root = TreeNode("start")
    records = list(exploration.records)
    note = ""
    if len(records) > limit:
        note = f"the first {limit} of {len(records)} runs are drawn"
        records = records[:limit]
    for r in records:
        end = r.end.value
        node = root
        node.paths += 1
        node.ends[end] = node.ends.get(end, 0) + 1
        for d in r.decisions:
            span = d.span
            loc = "" if span is None else f"{span.file}:{span.line}:{span.column}"
            node = node.child(Decision(0, "", 0, 0, f"{d.label}: {d.text}").shown, loc)
            node.paths += 1
            node.ends[end] = node.ends.get(end, 0) + 1
    return root, note


def from_plan(result: Any, plan_path: str | None = None, env_path: str | None = None) -> ReportView:
    """The view of a `PlanResult` (`seecer verify`)."""
    ex = result.exploration
    props = plan_properties(result)
    failing = [p.name for p in props if p.status == "fails"]
    if failing:
        headline = "a property can fail: " + ", ".join(sorted(failing))
    elif result.reasons:
        headline = "not every path could be checked"
    else:
        headline = "no path violates a property"
    stats = [
        ("paths explored", str(result.paths)),
        ("infeasible branches pruned", str(ex.count_infeasible())),
        ("solver calls", str(result.solver_calls)),
        ("time", f"{result.total_seconds:.2f} s"),
        ("grounding", f"{result.ground_seconds:.2f} s"),
        ("solving", f"{result.solve_seconds:.2f} s"),
    ]
    tree, note = path_tree(ex)
    files = [f for f in (plan_path, env_path) if f]
    return ReportView(
        "verify",
        result.verdict.label,
        headline,
        props,
        [plan_counterexample(k, cx, plan_path) for k, cx in enumerate(result.counterexamples, 1)],
        stats,
        list(result.reasons),
        result.total_seconds,
        files,
        tree,
        note,
    )


# ------------------------------------------------------------------ sequence


def sequence_properties(result: Any, domain: Any = None) -> list[PropertyRow]:
    """The properties of a sequence result; their formulas come from the
    counterexamples, or from `domain` (the checked environment) when given."""
    sentences = {p.name: p for p in getattr(domain, "properties", [])}
    for c in result.counterexamples:
        for v in c.violations:
            if v.sentence is not None:
                sentences[v.property] = v.sentence
    return [
        PropertyRow(
            p.name,
            p.kind,
            str(p.span),
            p.status,
            _formula_text(sentences[p.name]) if p.name in sentences else "",
            p.counterexample,
        )
        for p in result.properties
    ]


def from_sequence(
    result: Any, action_lines: dict[int, tuple[str, int]] | None = None, domain: Any = None
) -> ReportView:
    """The view of a `SequenceResult` (`seecer sequence`); `action_lines` says
    where (file, line) the action of each timepoint is written, when it was read
    from an `--actions` file; `domain` gives every property's formula."""
    props = sequence_properties(result, domain)
    failing = [p.name for p in props if p.status == "fails"]
    label = result.verdict.label
    if label == "safe":
        headline = "every property holds in every execution the environment allows"
    elif label == "unsafe":
        headline = f"{len(failing)} of {len(props)} properties can fail: " + ", ".join(failing)
    else:
        headline = f"{result.reason or 'a limit was hit'}; nothing is proved"
    cxs = []
    for k, c in enumerate(result.counterexamples, 1):
        grid = grid_of(c.model, c.violations)
        for e in grid.events:
            file, line = (action_lines or {}).get(e.time, ("", 0))
            e.file, e.line, e.column = file, line, 1 if line else 0
        cxs.append(
            CounterexampleView(f"counterexample {k}", grid.failures, c.initial_state(), grid)
        )
    acts = ", ".join(f"{a.time}: {a.shown}" for a in result.actions) or "(none)"
    stats = [
        ("actions", acts),
        ("horizon", f"0..{result.horizon}"),
        ("variables", str(result.variables)),
        ("clauses", str(result.clauses)),
        ("solver calls", str(result.solver_calls)),
        ("time", f"{result.seconds:.2f} s"),
    ]
    reasons = [result.reason] if result.reason else []
    return ReportView(
        "sequence", label, headline, props, cxs, stats, reasons, result.seconds, list(result.files)
    )


# ------------------------------------------------------------------ dec


def from_dec(result: Any, solver: str = "") -> ReportView:
    """The view of a reasoner `RunResult` (`seecer dec`): one grid per model.

    The reasoner checks no properties; the domain's are listed as `unchecked`.
    """
    dom = result.domain
    props = [
        PropertyRow(p.name or "?", p.kind, _location(p), "unchecked", _formula_text(p))
        for p in dom.properties
    ]
    n = result.count
    more = "" if result.exhausted else " (limit reached; there may be more)"
    headline = f"{n} model{'s' if n != 1 else ''}{more}"
    models = []
    for k, m in enumerate(result.models, 1):
        grid = grid_of(m)
        models.append(
            CounterexampleView(
                f"model {k}", [], [format_value(f) for f in m.true_fluents(m.tmin)], grid
            )
        )
    total = result.encode_seconds + result.solve_seconds
    stats = [
        ("variables", str(result.encoding.num_vars)),
        ("clauses", str(len(result.encoding.clauses))),
        ("solver", solver),
        ("encoding", f"{result.encode_seconds:.2f} s"),
        ("solving", f"{result.solve_seconds:.2f} s"),
    ]
    reasons = []
    if n == 0:
        from seecer.dec.report import explain_unsat

        reasons = explain_unsat(result)
    return ReportView(
        "dec",
        "satisfiable" if n else "unsatisfiable",
        headline,
        props,
        models,
        stats,
        reasons,
        total,
        list(dom.files),
    )
