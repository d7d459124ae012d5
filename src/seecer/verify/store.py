"""The `ConstraintStore` of a plan's search, over one incremental DEC `Session`.

The session's scopes mirror the current path: one scope per assumption and per
timepoint. A new run replays the shared prefix of the previous one without
touching the solver (`ScopeReplay`), pops back to where it diverges, and
continues from there. Conditions (`Expr`, over ground atom keys) become the
session's ground formulas here, once per session (`build`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from seecer.dec.cnf import GF, mk_and, mk_or, neg
from seecer.dec.session import Session
from seecer.symex.path import PathState, PathStop
from seecer.symex.search import PathEnd
from seecer.symex.values import FALSE, TRUE, Expr
from seecer.verify.counterexample import evaluate


class ScopeReplay:
    """The session's scope stack as a list of operations shared between runs."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.applied: list[tuple] = []
        self.horizons: list[int] = []
        self.labels: list[str] = []  # what each scope holds, for explanations
        self.pos = 0

    def start(self) -> None:
        self.pos = 0

    def forget_last(self) -> None:
        """The last operation's check found a violation: the next run applies it
        again (and checks it again) instead of reusing it as checked."""
        if self.pos:
            self.applied[self.pos - 1] = ("violated", self.pos)

    def op(
        self,
        key: tuple,
        apply: Callable[[], None],
        horizon_after: int | None = None,
        label: str = "",
    ) -> bool:
        """Apply an operation in a new scope, or reuse it from the previous run (False);
        `label` says what it holds (in explanations of an inconsistency)."""
        s = self.session
        if self.pos < len(self.applied) and self.applied[self.pos] == key:
            self.pos += 1
            return False
        self.sync()
        s.push()
        apply()
        self.applied.append(key)
        self.horizons.append(horizon_after if horizon_after is not None else self.horizon())
        self.labels.append(label)
        self.pos += 1
        return True

    def horizon(self) -> int:
        return self.horizons[self.pos - 1] if self.pos else self.session.tmin

    def sync(self) -> None:
        """Drop the scopes of the previous run beyond the current position."""
        s = self.session
        while len(self.applied) > self.pos:
            s.pop()
            self.applied.pop()
            self.horizons.pop()
            self.labels.pop()
        if s.horizon != self.horizon():
            s.set_horizon(self.horizon())


def build(expr: Expr, session: Session) -> GF:
    """`expr` as a ground formula of `session` (cached per session: conditions are
    hash-consed, and a re-ground session gets its own cache)."""
    cache = session.__dict__.setdefault("_sym_built", {})
    g = cache.get(expr)
    if g is None:
        g = _build_new(expr, session)
        cache[expr] = g
    return g


def _build_new(expr: Expr, session: Session) -> GF:
    kind = expr.kind
    if kind == "atom":
        pred, args = expr.arg
        return session.literal(pred, args)
    if kind == "not":
        return neg(build(expr.arg, session))
    if kind == "or":
        return mk_or(build(x, session) for x in expr.arg)
    if kind == "and":
        return mk_and(build(x, session) for x in expr.arg)
    return bool(expr.arg)


class SessionStore:
    """`ConstraintStore` over `session`; `explain(store, path, step, assumptions)`
    describes a path without a model (the detail of its `PathEnd.INCONSISTENT`
    record)."""

    def __init__(self, session: Session, explain: Callable[..., Any]) -> None:
        self.session = session
        self.replay = ScopeReplay(session)
        self.explain = explain
        self.path: PathState | None = None

    def start(self, path: PathState) -> None:
        """A new run: its scopes are replayed from the first."""
        self.path = path
        self.replay.start()

    def build(self, expr: Expr) -> GF:
        return build(expr, self.session)

    def assume(self, cond: Expr) -> None:
        s = self.session
        taken = self.path.taken if self.path is not None else []
        label = f"the path's decision {taken[-1].label}: {taken[-1].text}" if taken else ""
        self.replay.op(("assume", cond), lambda: s.add(build(cond, s)), label=label)

    def satisfiable(self, cond: Expr) -> bool | None:
        if cond is TRUE:
            return True
        if cond is FALSE:
            return False
        self.replay.sync()
        s = self.session
        g = build(cond, s)
        if g is True or g is False:
            return g
        return s.solve([s.lit(g)])

    def with_models(self, conds: Mapping[Any, Expr], candidates: Sequence[Any]) -> list:
        """Ask for a model of some candidate not found yet, note all it satisfies,
        repeat: at most one solver call per candidate, plus one that finds none.

        Asking each time for a model of the open candidates (rather than excluding
        the found ones) matters when the environment allows a model with none of
        a choice's values: such a model is not an execution of the plan (the
        action returned nothing) and must not end the enumeration."""
        self.replay.sync()
        s = self.session
        built = {o: build(conds[o], s) for o in candidates}
        return self.with_models_built(built, [o for o in candidates if built[o] is not False])

    def with_models_built(self, built: Mapping[Any, GF], candidates: Sequence[Any]) -> list:
        """`with_models` for formulas already built, in the current scope."""
        s = self.session
        found: list = []
        open_ = list(candidates)
        while open_:
            some = mk_or(built[o] for o in open_)
            result = s.solve([] if some is True else [s.lit(some)])
            if result is None:
                raise PathStop(PathEnd.UNKNOWN)
            if not result:
                break
            true = s.backend.model_view()
            hit = [o for o in open_ if evaluate(built[o], true)]
            found.extend(hit)
            open_ = [o for o in open_ if o not in hit]
        return found

    def ensure_consistent(self) -> None:
        self.replay.sync()
        result = self.session.solve()
        if result is None:
            raise PathStop(PathEnd.UNKNOWN)
        if result is False:
            self.inconsistent()

    def inconsistent(self, step: int | None = None, option: GF | None = None) -> None:
        """The path has no model (with `option`, the condition of one option of a
        symbolic perform, when given): it ends as an inconsistency at `step`, by
        default its last timepoint with actions."""
        path = self.path
        assert path is not None
        s = self.session
        extra = [] if option is None or option is True else [s.lit(option)]
        when = path.last_step() if step is None else step
        detail = self.explain(self, path, when, extra)
        raise PathStop(PathEnd.INCONSISTENT, detail)
