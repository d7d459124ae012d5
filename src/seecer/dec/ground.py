"""Instantiate typed formulas over finite sorts into ground formulas.

Formulas are compiled once into Python closures `env -> ground formula`, with
negation pushed inward (each closure knows its polarity). Quantifiers bind
their variables one at a time and evaluate every part of the body as soon as
its variables are bound, so a part that decides the instance (a false
conjunct, a true disjunct) prunes the rest of the enumeration: only instances
that can matter are ever built.

Atoms whose arguments fall outside their sorts (`time+1` past the horizon, a
height out of range, `Happens` at the last timepoint) make the instance they
occur in drop out, as in the DEC reasoner.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

from seecer.dec import ir
from seecer.dec.budget import GroundingBudget, current_limit
from seecer.dec.closures import (
    COMPARE,
    Env,
    FormFn,
    TermFn,
    checked,
    compile_arith,
    compile_junction,
    out,
)
from seecer.dec.cnf import GF, mk_or, neg
from seecer.dec.domain import Domain
from seecer.dec.errors import DecSemanticError
from seecer.dec.instantiate import Out, Part, Planner, QuantLoop
from seecer.dec.shapes import conjuncts, disjuncts, quant_pieces

EFFECT_PREDICATES = ("Initiates", "Terminates", "Releases", "Trajectory", "AntiTrajectory")
CLIP_PREDICATES = ("Clipped", "Declipped")


class AtomPool:
    """Maps ground atoms (pred, args) to SAT variables and back (cf. PySAT's IDPool)."""

    def __init__(self) -> None:
        self.ids: dict[tuple, int] = {}
        self.keys: list[tuple | None] = [None]

    def var(self, key: tuple) -> int:
        v = self.ids.get(key)
        if v is None:
            v = len(self.keys)
            self.ids[key] = v
            self.keys.append(key)
        return v

    def new_aux(self) -> int:
        self.keys.append(None)
        return len(self.keys) - 1

    @property
    def top(self) -> int:
        return len(self.keys) - 1


@dataclass
class Definition:
    """A definitional sentence `[vars] body -> P(head)` used to complete P."""

    pred: str
    head: tuple[ir.Term, ...]
    body: ir.Formula
    variables: tuple[tuple[str, str], ...]
    index: int


def _head_key(term: ir.Term) -> str | None:
    """Index key of the first head argument: its constructor name, if fixed."""
    if isinstance(term, ir.TCtor):
        return term.name
    if isinstance(term, ir.TConst):
        return repr(term.value)
    return None


def _value_key(value: ir.Value) -> str:
    if isinstance(value, tuple):
        return value[0]
    return repr(value)


class Grounder:
    """Compiles and instantiates formulas of one domain over a fixed time range."""

    def __init__(self, dom: Domain, pool: AtomPool) -> None:
        self.dom = dom
        self.pool = pool
        self.tmin, self.tmax = dom.time_range()
        # Definitions per predicate, indexed by the head's first argument.
        self.definitions: dict[str, dict[str | None, list[Definition]]] = {}
        self.completed: set[str] = set()
        self._def_cache: dict[tuple, GF] = {}
        self._def_fns: dict[tuple, FormFn] = {}
        self._cause_cache: dict[tuple, GF] = {}
        self._computed = set(EFFECT_PREDICATES)
        # Atoms fixed while grounding (never SAT variables), e.g. Happens at the last time.
        self.fixed: dict[tuple, bool] = {}
        # For predicates whose completion has been applied: the atoms that may be true.
        self.completed_candidates: dict[str, list[tuple]] = {}
        self._head_cache: dict[tuple, list[tuple]] = {}
        self._pair_index: dict[str, dict[tuple, list[Definition]]] = {}
        # Generator indices shared by every quantifier loop: (pred, filter positions,
        # binder positions) -> (version, index).
        self.gen_indices: dict[tuple, tuple[object, dict]] = {}
        # Horizon bookkeeping for incremental grounding: the latest timepoint an
        # instance mentions (its layer; Happens(e,t) counts as t+1), and whether a
        # part of it was dropped because it lay past the current horizon.
        self.max_time = -1
        self.truncated = False
        self._budget: GroundingBudget | None = None
        self._check_budget()

    def _check_budget(self) -> None:
        """Refuse (located error) a grounding the `--max-instances` bound cannot afford."""
        if current_limit() is None:
            return
        if self._budget is None:
            self._budget = GroundingBudget(self.dom)
        self._budget.check(self.tmin, self.tmax)

    # ------------------------------------------------------------ definitions

    def add_definition(self, d: Definition) -> None:
        by_key = self.definitions.setdefault(d.pred, {})
        key = _head_key(d.head[0]) if d.head else None
        by_key.setdefault(key, []).append(d)
        self._pair_index.pop(d.pred, None)

    def candidates(self, pred: str, args: tuple) -> list[Definition]:
        """The definitions whose head may match args, by their first two arguments."""
        index = self._pair_index.get(pred)
        if index is None:
            index = {}
            for group in self.definitions.get(pred, {}).values():
                for d in group:
                    k0 = _head_key(d.head[0]) if d.head else None
                    k1 = _head_key(d.head[1]) if len(d.head) > 1 else None
                    index.setdefault((k0, k1), []).append(d)
            self._pair_index[pred] = index
        if not index:
            return []
        k0 = _value_key(args[0]) if args else None
        k1 = _value_key(args[1]) if len(args) > 1 else None
        out: list[Definition] = []
        for key in ((k0, k1), (k0, None), (None, k1), (None, None)):
            found = index.get(key)
            if found:
                out.extend(found)
        if k0 is None or k1 is None:
            # Unkeyed arguments: every definition with a matching known key may apply.
            out = [
                d
                for group in index.values()
                for d in group
                if (k0 is None or _head_key(d.head[0]) in (None, k0))
                and (k1 is None or len(d.head) < 2 or _head_key(d.head[1]) in (None, k1))
            ]
        if len(out) > 1:
            unique = {d.index: d for d in out}
            out = [unique[i] for i in sorted(unique)]
        return out

    def defined_value(self, pred: str, args: tuple) -> GF:
        """The disjunction of the bodies of `pred`'s definitions matching `args`."""

        def compute() -> GF:
            parts = []
            for d in self.candidates(pred, args):
                env: Env = {}
                if self._unify_all(d.head, args, env):
                    parts.append(self._definition_body(d, env))
            return mk_or(parts)

        return self._tracked(self._def_cache, (pred, args), compute)

    def _tracked(self, cache: dict, key: tuple, compute: Callable[[], GF]) -> GF:
        """A cached ground value that keeps the horizon bookkeeping right.

        The value's layer is replayed into the current instance on a cache hit; a
        value computed while something lay past the horizon is not cached.
        """
        cached = cache.get(key)
        if cached is not None:
            value, layer = cached
            if layer > self.max_time:
                self.max_time = layer
            return value
        outer_time, outer_trunc = self.max_time, self.truncated
        self.max_time, self.truncated = -1, False
        result = compute()
        layer, truncated = self.max_time, self.truncated
        if not truncated:
            cache[key] = (result, layer)
        self.max_time = max(outer_time, layer)
        self.truncated = outer_trunc or truncated
        return result

    def _definition_body(self, d: Definition, env: Env) -> GF:
        rest = tuple((n, s) for n, s in d.variables if n not in env)
        key = (d.index, frozenset(env))
        fn = self._def_fns.get(key)
        if fn is None:
            body = d.body
            if rest:
                body = ir.FQuant("exists", rest, body)
            fn = self.compile(body, True)
            self._def_fns[key] = fn
        try:
            return fn(env)
        except Out:
            return False

    def _unify_all(self, pats: tuple[ir.Term, ...], values: tuple, env: Env) -> bool:
        for p, v in zip(pats, values, strict=True):
            if not self._unify(p, v, env):
                return False
        return True

    def _unify(self, pat: ir.Term, value: ir.Value, env: Env) -> bool:
        if isinstance(pat, ir.TVar):
            bound = env.get(pat.name, _UNBOUND)
            if bound is not _UNBOUND:
                return bound == value
            if not self.dom.in_sort(value, pat.sort):
                return False
            env[pat.name] = value
            return True
        if isinstance(pat, ir.TConst):
            return pat.value == value
        if isinstance(pat, ir.TCtor):
            if not (isinstance(value, tuple) and value[0] == pat.name):
                return False
            return self._unify_all(pat.args, value[1:], env)
        # Arithmetic or function terms: solvable only once their variables are bound.
        missing = ir.term_vars(pat) - env.keys()
        if missing:
            return self._unify_arith(pat, value, env, missing)
        try:
            return self.compile_term(pat)(env) == value
        except Out:
            return False

    def _unify_arith(self, pat: ir.Term, value: ir.Value, env: Env, missing) -> bool:
        """Solve `v + e = value` / `v - e = value` / `e + v = value` for one variable v."""
        if not isinstance(value, int) or len(missing) != 1 or not isinstance(pat, ir.TArith):
            raise DecSemanticError(
                "cannot match this argument of a definition: make it a variable or constant",
                pat.span,
            )
        left, right = pat.left, pat.right
        if pat.op == "+" and isinstance(left, ir.TVar) and left.name in missing:
            return self._unify(left, value - self.compile_term(right)(env), env)
        if pat.op == "+" and isinstance(right, ir.TVar) and right.name in missing:
            return self._unify(right, value - self.compile_term(left)(env), env)
        if pat.op == "-" and isinstance(left, ir.TVar) and left.name in missing:
            return self._unify(left, value + self.compile_term(right)(env), env)
        raise DecSemanticError(
            "cannot match this argument of a definition: make it a variable or constant",
            pat.span,
        )

    # ------------------------------------------------------------ causes

    def causes(self, pred: str, fluent: ir.Value, time: int) -> GF:
        """{e} Happens(e,time) & pred(e,fluent,time): the events that initiate (...) fluent."""

        def compute() -> GF:
            parts = []
            for d in self._fluent_candidates(pred, fluent):
                env: Env = {}
                if self._unify(d.head[1], fluent, env) and self._unify(d.head[2], time, env):
                    parts.append(self._cause_body(d, env))
            return mk_or(parts)

        return self._tracked(self._cause_cache, (pred, fluent, time), compute)

    def _fluent_candidates(self, pred: str, fluent: ir.Value) -> list[Definition]:
        index = self._fluent_index.get(pred)
        if index is None:
            index = {}
            for group in self.definitions.get(pred, {}).values():
                for d in group:
                    index.setdefault(_head_key(d.head[1]), []).append(d)
            self._fluent_index[pred] = index
        out = index.get(None, [])
        keyed = index.get(_value_key(fluent))
        if keyed:
            out = out + keyed if out else keyed
        return out

    @property
    def _fluent_index(self) -> dict[str, dict[str | None, list[Definition]]]:
        if not hasattr(self, "_fluent_index_store"):
            self._fluent_index_store: dict = {}
        return self._fluent_index_store

    def _cause_body(self, d: Definition, env: Env) -> GF:
        key = ("cause", d.index, frozenset(env))
        fn = self._def_fns.get(key)
        if fn is None:
            happens = ir.FAtom("Happens", (d.head[0], d.head[2]))
            body: ir.Formula = ir.FAnd((happens, d.body))
            rest = tuple((n, s) for n, s in d.variables if n not in env)
            if rest:
                body = ir.FQuant("exists", rest, body)
            fn = self.compile(body, True)
            self._def_fns[key] = fn
        try:
            return fn(env)
        except Out:
            return False

    def clipped(self, pred: str, t1: int, fluent: ir.Value, t2: int) -> GF:
        """Clipped(t1,f,t2): an event terminates f at t, t1 <= t < t2 (Declipped: initiates)."""
        kind = "Terminates" if pred == "Clipped" else "Initiates"
        return mk_or(self.causes(kind, fluent, t) for t in range(max(t1, self.tmin), t2))

    # ------------------------------------------------------------ terms

    def compile_term(self, t: ir.Term) -> TermFn:
        if isinstance(t, ir.TVar):
            name = t.name
            return lambda env: env[name]
        if isinstance(t, ir.TConst):
            value = t.value
            return lambda env: value
        if isinstance(t, ir.TCtor):
            return self._compile_app(t)
        if isinstance(t, ir.TFunc):
            return self._compile_func(t)
        if isinstance(t, ir.TArith):
            return compile_arith(t.op, self.compile_term(t.left), self.compile_term(t.right))
        if isinstance(t, ir.TEnd):
            return lambda env: self.tmax
        inner = self.compile_term(t.operand)
        return lambda env: -inner(env)

    def _checked_args(self, args: tuple[ir.Term, ...], sorts: tuple[str, ...]) -> list[TermFn]:
        """Argument closures that raise Out when a value falls outside the position's sort."""
        dom = self.dom
        fns = []
        for a, sort in zip(args, sorts, strict=True):
            fn = self.compile_term(a)
            if sort == "time" and not isinstance(a, ir.TVar):
                fns.append(self._checked_time(fn))
            elif self._needs_check(a, sort):
                fns.append(checked(fn, sort, dom))
            else:
                fns.append(fn)
        return fns

    def _checked_time(self, fn: TermFn) -> TermFn:
        """A time argument: inside the current horizon, else the instance drops out."""

        def check(env: Env) -> ir.Value:
            v = fn(env)
            if v > self.tmax:
                self.truncated = True
                raise out()
            if v < self.tmin:
                raise out()
            return v

        return check

    def set_horizon(self, tmax: int) -> None:
        """Move the last timepoint (the domain's `time` range follows)."""
        self.tmax = tmax
        self._check_budget()
        self.dom.set_range("time", self.tmin, tmax)

    def _needs_check(self, a: ir.Term, sort: str) -> bool:
        if isinstance(a, (ir.TArith, ir.TNeg, ir.TFunc, ir.TEnd)):
            return True
        if isinstance(a, ir.TConst):
            return not self.dom.in_sort(a.value, sort)
        return not self.dom.is_subsort(a.sort, sort)

    def _compile_app(self, t: ir.TCtor) -> TermFn:
        sym = self.dom.symbols[t.name]
        name = t.name
        fns = self._checked_args(t.args, sym.arg_sorts)
        if not fns:
            value = (name,)
            return lambda env: value
        if len(fns) == 1:
            f0 = fns[0]
            return lambda env: (name, f0(env))
        if len(fns) == 2:
            f0, f1 = fns
            return lambda env: (name, f0(env), f1(env))
        return lambda env: (name, *[f(env) for f in fns])

    def _compile_func(self, t: ir.TFunc) -> TermFn:
        sym = self.dom.symbols[t.name]
        fns = self._checked_args(t.args, sym.arg_sorts)
        table = self.dom.function_tables.get(t.name, {})
        name, span = t.name, t.span

        def value(env: Env) -> ir.Value:
            args = tuple(f(env) for f in fns)
            try:
                return table[args]
            except KeyError:
                shown = ", ".join(ir.format_value(a) for a in args)
                raise DecSemanticError(
                    f"function {name} has no value for ({shown}); "
                    f"give one with {name}({shown})=...",
                    span,
                ) from None

        return value

    # ------------------------------------------------------------ formulas

    def compile(self, f: ir.Formula, pol: bool) -> FormFn:
        """A closure computing the ground formula f (or its negation when pol is False)."""
        if isinstance(f, ir.FAtom):
            return self._compile_atom(f, pol)
        if isinstance(f, ir.FCmp):
            return self._compile_cmp(f, pol)
        if isinstance(f, ir.FNot):
            return self.compile(f.operand, not pol)
        if isinstance(f, ir.FBool):
            value = f.value == pol
            return lambda env: value
        if isinstance(f, ir.FQuant):
            return self._compile_quant(f, pol)
        conj = conjuncts(f, pol)
        if len(conj) > 1:
            return compile_junction(
                [self.compile(g, p) for g, p in _cheap_first(conj, self)], conjunctive=True
            )
        disj = disjuncts(f, pol)
        if len(disj) > 1:
            return compile_junction(
                [self.compile(g, p) for g, p in _cheap_first(disj, self)], conjunctive=False
            )
        g, p = (conj or disj)[0]
        return self.compile(g, p)

    def _compile_cmp(self, f: ir.FCmp, pol: bool) -> FormFn:
        left = self.compile_term(f.left)
        right = self.compile_term(f.right)
        op = f.op
        test = COMPARE[op]
        if pol:
            return lambda env: test(left(env), right(env))
        return lambda env: not test(left(env), right(env))

    def _compile_atom(self, f: ir.FAtom, pol: bool) -> FormFn:
        pred = f.pred
        sym = self.dom.symbols[pred]
        fns = self._checked_args(f.args, sym.arg_sorts)
        if pred in self._computed:
            return self._compile_computed(pred, fns, pol)
        if pred in CLIP_PREDICATES:
            f0, f1, f2 = fns

            def clip(env: Env) -> GF:
                return self.clipped(pred, f0(env), f1(env), f2(env))

            return clip if pol else (lambda env: neg(clip(env)))
        pool = self.pool
        ids = pool.ids
        fixed = self.fixed
        is_happens = pred == "Happens"
        tpos = [i for i, srt in enumerate(sym.arg_sorts) if srt == "time"]
        tpos0 = tpos[0] if len(tpos) == 1 else None

        def atom(env: Env) -> GF:
            args = tuple(fn(env) for fn in fns)
            if is_happens:
                t = args[1] + 1
                if t > self.tmax:
                    self.truncated = True
                    raise out()
                if t > self.max_time:
                    self.max_time = t
            elif tpos0 is not None:
                t = args[tpos0]
                if t > self.max_time:
                    self.max_time = t
            elif tpos:
                t = max(args[i] for i in tpos)
                if t > self.max_time:
                    self.max_time = t
            key = (pred, args)
            # A fixed value first: an atom fixed after its variable was made (its
            # completion found false late) is still the constant, not a free variable.
            known = fixed.get(key)
            if known is not None:
                return known == pol
            v = ids.get(key)
            if v is None:
                v = pool.var(key)
            return v if pol else -v

        return atom

    def _compile_computed(self, pred: str, fns: list[TermFn], pol: bool) -> FormFn:
        def value(env: Env) -> GF:
            args = tuple(fn(env) for fn in fns)
            g = self.defined_value(pred, args)
            return g if pol else neg(g)

        return value

    def _compile_quant(self, f: ir.FQuant, pol: bool) -> FormFn:
        return self._quant_loop(f, pol).run

    def _quant_loop(self, f: ir.FQuant, pol: bool, first: str | None = None) -> QuantLoop:
        universal, variables, pieces = quant_pieces(f, pol)
        qnames = {n for n, _ in variables}
        parts = [
            Part(self.compile(g, p), ir.free_vars(g) & qnames, _cost_class(g, self), g, p)
            for g, p in pieces
        ]
        level0, steps = Planner(self).plan(variables, parts, universal, first)
        return QuantLoop(self, level0, steps, universal)

    # ------------------------------------------------------------ candidates

    def candidates_of(self, pred: str) -> tuple[object, list[tuple]]:
        """(version, argument tuples of pred's atoms that may be true)."""
        if pred in self._computed:
            # Head instances range over the time sort, so they follow the horizon.
            key = (pred, self.tmax)
            cached = self._head_cache.get(key)
            if cached is None:
                cached = self._head_instances(pred)
                self._head_cache[key] = cached
            return key, cached
        lst = self.completed_candidates[pred]
        return len(lst), lst

    def layer_shift(self, pred: str) -> tuple[tuple[int, ...], int] | None:
        """For a completed predicate: its time positions and how much an atom's layer
        exceeds its time (1 for Happens); None for other predicates."""
        if pred in self._computed or pred not in self.completed_candidates:
            return None
        sym = self.dom.symbols[pred]
        tpos = tuple(i for i, s in enumerate(sym.arg_sorts) if s == "time")
        return tpos, (1 if pred == "Happens" else 0)

    def candidate_count(self, pred: str) -> int | None:
        """How many atoms of pred may be true, or None when any may be."""
        if pred in self._computed:
            return len(self.candidates_of(pred)[1])
        if pred in self.completed_candidates:
            return len(self.completed_candidates[pred])
        return None

    def _head_instances(self, pred: str) -> list[tuple]:
        out: dict[tuple, None] = {}
        for group in self.definitions.get(pred, {}).values():
            for d in group:
                head_vars: frozenset[str] = frozenset()
                for t in d.head:
                    head_vars |= ir.term_vars(t)
                sorts = [(n, s) for n, s in d.variables if n in head_vars]
                fns = [self.compile_term(t) for t in d.head]
                domains = [self.dom.domain(s) for _, s in sorts]
                names = [n for n, _ in sorts]
                for combo in itertools.product(*domains):
                    env = dict(zip(names, combo, strict=True))
                    try:
                        out[tuple(fn(env) for fn in fns)] = None
                    except Out:
                        continue
        return list(out)

    def ground_sentence(self, f: ir.Formula, sink: Callable[[GF], None]) -> None:
        """Hand each top-level instance of a closed formula to sink (dropped ones vanish)."""
        try:
            if isinstance(f, ir.FQuant) and f.kind == "forall":
                self._quant_loop(f, True).run({}, sink=sink)
            else:
                sink(self.compile(f, True)({}))
        except Out:
            pass


_UNBOUND = object()


def _cost_class(f: ir.Formula, g: Grounder) -> int:
    """0: decided while grounding (comparisons, computed atoms); 1: SAT atoms; 2: compound."""
    if isinstance(f, ir.FCmp):
        return 0
    if isinstance(f, ir.FAtom):
        if f.pred in g._computed or f.pred in CLIP_PREDICATES:
            return 0
        return 1
    if isinstance(f, ir.FNot):
        return _cost_class(f.operand, g)
    return 2


def _cheap_first(parts, g: Grounder):
    return sorted(parts, key=lambda gp: _cost_class(gp[0], g))
