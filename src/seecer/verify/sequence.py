"""Verify a fixed action sequence against an environment's safety and goal properties.

The reduction (the paper's, to DEC model finding): with the horizon 0..n set by
the n actions, action i happens at timepoint i-1 and Happens is circumscribed
over the sequence: for every event e and timepoint t < n, Happens(e,t) holds
iff e is action t+1. A fresh atom U stands for the disjunction of the
properties' violations (U <-> !P1 | ... | !Pk); a model of environment +
sequence + U is a counterexample, and no model proves the sequence safe.

Choices:

- "Nothing else happens" is exact: the environment's own `completion Happens`
  is dropped (the sequence's closure replaces it), and an environment that
  forces some other event (a trigger axiom, a `Happens` fact) contradicts the
  sequence; that is reported as an inconsistency, never as Safe.
- Before any claim of Safe, environment + sequence (without U) must have a
  model; otherwise every property would hold vacuously. The shortest prefix of
  the sequence that is already inconsistent and an unsatisfiable core (source
  lines) are reported instead (`InconsistentSequence`, exit 2).
- Every failing property is reported: a model violating some not-yet-reported
  property is found, every property it violates is recorded with that model,
  and the search continues for the rest (one SAT call per distinct
  counterexample, plus one that proves the remaining properties).
- A limit (`timeout`) that interrupts the solver yields Unknown, never Safe.
"""

from __future__ import annotations

import copy
import time as _time
from collections.abc import Sequence
from dataclasses import dataclass, field
from types import SimpleNamespace

from seecer import stopping
from seecer.dec import ir
from seecer.dec import sat as satlib
from seecer.dec import syntax as st
from seecer.dec.backends import Backend, make_backend
from seecer.dec.cnf import GF
from seecer.dec.domain import Domain, Sentence
from seecer.dec.encode import Encoder, Encoding
from seecer.dec.parser import parse_formula
from seecer.dec.report import describe_origin
from seecer.dec.solve import decode
from seecer.errors import SeecerError
from seecer.verify.counterexample import Counterexample, Violation, evaluate, find_instance
from seecer.verify.properties import select_properties, violation
from seecer.verify.verdict import Verdict

DEFAULT_SOLVER = "glucose4"
# PySAT's CaDiCaL bindings (every version in python-sat 1.9, `interruptible` says) cannot be
# interrupted, so a timeout needs another solver.
_NO_INTERRUPT = ("cadical",)


@dataclass(frozen=True)
class Action:
    """Action `index` (1-based) of the sequence: a ground event happening at `time`."""

    index: int
    text: str
    event: ir.Value
    time: int

    @property
    def shown(self) -> str:
        return ir.format_value(self.event)


@dataclass
class PropertyStatus:
    name: str
    kind: str
    span: st.Span
    status: str  # "holds", "fails", "unknown"
    counterexample: int | None = None  # index into SequenceResult.counterexamples


@dataclass
class SequenceResult:
    """The outcome of `verify_sequence`."""

    verdict: Verdict
    actions: list[Action]
    horizon: int
    properties: list[PropertyStatus]
    counterexamples: list[Counterexample] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    reason: str | None = None  # why the verdict is Unknown
    files: list[str] = field(default_factory=list)
    variables: int = 0
    clauses: int = 0
    solver_calls: int = 0
    seconds: float = 0.0

    @property
    def counterexample(self) -> Counterexample | None:
        """The first counterexample (None when no property fails)."""
        return self.counterexamples[0] if self.counterexamples else None

    @property
    def violations(self) -> list[Violation]:
        """One failing instance per failing property, in property order."""
        by_name = {v.property: v for c in self.counterexamples for v in c.violations}
        return [by_name[p.name] for p in self.properties if p.name in by_name]


