"""An incremental DEC reasoning session: ground each timepoint once, solve many times.

The plan verifier adds one timepoint per performed action and asks thousands of
questions along many paths. A `Session` keeps one solver and one grounding:

- `extend()` grounds layer H+1 only (DEC axioms from H to H+1, the completion of
  Happens at H, the sentence instances whose latest timepoint is H+1). Every
  clause of layer L carries the activation literal of L, so moving the horizon
  down (`set_horizon`) or back up costs nothing: a query at horizon H assumes the
  literals of layers 0..H, and layers built earlier are reused, never re-ground.
- An instance that only exists in truncated form at the current horizon (a part
  of it mentions a later timepoint and was dropped, as in the one-shot grounding)
  is added under the horizon's own literal and re-ground when the horizon grows.
- `push()`/`pop()` open and close scopes for path facts (`add_clause`,
  `happens_exactly`, formulas): a scope is an activation literal, so popping is
  one unit clause and the solver keeps what it learned.

The models of a session at horizon H are exactly those of the one-shot encoding
with `range time 0 H` (tested on every shipped example).
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass

from seecer.dec import ir, sat
from seecer.dec.backends import Backend, make_backend
from seecer.dec.cnf import GF, mk_or, neg
from seecer.dec.domain import Domain, Sentence
from seecer.dec.encode import BUILTIN_ORIGIN, Encoder, Encoding, state_keys
from seecer.dec.instantiate import Out
from seecer.dec.model import DecModel
from seecer.dec.solve import decode
from seecer.dec.timing import (
    fixed_time,
    horizon_dependent,
    mentions_time,
    time_as_data,
    time_window,
)
from seecer.errors import SeecerError


@dataclass
class SessionStats:
    ground_seconds: float = 0.0
    solve_seconds: float = 0.0
    solver_calls: int = 0
    layers_built: int = 0


class Session:
    """A growing, scoped DEC encoding over one incremental solver."""

    def __init__(
        self,
        domain: Domain,
        backend: str = "pysat",
        solver: str = "cadical153",
        horizon: int | None = None,
    ) -> None:
        self.dom = domain
        tmin = domain.ranges.get("time", (0, 0))[0]
        self.backend_kind, self.solver_name = backend, solver
        # Time as data (a fluent or event with a time argument, e.g. AlarmTime(clock,
        # time)) makes the sorts themselves grow with the horizon: such a session is
        # ground again from scratch at each new horizon (sound, not incremental).
        self.rebuild = time_as_data(domain)
        self._log: list[list] = []
        self._replayable: list[bool] = []
        domain.set_range("time", tmin, tmin)
        self.enc = Encoder(domain)
        self.g = self.enc.g
        self.pool = self.enc.pool
        self.cnf = self.enc.cnf
        self.backend: Backend = make_backend(backend, solver)
        self.stats = SessionStats()
        self.tmin = tmin
        self.horizon = tmin
        self.built = tmin - 1
        self._layer_lits: dict[int, int] = {}
        self._horizon_lits: dict[int, int] = {}
        self._horizon_specific: set[int] = set()  # horizons with clauses of their own
        self._horizon_done: set[int] = set()
        self._scopes: list[int] = []
        self._sent = 0
        # Per layered sentence: values of its time variable whose instances had a part
        # past the horizon when the last layer was built (so are not final yet).
        self._dirty: dict[int, set] = {}
        self._loops: dict[int, object] = {}
        # Completed atoms whose completion is not final yet (see _complete_pending).
        self._pending: list[tuple] = []
        if self.rebuild:
            self._rebuild(tmin)
            if horizon is not None:
                self.set_horizon(horizon)
            return
        start = _time.perf_counter()
        self.enc.classify()
        if self.enc.has_ec:
            self.enc.fix_releases_at(tmin)
        self._plans = []
        for s in self.enc.constraints:
            self._plans.append(self._plan_sentence(s))
        self.stats.ground_seconds += _time.perf_counter() - start
        self._build_layer(tmin)
        self._horizon_clauses(tmin)
        if horizon is not None:
            self.set_horizon(horizon)

    # ------------------------------------------------------------ layers

    def _plan_sentence(self, s: Sentence):
        """How a sentence is ground as the horizon grows.

        - "static": it mentions no timepoint; ground once, in the first layer.
        - "layered": one top-level time variable v and every time argument `v + c`;
          instances of layer L have v in [L - max c, L - min c] and are added once,
          at the first layer where no part of them lies past the horizon.
        - "fixed": every time argument a constant; ground once at the layer of the
          latest (at earlier horizons, like "horizon").
        - "horizon": anything else (nested time quantifiers, `End`, `time+offset`);
          ground again at every horizon, under that horizon's literal.
        """
        origin = self.enc.register(s)
        if not mentions_time(s.formula, self.dom):
            return (s, origin, "static", None)
        if horizon_dependent(s.formula):
            return (s, origin, "horizon", None)
        fixed = fixed_time(s.formula, self.dom)
        if fixed is not None and fixed >= self.tmin:
            return (s, origin, "fixed", fixed)
        window = time_window(s.formula, self.dom)
        if window is None:
            return (s, origin, "horizon", None)
        return (s, origin, "layered", window)

    def _layer_lit(self, layer: int) -> int:
        """The literal activating a layer's clauses. Each implies the one of the
        layer before (a permanent clause), so assuming the top layer's literal
        activates every layer below: a solve passes O(1) assumptions, not one per
        timepoint (deep paths made that a quadratic cost)."""
        lit = self._layer_lits.get(layer)
        if lit is None:
            lit = self.pool.new_aux()
            self._layer_lits[layer] = lit
            if layer > self.tmin:
                self.backend.add_clause([-lit, self._layer_lit(layer - 1)])
        return lit

    def _horizon_lit(self, h: int) -> int:
        lit = self._horizon_lits.get(h)
        if lit is None:
            lit = self.pool.new_aux()
            self._horizon_lits[h] = lit
        return lit

    def _build_layer(self, layer: int) -> None:
        """Ground the clauses whose latest timepoint is `layer` (once)."""
        start = _time.perf_counter()
        enc, cnf = self.enc, self.cnf
        self.g.set_horizon(layer)
        cnf.guard = [-self._layer_lit(layer)]
        cnf.group = ("layer", layer)
        if self.enc.has_ec:
            enc.fix_releases_at(layer)
        enc.complete_layer(layer, self._pending)
        self._complete_pending(layer)
        if layer == self.tmin and enc.has_ec:
            enc.releases_at_start()
        for s, origin, mode, window in self._plans:
            cnf.origin = origin
            if (mode == "static" and layer == self.tmin) or (mode == "fixed" and layer == window):
                self.g.ground_sentence(s.formula, cnf.add)
            elif mode == "layered":
                self._ground_layered(s.formula, layer, window, origin)
        cnf.origin = BUILTIN_ORIGIN
        if layer > self.tmin and enc.has_ec:
            enc.dec_axioms_layer(layer)
        cnf.guard = []
        cnf.group = None
        self.built = layer
        self.stats.layers_built += 1
        self._flush()
        self.stats.ground_seconds += _time.perf_counter() - start

    def _complete_pending(self, layer: int) -> None:
        """Complete the atoms whose completion met a part past the horizon.

        At horizon `layer` such an atom gets the completion the one-shot grounding
        of that horizon would give it, under the horizon's literal; once nothing
        of it lies past the horizon, its final completion goes under the layer's
        literal and it leaves the pending list.
        """
        cnf = self.cnf
        still: list[tuple] = []
        for key in self._pending:
            unit, body, truncated = self.enc.complete_atom(key)
            if truncated:
                still.append(key)
                self._horizon_specific.add(layer)
                cnf.guard, cnf.group = [-self._horizon_lit(layer)], ("horizon", layer)
                self.enc.constrain(key, unit, body)
                cnf.guard, cnf.group = [-self._layer_lit(layer)], ("layer", layer)
            else:
                self.enc.constrain(key, unit, body)
        self._pending = still

    def _ground_layered(self, f: ir.Formula, layer: int, window, origin: int) -> None:
        """Add the instances of a layered sentence that become final at `layer`.

        An instance is final at the first layer where nothing of it lies past the
        horizon; before that, its truncated form goes under the horizon's literal.
        """
        name, _low, high = window
        # v itself is a timepoint (<= layer); its instances are final by layer v + high.
        values = range(max(self.tmin, layer - max(high, 0)), layer + 1)
        cnf = self.cnf
        layer_guard = [-self._layer_lit(layer)]
        horizon_guard = [-self._horizon_lit(layer)]
        dirty_before = self._dirty.get(origin, set())
        dirty: set = set()
        tmin = self.tmin

        def first_time(v: int) -> bool:
            return layer == max(tmin, v) or v in dirty_before

        def sink(inst: GF, _layer: int, truncated: bool, binding: tuple) -> None:
            v = binding[0]
            if truncated:
                dirty.add(v)
                self._horizon_specific.add(layer)
                cnf.guard = horizon_guard
                cnf.group = ("horizon", layer)
                cnf.add(inst)
                cnf.guard = layer_guard
                cnf.group = ("layer", layer)
            elif first_time(v):
                cnf.add(inst)

        def on_truncated(env) -> None:
            v = env.get(name)
            if v is not None:
                dirty.add(v)

        loop = self._loops.get(origin)
        if loop is None:
            loop = self.g._quant_loop(f, True, first=name)
            self._loops[origin] = loop
        loop.run({}, sink=sink, layered=True, window={name: values}, on_truncated=on_truncated)
        self._dirty[origin] = dirty

    def _horizon_clauses(self, h: int) -> None:
        """Clauses valid at horizon h only: truncated instances were added while
        building layer h; horizon-dependent sentences are ground here, once per h."""
        if h in self._horizon_done:
            return
        start = _time.perf_counter()
        self.g.set_horizon(h)
        cnf = self.cnf
        cnf.guard = [-self._horizon_lit(h)]
        cnf.group = ("horizon", h)
        before = len(cnf.clauses)
        for s, origin, mode, window in self._plans:
            # a sentence with constant times is complete from its latest one on
            if mode != "horizon" and not (mode == "fixed" and h < window):
                continue
            cnf.origin = origin
            self.g.ground_sentence(s.formula, cnf.add)
        if len(cnf.clauses) > before:
            self._horizon_specific.add(h)
        cnf.guard = []
        cnf.group = None
        cnf.origin = BUILTIN_ORIGIN
        self._horizon_done.add(h)
        self._flush()
        self.stats.ground_seconds += _time.perf_counter() - start

    def _flush(self) -> None:
        """Send the clauses produced since the last flush to the solver."""
        clauses = self.cnf.clauses
        if self._sent < len(clauses):
            self.backend.add_clauses(clauses[self._sent :])
            self._sent = len(clauses)

    def _rebuild(self, h: int) -> None:
        """Ground everything for horizon h from scratch and replay the open scopes."""
        start = _time.perf_counter()
        for replayable in self._replayable:
            if not replayable:
                raise SeecerError(
                    "cannot change the horizon inside a scope holding raw clauses "
                    "(this domain uses time as data, so the session re-grounds)"
                )
        self.dom.set_range("time", self.tmin, h)
        self.enc = Encoder(self.dom)
        self.enc.encode()
        self.g, self.pool, self.cnf = self.enc.g, self.enc.pool, self.enc.cnf
        if getattr(self, "backend", None) is not None:
            self.backend.close()
        self.backend = make_backend(self.backend_kind, self.solver_name)
        self._sent = 0
        self.horizon = self.built = h
        self.stats.layers_built += 1
        logs = self._log
        self._scopes, self._log, self._replayable = [], [], []
        self._flush()
        self.stats.ground_seconds += _time.perf_counter() - start
        for ops in logs:
            self.push()
            for op in ops:
                op()

    def extend(self) -> int:
        """Add one timepoint; returns the new horizon."""
        self.set_horizon(self.horizon + 1)
        return self.horizon

    def set_horizon(self, h: int) -> None:
        """Make h the last timepoint, grounding any layer not built yet."""
        if h < self.tmin:
            raise SeecerError(f"horizon {h} is before the first timepoint {self.tmin}")
        if self.rebuild:
            if h != self.horizon:
                self._rebuild(h)
            return
        while self.built < h:
            self._build_layer(self.built + 1)
        self._horizon_clauses(h)
        self.horizon = h
        self.g.set_horizon(h)

    def grows_from(self, h: int) -> bool:
        """Is every clause active at horizon h also active at h+1 (the same scopes
        open)? Then a model at h+1 is one at h too, and what was refuted at h stays
        refuted. Not so when some instance exists in truncated form at h only."""
        return not self.rebuild and h not in self._horizon_specific

    # ------------------------------------------------------------ scopes and facts

    def push(self) -> int:
        """Open a scope: what is added until `pop` holds only inside it. Its literal
        implies the enclosing scope's (as layers do), so only the innermost one is
        assumed."""
        lit = self.pool.new_aux()
        if self._scopes and not self.rebuild:
            self.backend.add_clause([-lit, self._scopes[-1]])
        self._scopes.append(lit)
        self._log.append([])
        self._replayable.append(True)
        return len(self._scopes)

    def pop(self) -> None:
        """Close the innermost scope; its clauses are disabled for good."""
        if not self._scopes:
            raise SeecerError("pop without push")
        lit = self._scopes.pop()
        self._log.pop()
        self._replayable.pop()
        self.backend.add_clause([-lit])

    @property
    def depth(self) -> int:
        return len(self._scopes)

    def _scope_guard(self) -> list[int]:
        return [-self._scopes[-1]] if self._scopes else []

    def literal(self, pred: str, args: tuple) -> GF:
        """The literal (or constant) of a ground atom, creating its variable if needed."""
        key = (pred, args)
        known = self.g.fixed.get(key)
        if known is not None:
            return known
        return self.pool.var(key)

    def _record(self, op) -> None:
        if self._log:
            self._log[-1].append(op)

    def add(self, g: GF, _replayable: bool = False) -> None:
        """Assert a ground formula (over this session's variables) in the current scope."""
        if not _replayable and self._replayable:
            self._replayable[-1] = False
        self.cnf.guard = self._scope_guard()
        self.cnf.group = ("scope", self._scopes[-1] if self._scopes else 0)
        self.cnf.add(g)
        self.cnf.guard = []
        self.cnf.group = None
        self._flush()

    def add_clause(self, lits: Sequence[int]) -> None:
        self.add(mk_or(list(lits)))

    def add_formula(self, f: ir.Formula, polarity: bool = True) -> GF:
        """Ground a closed typed formula at the current horizon and assert it in scope."""
        g = self.ground(f, polarity)
        self.add(g, _replayable=True)
        self._record(lambda: self.add_formula(f, polarity))
        return g

    def add_atoms_clause(self, atoms: Sequence[tuple[tuple, bool]]) -> None:
        """In the current scope: at least one of these (atom key, truth) holds."""
        lits = []
        for key, positive in atoms:
            lit = self.literal(*key)
            lits.append(lit if positive else neg(lit))
        self.add(mk_or(lits), _replayable=True)
        self._record(lambda: self.add_atoms_clause(atoms))

    def ground(self, f: ir.Formula, polarity: bool = True, env: dict | None = None) -> GF:
        """Ground a typed formula at the current horizon (not asserted): closed, or
        with its free variables bound by `env`."""
        self.g.set_horizon(self.horizon)
        start = _time.perf_counter()
        try:
            g = self.g.compile(f, polarity)(env or {})
        except Out:
            g = polarity  # a dropped instance is neutral
        self._flush()
        self.stats.ground_seconds += _time.perf_counter() - start
        return g

    def lit(self, g: GF) -> int:
        """A literal implying the ground formula g (for use as an assumption)."""
        x = self.cnf.lit_pos(g)
        self._flush()
        return x

    def happens_exactly(self, t: int, events: Iterable[ir.Value]) -> None:
        """In the current scope: at t these events happen and no other does."""
        chosen = set(events)
        out: list[GF] = []
        for e in self.dom.domain("event"):
            lit = self.literal("Happens", (e, t))
            out.append(lit if e in chosen else neg(lit))
        from seecer.dec.cnf import mk_and

        self.add(mk_and(out), _replayable=True)
        self._record(lambda: self.happens_exactly(t, chosen))

    def happens_when(self, t: int, events: Sequence[tuple[ir.Value, GF]]) -> None:
        """In the current scope: at t each listed event happens exactly when its
        condition (a formula over this session's variables) holds; no other does."""
        from seecer.dec.cnf import mk_and

        conds = dict(events)
        out: list[GF] = []
        for e in self.dom.domain("event"):
            lit = self.literal("Happens", (e, t))
            g = conds.get(e, False)
            out.append(mk_and([mk_or([neg(lit), g]), mk_or([lit, neg(g)])]))
        self.add(mk_and(out))

    # ------------------------------------------------------------ solving

    def assumptions(self) -> list[int]:
        if self.rebuild:
            return list(self._scopes)
        # The top layer's and the innermost scope's literals imply the others.
        lits = [self._layer_lits[self.horizon], self._horizon_lit(self.horizon)]
        if self._scopes:
            lits.append(self._scopes[-1])
        return lits

    def solve(self, assumptions: Sequence[int] = ()) -> bool | None:
        """Is there a model at the current horizon, in the current scope?"""
        start = _time.perf_counter()
        self._flush()
        result = self.backend.solve(self.assumptions() + list(assumptions))
        self.stats.solve_seconds += _time.perf_counter() - start
        self.stats.solver_calls += 1
        return result

    def core(self) -> list[int]:
        return self.backend.core()

    # ------------------------------------------------------------ explaining

    def describe_origin(self, origin: int) -> str:
        """The source sentence a clause came from, located ("file:line:col: ...")."""
        from types import SimpleNamespace

        from seecer.dec.report import describe_origin

        return describe_origin(SimpleNamespace(encoding=self._encoding()), origin)  # type: ignore[arg-type]

    def solve_at(self, depth: int, horizon: int, assumptions: Sequence[int] = ()) -> bool | None:
        """Is there a model of an earlier state of this session: only its first
        `depth` scopes open, at `horizon` (<= the current one)? None also when the
        session cannot say (it re-grounds: time as data)."""
        if self.rebuild or horizon not in self._layer_lits:
            return None
        lits = [self._layer_lits[horizon], self._horizon_lit(horizon), *assumptions]
        if depth:
            lits.append(self._scopes[depth - 1])
        self._flush()
        return self.backend.solve(lits)

    def unsat_core(
        self,
        tag: Callable[[tuple | None, int], Hashable],
        depth: int | None = None,
        horizon: int | None = None,
        assumptions: Sequence[int] = (),
    ) -> list | None:
        """The tags of an unsatisfiable core of the clauses active with the first
        `depth` scopes open at `horizon` (default: now), `assumptions` added as
        facts; None if they have a model. Each active clause is tagged by
        `tag(group, origin)`: its group (("layer", L), ("horizon", h), ("scope", k)
        for the k-th open scope, or None for clauses always active) and the
        sentence it came from (an origin of the encoder)."""
        depth = len(self._scopes) if depth is None else depth
        horizon = self.horizon if horizon is None else horizon
        scope_index = {lit: k for k, lit in enumerate(self._scopes[:depth], 1)}
        tagged: list[tuple[list[int], Hashable]] = []
        top = 0
        for clause, group, origin in zip(
            self.cnf.clauses, self.cnf.groups, self.cnf.origins, strict=True
        ):
            shown: tuple | None = None
            if group is None:
                body = clause
            elif group[0] == "layer" and group[1] <= horizon and not self.rebuild:
                body, shown = clause[:-1], group
            elif group[0] == "horizon" and group[1] == horizon and not self.rebuild:
                body, shown = clause[:-1], group
            elif group[0] == "scope" and group[1] == 0:
                body, shown = clause, ("scope", 0)
            elif group[0] == "scope" and group[1] in scope_index:
                body, shown = clause[:-1], ("scope", scope_index[group[1]])
            else:
                continue  # a later layer, another horizon, a closed or later scope
            tagged.append((body, tag(shown, origin)))
            top = max(top, max((abs(v) for v in body), default=0))
        tagged += [([a], tag(("assumption", a), BUILTIN_ORIGIN)) for a in assumptions]
        top = max([top, *(abs(a) for a in assumptions)])
        backend = make_backend(self.backend_kind, self.solver_name, watch=False)
        try:
            core = sat.unsat_core(backend, tagged, top)
        finally:
            backend.close()
        return core or None

    def shown_vars(self) -> list[int]:
        """Atoms of the active clauses and the state of inertial fluents up to the horizon."""
        active: set = {("layer", layer) for layer in range(self.tmin, self.horizon + 1)}
        active.add(("horizon", self.horizon))
        active.add(("scope", 0))
        active.update(("scope", lit) for lit in self._scopes)
        if self.rebuild:
            active.add(None)
        keys = self.pool.keys
        used: set[int] = set()
        for clause, group in zip(self.cnf.clauses, self.cnf.groups, strict=True):
            if group in active:
                for lit in clause:
                    v = abs(lit)
                    if keys[v] is not None:
                        used.add(v)
        if self.enc.has_ec:
            for key in state_keys(self.dom, self.g.fixed, self.tmin, self.horizon):
                used.add(self.pool.var(key))
        self._flush()
        return sorted(used)

    def model(self, shown: list[int] | None = None) -> DecModel:
        """The model of the last successful solve, decoded (atoms up to the horizon)."""
        shown = self.shown_vars() if shown is None else shown
        values = decode(self._encoding(), self.backend.true_vars(), shown).values
        h = self.horizon
        values = {k: v for k, v in values.items() if self._latest_time(k) <= h}
        return DecModel(values, self.tmin, h)

    def _latest_time(self, key: tuple) -> int:
        """The latest timepoint an atom mentions (Happens(e,t): t+1); -1 for none."""
        pred, args = key
        sym = self.dom.symbols.get(pred)
        if sym is None:
            return -1
        times = [a for a, srt in zip(args, sym.arg_sorts, strict=True) if srt == "time"]
        if not times:
            return -1
        return max(times) + (1 if pred == "Happens" else 0)

    def _encoding(self) -> Encoding:
        return self.enc.encoding()

    def models(self, limit: int = 10) -> tuple[list[DecModel], bool]:
        """Up to `limit` models (0: all) at the current horizon; (models, exhausted)."""
        shown = self.shown_vars()
        out: list[DecModel] = []
        self.push()
        try:
            # blocking clauses go into the scope, which the pop below disables
            exhausted = sat.enumerate_models(
                self, shown, limit, lambda _: out.append(self.model(shown))
            )
        finally:
            self.pop()
        return out, exhausted

    def true_vars(self) -> set[int]:
        """The variables true in the last model."""
        return self.backend.true_vars()

    def close(self) -> None:
        self.backend.close()
