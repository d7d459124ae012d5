"""Plan and run the instantiation of one quantifier: which variable to bind next, and how.

A quantifier's body is split into parts (the disjuncts of a universal, the
conjuncts of an existential). A part that evaluates to its *deciding* value
(true in a disjunction, false in a conjunction) settles the instance, so the
plan binds first the variables that let such parts be evaluated, in three ways:

- solve: an equation `v = e` (or `v = w + e`, ...) whose other side is bound
  fixes v; no enumeration at all;
- generate: an atom whose falsity decides the instance (an effect predicate,
  or a completed predicate such as `Happens`) can only matter for the few
  argument tuples that may be true; the plan enumerates those tuples instead
  of the product of the argument sorts (a join on the definitions);
- enumerate: any other variable runs over its sort, smallest sorts first.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from seecer.dec import ir
from seecer.dec.cnf import GF, mk_and, mk_or
from seecer.dec.domain import Domain
from seecer.dec.errors import DecSemanticError

Env = dict


class Out(Exception):
    """Raised when an instance mentions an atom outside its sorts: the instance is dropped."""


@dataclass
class Part:
    fn: Callable[[Env], GF]
    vars: frozenset[str]
    cls: int
    formula: ir.Formula
    pol: bool


@dataclass
class Step:
    kind: str  # "enum", "solve", "gen"
    names: tuple[str, ...]
    sort: str | None = None
    value: Callable[[Env], object] | None = None
    # generator: the atom's predicate, its argument patterns, which positions filter
    pred: str | None = None
    patterns: tuple[ir.Term, ...] = ()
    filters: tuple[tuple[int, Callable[[Env], object]], ...] = ()
    binders: tuple[int, ...] = ()
    parts: list[Part] = field(default_factory=list)
    index: dict | None = None
    version: object = None
    # For completed predicates: (index into filters, shift) of time filters, so that
    # an atom past the horizon marks the instance truncated instead of false.
    time_filters: tuple[tuple[int, int], ...] = ()


class Planner:
    """Builds the steps of a quantifier loop; the grounder supplies candidates and matching."""

    def __init__(self, grounder) -> None:
        self.g = grounder
        self.dom: Domain = grounder.dom

    def plan(
        self,
        variables: list[tuple[str, str]],
        parts: list[Part],
        universal: bool,
        first: str | None = None,
    ) -> tuple[list[Part], list[Step]]:
        """The steps; `first` names a variable to bind before any other."""
        sorts = dict(variables)
        unbound = set(sorts)
        steps: list[Step] = []
        pending = list(parts)

        def size(name: str) -> int:
            try:
                return len(self.dom.domain(sorts[name]))
            except DecSemanticError:
                return 1 << 30

        level0 = [p for p in pending if not p.vars]
        pending = [p for p in pending if p.vars]
        while unbound:
            step = None
            if first is not None and first in unbound:
                step = Step("enum", (first,), sorts[first])
            if step is None:
                step = self._solve_step(pending, unbound, sorts, universal)
            if step is None:
                step = self._generator_step(pending, unbound, universal)
            if step is None:
                name = self._pick_enum(pending, unbound, size)
                step = Step("enum", (name,), sorts[name])
            unbound -= set(step.names)
            ready = [p for p in pending if not (p.vars & unbound)]
            pending = [p for p in pending if p.vars & unbound]
            step.parts = sorted(ready, key=lambda p: p.cls)
            steps.append(step)
        return level0, steps

    def _pick_enum(self, pending: list[Part], unbound: set[str], size) -> str:
        best = sorted(pending, key=lambda p: (p.cls, len(p.vars & unbound)))
        for p in best:
            if p.cls > 0:
                break
            candidates = sorted(p.vars & unbound, key=size)
            if candidates:
                return candidates[0]
        return sorted(unbound, key=size)[0]

    # ------------------------------------------------------------ solving equations

    def _solve_step(self, pending, unbound, sorts, universal) -> Step | None:
        for p in pending:
            f = p.formula
            if not isinstance(f, ir.FCmp) or f.op not in ("=", "!="):
                continue
            # The part prunes unless its two sides are equal.
            equal_needed = (f.op == "=") == (p.pol != universal)
            if not equal_needed:
                continue
            missing = p.vars & unbound
            if len(missing) != 1:
                continue
            (name,) = missing
            for lhs, rhs in ((f.left, f.right), (f.right, f.left)):
                if ir.term_vars(rhs) & unbound:
                    continue
                fn = self._solver(lhs, name, self.g.compile_term(rhs))
                if fn is not None:
                    return Step("solve", (name,), sorts[name], value=fn)
        return None

    def _solver(self, term: ir.Term, name: str, other) -> Callable[[Env], object] | None:
        """A function giving the value of variable `name` that makes term equal to other."""
        if isinstance(term, ir.TVar) and term.name == name:
            return other
        if not isinstance(term, ir.TArith) or term.op not in ("+", "-"):
            return None
        left_has = name in ir.term_vars(term.left)
        right_has = name in ir.term_vars(term.right)
        if left_has == right_has:
            return None
        if left_has:
            rest = self.g.compile_term(term.right)
            if term.op == "+":
                inner = lambda env: other(env) - rest(env)  # noqa: E731
            else:
                inner = lambda env: other(env) + rest(env)  # noqa: E731
            return self._solver(term.left, name, inner)
        rest = self.g.compile_term(term.left)
        if term.op == "+":
            inner = lambda env: other(env) - rest(env)  # noqa: E731
        else:
            inner = lambda env: rest(env) - other(env)  # noqa: E731
        return self._solver(term.right, name, inner)

    # ------------------------------------------------------------ generators

    def _generator_step(self, pending, unbound, universal) -> Step | None:
        best: tuple[int, Step] | None = None
        for p in pending:
            f = p.formula
            if not isinstance(f, ir.FAtom):
                continue
            # The atom's falsity must decide the instance.
            if p.pol == universal:
                continue
            if not (p.vars & unbound):
                continue
            count = self.g.candidate_count(f.pred)
            if count is None:
                continue
            filters = []
            binders = []
            for i, a in enumerate(f.args):
                if ir.term_vars(a) & unbound:
                    if not _is_pattern(a):
                        break
                    binders.append(i)
                else:
                    filters.append((i, self.g.compile_term(a)))
            else:
                names = tuple(sorted(p.vars & unbound))
                time_filters: list[tuple[int, int]] = []
                shift = self.g.layer_shift(f.pred)
                if shift is not None:
                    tpos, extra = shift
                    for k, (i, _) in enumerate(filters):
                        if i in tpos:
                            time_filters.append((k, extra))
                step = Step(
                    "gen",
                    names,
                    pred=f.pred,
                    patterns=f.args,
                    filters=tuple(filters),
                    binders=tuple(binders),
                    time_filters=tuple(time_filters),
                )
                if best is None or count < best[0]:
                    best = (count, step)
        return best[1] if best else None


def _is_pattern(t: ir.Term) -> bool:
    if isinstance(t, (ir.TVar, ir.TConst)):
        return True
    if isinstance(t, ir.TCtor):
        return all(_is_pattern(a) for a in t.args)
    return False


class QuantLoop:
    """Runs a plan: enumerates instances, pruning as soon as a part decides one."""

    def __init__(self, grounder, level0: list[Part], steps: list[Step], universal: bool) -> None:
        self.g = grounder
        self.dom = grounder.dom
        self.level0 = [p.fn for p in level0]
        self.steps = steps
        self.step_fns = [[p.fn for p in s.parts] for s in steps]
        self.universal = universal
        self.sink: Callable[..., None] | None = None
        self.window: dict[str, range] | None = None
        self.layered = False
        self.on_truncated: Callable[[Env], None] | None = None
        # Per depth: (layer, truncated) of the instance so far (see Grounder.max_time).
        self._marks: list[tuple[int, bool]] = [(-1, False)] * (len(steps) + 1)

    def run(
        self,
        env: Env,
        sink: Callable[..., None] | None = None,
        layered: bool = False,
        window: dict[str, range] | None = None,
        on_truncated: Callable[[Env], None] | None = None,
    ) -> GF:
        """The conjunction (disjunction) of all instances.

        With a sink, each universal instance is handed to it instead and the result
        is True; with `layered`, the sink also gets the instance's layer and whether
        it was truncated at the horizon (see Grounder.max_time); `window` restricts
        the values of some variables; `on_truncated(env)` is told of every instance
        that was pruned, dropped or built while a part of it lay past the horizon.
        """
        neutral = self.universal
        env = dict(env)
        g = self.g
        if layered:
            g.max_time, g.truncated = -1, False
        try:
            acc = self._eval(self.level0, env, [])
        except Out:
            return neutral
        if acc is None:
            return neutral
        results: list[GF] = []
        self.sink = sink
        self.layered = layered
        self.window = window
        self.on_truncated = on_truncated
        self._marks[0] = (g.max_time, g.truncated)
        try:
            if self._search(0, env, acc, results) is (not neutral):
                return not neutral
        finally:
            self.sink = None
            self.window = None
            self.layered = False
            self.on_truncated = None
        if sink is not None:
            return True
        return mk_and(results) if self.universal else mk_or(results)

    def _eval(self, fns, env: Env, acc: list[GF]) -> list[GF] | None:
        """Evaluate parts; None means a part decided the instance (it is neutral)."""
        if not fns:
            return acc
        out = list(acc)
        if self.universal:
            for fn in fns:
                v = fn(env)
                if v is True:
                    return None
                if v is not False:
                    out.append(v)
        else:
            for fn in fns:
                v = fn(env)
                if v is False:
                    return None
                if v is not True:
                    out.append(v)
        return out

    def _leaf(self, acc: list[GF], results: list[GF], env: Env) -> GF | None:
        if self.universal:
            inst = mk_or(acc)
            if self.sink is not None:
                if inst is not True:
                    if self.layered:
                        layer, truncated = self._marks[len(self.steps)]
                        binding = tuple(env[n] for s in self.steps for n in s.names)
                        self.sink(inst, layer, truncated, binding)
                    else:
                        self.sink(inst)
                return None
            if inst is False:
                return False
            if inst is not True:
                results.append(inst)
            return None
        inst = mk_and(acc)
        if inst is True:
            return True
        if inst is not False:
            results.append(inst)
        return None

    def _search(self, depth: int, env: Env, acc: list[GF], results: list[GF]) -> GF | None:
        if depth == len(self.steps):
            return self._leaf(acc, results, env)
        step = self.steps[depth]
        fns = self.step_fns[depth]
        g = self.g
        layered = self.layered
        marks = self._marks
        for _ in self._bindings(depth, step, env):
            if layered:
                g.max_time, g.truncated = marks[depth]
            try:
                nxt = self._eval(fns, env, acc)
            except Out:
                if layered and g.truncated and self.on_truncated is not None:
                    self.on_truncated(env)
                continue
            if nxt is None:
                if layered and g.truncated and self.on_truncated is not None:
                    self.on_truncated(env)
                continue
            if layered:
                marks[depth + 1] = (g.max_time, g.truncated)
            r = self._search(depth + 1, env, nxt, results)
            if r is not None:
                return r
        return None

    def _bindings(self, depth: int, step: Step, env: Env):
        """Set the step's variables in env for each binding (a generator of nothing)."""
        if step.kind == "enum":
            name = step.names[0]
            values = self.window.get(name) if self.window else None
            if values is None:
                values = self.dom.domain(step.sort)
            for v in values:
                env[name] = v
                yield None
            return
        if step.kind == "solve":
            name = step.names[0]
            try:
                v = step.value(env)
            except Out:
                return
            if self.dom.in_sort(v, step.sort):
                env[name] = v
                yield None
            return
        index = self._index(step)
        key = tuple(fn(env) for _, fn in step.filters)
        if step.time_filters:
            g = self.g
            for k, extra in step.time_filters:
                t = key[k]
                if isinstance(t, int) and t + extra > g.tmax:
                    # Not completed yet: the atom lies past the horizon.
                    g.truncated = True
                    if self.layered and self.on_truncated is not None:
                        self.on_truncated(env)
                    return
        names = step.names
        unify = self.g._unify
        patterns = [step.patterns[i] for i in step.binders]
        for values in index.get(key, ()):
            for n in names:
                env.pop(n, None)
            ok = True
            for pat, v in zip(patterns, values, strict=True):
                if not unify(pat, v, env):
                    ok = False
                    break
            if ok:
                yield None

    def _index(self, step: Step) -> dict:
        version, candidates = self.g.candidates_of(step.pred)
        if step.index is not None and step.version == version:
            return step.index
        fpos = tuple(i for i, _ in step.filters)
        shared_key = (step.pred, fpos, step.binders)
        shared = self.g.gen_indices.get(shared_key)
        if shared is not None and shared[0] == version:
            index = shared[1]
        else:
            index = {}
            for args in candidates:
                key = tuple(args[i] for i in fpos)
                index.setdefault(key, []).append(tuple(args[i] for i in step.binders))
            self.g.gen_indices[shared_key] = (version, index)
        step.index = index
        step.version = version
        return index