class InconsistentSequence(SeecerError):
    """Environment + sequence have no model: every property would hold vacuously."""

    def __init__(
        self,
        message: str,
        span: st.Span | None,
        prefix: int | None,
        core: list[str],
        actions: list[Action],
    ) -> None:
        super().__init__(message, span)
        self.prefix = prefix  # actions needed for the inconsistency (0: the environment)
        self.core = core
        self.actions = actions
        self.warnings: list[str] = []

    @property
    def time(self) -> int | None:
        """The timepoint of the first action that cannot happen (None: the environment)."""
        if not self.prefix:
            return None
        return self.prefix - 1


# ------------------------------------------------------------------ actions


def _action_error(index: int, text: str, msg: str, column: int | None = None) -> SeecerError:
    where = f"action {index} '{text}'"
    if column is not None:
        where += f", column {column}"
    return SeecerError(f"{where}: {msg}")


def parse_action(dom: Domain, text: str, index: int) -> ir.Value:
    """Resolve the text of action `index` (1-based) to a ground event value.

    `Left`, `Left()` and `PickUp(Robot1, Cup)` are accepted; an unknown event, a
    fluent or predicate, a wrong arity, an unknown or ill-sorted constant and a
    variable are errors naming the action and the column of the culprit.
    """
    try:
        f = parse_formula(text, f"action {index}")
    except SeecerError as exc:
        col = exc.span.column if exc.span is not None else None
        raise _action_error(index, text, exc.message, col) from None
    if not isinstance(f, st.Atom):
        raise _action_error(index, text, "an action must be one ground event term", 1)
    return _resolve_app(dom, f.pred, f.args, f.span, "event", index, text, top=True)


def _action_text(action: object, index: int) -> str:
    """An action given as text, or as a tuple (`("PickUp", "Robot1", "Cup")`)."""
    if isinstance(action, str):
        return action
    if isinstance(action, tuple | list) and action and isinstance(action[0], str):
        name, args = action[0], [str(a) for a in action[1:]]
        return f"{name}({', '.join(args)})" if args else name
    raise _action_error(index, str(action), "an action is a string or a tuple (event, args...)")


def _describe_symbol(dom: Domain, name: str) -> str:
    sym = dom.symbols.get(name)
    if sym is None:
        return f"a constant of sort '{dom.constants[name]}'"
    if sym.kind == "ctor":
        return f"a {sym.sort}" if sym.sort in ("fluent", "event") else f"a term of '{sym.sort}'"
    return f"a {sym.kind}"


def _resolve_app(
    dom: Domain,
    name: str,
    args: tuple[st.Term, ...],
    span: st.Span,
    sort: str,
    index: int,
    text: str,
    top: bool = False,
) -> ir.Value:
    col = span.column
    sym = dom.symbols.get(name)
    if sym is None or sym.kind != "ctor" or not dom.is_subsort(sym.sort, sort):
        if top:
            events = sorted(s.name for s in dom.symbols_of("ctor", "event"))
            known = f" (events: {', '.join(events)})" if events else ""
            if sym is None and name not in dom.constants:
                msg = f"unknown event '{name}'{known}"
            else:
                msg = f"'{name}' is {_describe_symbol(dom, name)}, not an event{known}"
        elif sym is None and name not in dom.constants:
            msg = f"undeclared constant '{name}'"
        else:
            msg = f"'{name}' is {_describe_symbol(dom, name)}, not of sort '{sort}'"
        raise _action_error(index, text, msg, col)
    if len(args) != len(sym.arg_sorts):
        n = len(sym.arg_sorts)
        raise _action_error(
            index,
            text,
            f"'{name}' takes {n} argument{'s' if n != 1 else ''}, given {len(args)}",
            col,
        )
    values: list[ir.Value] = []
    for i, (a, s) in enumerate(zip(args, sym.arg_sorts, strict=True), start=1):
        values.append(_resolve_arg(dom, a, s, name, i, index, text))
    return (name, *values)


def _resolve_arg(
    dom: Domain, a: st.Term, sort: str, owner: str, i: int, index: int, text: str
) -> ir.Value:
    col = a.span.column
    what = f"argument {i} of '{owner}'"
    if isinstance(a, st.Var):
        raise _action_error(
            index, text, f"{what} is a variable '{a.name}'; an action must be ground", col
        )
    if isinstance(a, st.Neg) and isinstance(a.operand, st.Int):
        a = st.Int(-a.operand.value, a.span)
    if isinstance(a, st.Int):
        if not dom.in_sort(a.value, sort):
            raise _action_error(index, text, f"{what} must be of sort '{sort}', got {a.value}", col)
        return a.value
    if isinstance(a, st.Name):
        if a.name in dom.constants:
            own = dom.constants[a.name]
            if not dom.is_subsort(own, sort):
                raise _action_error(
                    index,
                    text,
                    f"{what} must be of sort '{sort}', got '{a.name}' of sort '{own}'",
                    col,
                )
            return a.name
        return _resolve_app(dom, a.name, (), a.span, sort, index, text)
    if isinstance(a, st.App):
        return _resolve_app(dom, a.name, a.args, a.span, sort, index, text)
    raise _action_error(index, text, f"{what} must be a constant, an integer or a term", col)


# ------------------------------------------------------------------ domain


def prepare_domain(dom: Domain, horizon: int) -> tuple[Domain, list[str]]:
    """A copy of dom with time 0..horizon and without `completion Happens`; and warnings."""
    notes: list[str] = []
    span = dom.range_spans.get("time")
    if "time" in dom.ranges and span is not None:
        lo, hi = dom.ranges["time"]
        notes.append(
            f"{span}: warning: `range time {lo} {hi}` ignored: the horizon comes from the "
            f"action sequence (time 0..{horizon})"
        )
    out = copy.copy(dom)
    out.ranges = dict(dom.ranges)
    out.ranges["time"] = (0, horizon)
    out.range_spans = {k: v for k, v in dom.range_spans.items() if k != "time"}
    out._domain_cache = {}
    out._set_cache = {}
    kept = [c for c in dom.completions if c.pred != "Happens"]
    for c in dom.completions:
        if c.pred == "Happens":
            notes.append(
                f"{c.span}: note: `completion Happens` ignored: the action sequence "
                "circumscribes Happens (exactly the given actions happen)"
            )
    out.completions = kept
    return out, notes


# ------------------------------------------------------------------ solving


class _Limit(Exception):
    """The solver was interrupted (timeout)."""


def _solver(name: str, clauses: list[list[int]], budget: stopping.Budget | None) -> Backend:
    """One incremental PySAT back end over these clauses, under the run's budget
    (its deadline interrupts a running call; Ctrl-C too: it is watched)."""
    backend = make_backend("pysat", name)
    backend.add_clauses(clauses)
    backend.budget = budget
    return backend


def _solve(backend: Backend, assumptions: Sequence[int] = ()) -> bool:
    """True (a model) or False (none); raises _Limit when the budget stops the call."""
    try:
        result = backend.solve(assumptions)
    except stopping.Interrupted:
        raise _Limit from None
    if result is None:
        raise _Limit
    return result


@dataclass
class _Problem:
    dom: Domain
    enc: Encoding
    actions: list[Action]
    action_origin: dict[int, Action]  # origin tag -> action
    base: int  # number of clauses of environment + sequence


def _encode(dom: Domain, actions: list[Action]) -> _Problem:
    enc = Encoder(dom).encode()
    g = enc.grounder
    pool = enc.pool
    events = dom.domain("event")
    origin_of: dict[int, Action] = {}
    for a in actions:
        origin = len(enc.origins_text)
        enc.origins_text.append(
            Sentence(ir.FBool(True), None, st.Span(f"action {a.index}", 1, 1), "sequence")
        )
        origin_of[origin] = a
        enc.cnf.origin = origin
        for e in events:
            key = ("Happens", (e, a.time))
            want = e == a.event
            fixed = g.fixed.get(key)
            if fixed is not None:
                if fixed != want:
                    enc.cnf.emit([])  # the environment fixes this occurrence otherwise
                continue
            v = pool.var(key)
            enc.cnf.emit([v] if want else [-v])
    enc.cnf.origin = -3
    return _Problem(dom, enc, actions, origin_of, len(enc.clauses))


def _describe(problem: _Problem, origin: int) -> str:
    a = problem.action_origin.get(origin)
    if a is not None:
        return (
            f"action {a.index} '{a.text}': Happens({a.shown}, {a.time}) "
            f"and no other event at timepoint {a.time}"
        )
    return describe_origin(SimpleNamespace(encoding=problem.enc), origin)  # type: ignore[arg-type]


def _core(problem: _Problem, solver: str, upto: int) -> list[int]:
    """An unsatisfiable core (origin tags) of environment + the first `upto` actions."""
    enc = problem.enc
    clauses = enc.clauses[: problem.base]
    origins = enc.cnf.origins[: problem.base]
    keep = [
        (c, o)
        for c, o in zip(clauses, origins, strict=True)
        if o not in problem.action_origin or problem.action_origin[o].index <= upto
    ]
    backend = make_backend("pysat", solver, watch=False)
    try:
        return satlib.unsat_core(backend, keep, enc.num_vars)
    finally:
        backend.close()


def _inconsistency(problem: _Problem, solver: str) -> InconsistentSequence:
    """Explain why environment + sequence have no model: the shortest bad prefix, a core."""
    enc = problem.enc
    clauses = enc.clauses[: problem.base]
    origins = enc.cnf.origins[: problem.base]
    top = enc.num_vars
    n = len(problem.actions)
    sel = {a.index: top + a.index for a in problem.actions}
    prefix = n
    backend = make_backend("pysat", solver, watch=False)
    try:
        for c, o in zip(clauses, origins, strict=True):
            a = problem.action_origin.get(o)
            backend.add_clause(c if a is None else c + [-sel[a.index]])
        for k in range(n + 1):
            if not backend.solve([sel[i] for i in range(1, k + 1)]):
                prefix = k
                break
    finally:
        backend.close()
    core = _core(problem, solver, prefix)
    lines = [_describe(problem, o) for o in core]
    span = None
    for o in core:
        if 0 <= o < len(enc.origins_text) and o not in problem.action_origin:
            span = enc.origins_text[o].span
            break
    if prefix == 0:
        head = "the environment has no model at all (it contradicts itself)"
    else:
        a = problem.actions[prefix - 1]
        head = f"the environment contradicts action {a.index} '{a.text}' at timepoint {a.time}"
        if prefix == 2:
            head += " (the action before it is consistent with the environment)"
        elif prefix > 2:
            head += f" (the {prefix - 1} actions before it are consistent with the environment)"
    msg = (
        f"{head}; every property would hold vacuously, so nothing is proved\n"
        "  these sentences cannot all hold (an unsatisfiable core):\n"
        + "\n".join(f"    {line}" for line in lines)
    )
    return InconsistentSequence(msg, span, prefix, lines, problem.actions)


def verify_sequence(
    domain: Domain,
    actions: Sequence[str | tuple],
    only: Sequence[str] | None = None,
    solver: str = DEFAULT_SOLVER,
    timeout: float | None = None,
) -> SequenceResult:
    """Check a fixed sequence of actions against the domain's safety and goal properties.

    `actions` are event terms as text (`Left`, `PickUp(Robot1, Cup)`) or tuples
    (`("PickUp", "Robot1", "Cup")`); action i
    happens at timepoint i-1 and the horizon is 0..len(actions). `domain` is not
    modified. Raises SeecerError for bad input and InconsistentSequence when
    environment + sequence have no model.
    """
    start = _time.monotonic()
    budget = stopping.Budget(timeout)
    if timeout is not None:
        if timeout < 0:
            raise SeecerError("--timeout must be 0 or more seconds")
        if solver.lower().startswith(_NO_INTERRUPT):
            raise SeecerError(
                f"solver '{solver}' cannot be interrupted, so --timeout needs another one "
                "(e.g. --solver glucose4 or minisat22)"
            )
    props = select_properties(domain, only)
    n = len(actions)
    dom, notes = prepare_domain(domain, n)
    texts = [_action_text(a, i) for i, a in enumerate(actions, 1)]
    resolved = [
        Action(i, text, parse_action(dom, text, i), i - 1) for i, text in enumerate(texts, 1)
    ]
    problem = _encode(dom, resolved)
    enc = problem.enc
    statuses = [PropertyStatus(p.name or "?", p.kind, p.span, "unknown") for p in props]
    result = SequenceResult(
        Verdict.UNKNOWN, resolved, n, statuses, warnings=notes, files=list(dom.files)
    )

    sat = _solver(solver, enc.clauses[: problem.base], budget)
    seen = problem.base  # clauses of the encoding the solver has
    try:
        consistent: bool | None
        try:
            consistent = _solve(sat)
        except _Limit:
            consistent = None
        if consistent is False:
            exc = _inconsistency(problem, solver)
            exc.warnings = notes
            raise exc

        # The violations, each with a literal x_P -> (P fails).
        enc.cnf.origin = -3
        violations: list[GF] = [violation(enc.grounder, p) for p in props]
        lits = [enc.cnf.lit_pos(v) if v is not False else None for v in violations]
        for i, v in enumerate(violations):
            if v is False:
                statuses[i].status = "holds"
        remaining = [i for i, lit in enumerate(lits) if lit is not None]
        shown = None
        limit_hit = consistent is None
        while remaining:
            u = enc.pool.new_aux()  # U <- the violation of some remaining property
            enc.cnf.emit([-u] + [lits[i] for i in remaining])  # type: ignore[misc]
            sat.add_clauses(enc.clauses[seen:])
            seen = len(enc.clauses)
            try:
                found = _solve(sat, [u])
            except _Limit:
                limit_hit = True
                break
            if not found:
                for i in remaining:
                    statuses[i].status = "holds"
                remaining = []
                break
            true = sat.true_vars()
            if shown is None:
                shown = enc.shown_vars()
            failing = [i for i in remaining if evaluate(violations[i], true)]
            assert failing, "a model of U violates some property"
            found_here: list[Violation] = []
            for i in failing:
                inst = find_instance(dom, enc.grounder, props[i], true, n)
                if inst is None:  # pragma: no cover - the violation is true in the model
                    inst = Violation(props[i].name or "?", props[i].kind, {}, None, props[i])
                found_here.append(inst)
                statuses[i].status = "fails"
                statuses[i].counterexample = len(result.counterexamples)
            result.counterexamples.append(Counterexample(decode(enc, true, shown), found_here))
            remaining = [i for i in remaining if i not in failing]
    finally:
        result.solver_calls = sat.calls
        sat.close()

    if result.counterexamples:
        result.verdict = Verdict.UNSAFE
    elif limit_hit:
        result.verdict = Verdict.UNKNOWN
        result.reason = (
            "interrupted (Ctrl-C)"
            if stopping.requested()
            else f"the solver was interrupted by the timeout ({timeout:g}s)"
        )
    else:
        result.verdict = Verdict.SAFE
    result.variables = enc.num_vars
    result.clauses = len(enc.clauses)
    result.seconds = _time.monotonic() - start
    return result


__all__ = [
    "Action",
    "InconsistentSequence",
    "PropertyStatus",
    "SequenceResult",
    "Verdict",
    "parse_action",
    "prepare_domain",
    "verify_sequence",
]
