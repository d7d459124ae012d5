"""A bound on grounding, checked before anything is instantiated.

A huge `range` or sort makes grounding run for minutes and exhaust memory
(`range time 0 100000` with three fluents: 180 s and 2.9 GB; a 5,000-constant
sort under a 3-variable sentence: 3.3 GB, then MemoryError). `GroundingBudget`
estimates the instances grounding builds, from the sizes of the sorts alone, and
refuses a domain over the limit with a located error naming the sentence that
needs most, before the first instance is built.

The estimate of a sentence is the number of variable bindings its quantifiers
enumerate: a quantifier multiplies its body's estimate by the sizes of its
variables' sorts, and the parts of a connective add up. The DEC axioms (inertia,
effects) are instantiated per fluent and timepoint. The grounder prunes many of
these bindings, so the estimate is an upper bound on its work, not a count.

Every size is a polynomial in the number of timepoints T, so that moving the
horizon (the incremental `Session`, the plan verifier) re-evaluates the
polynomials instead of walking the sentences again.

The limit is off (None) for the Python API; the `seecer` commands set it from
`--max-instances` (default `DEFAULT_MAX_INSTANCES`) with `limited`.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from seecer.dec import ir
from seecer.dec.domain import Domain, Sentence
from seecer.dec.errors import DecSemanticError
from seecer.dec.syntax import Span

DEFAULT_MAX_INSTANCES = 2_000_000
"""The commands' default. The largest estimate in the DEC reasoner's corpus is 252,570
(HungryCat.e; the estimate is an upper bound, its grounding has 26,310 clauses), in
examples/ under 30,000; the vacuum world with `range time 0 100000` needs 7,000,072."""

_limit: int | None = None


@contextmanager
def limited(max_instances: int | None) -> Iterator[None]:
    """Bound every grounding started inside the block (None: no bound)."""
    global _limit
    old, _limit = _limit, max_instances
    try:
        yield
    finally:
        _limit = old


def current_limit() -> int | None:
    """The bound in force (None: none)."""
    return _limit


Poly = dict[int, int]
"""A polynomial in T (the number of timepoints): exponent -> coefficient."""


def _add(a: Poly, b: Poly) -> Poly:
    out = dict(a)
    for k, v in b.items():
        out[k] = out.get(k, 0) + v
    return out


def _mul(a: Poly, b: Poly) -> Poly:
    out: Poly = {}
    for ka, va in a.items():
        for kb, vb in b.items():
            out[ka + kb] = out.get(ka + kb, 0) + va * vb
    return out


def _at(p: Poly, t: int) -> int:
    return sum(c * t**k for k, c in p.items())


_ONE: Poly = {0: 1}


@dataclass
class _Cost:
    """One source of instances: a sentence (with its span) or the DEC axioms (None)."""

    what: Sentence | None
    poly: Poly


class GroundingBudget:
    """The instance estimates of one domain, checked against the limit per horizon."""

    def __init__(self, dom: Domain) -> None:
        self.dom = dom
        self._sizes: dict[str, Poly] = {}
        self._own: dict[str, int] = {}
        for sort in dom.constants.values():
            self._own[sort] = self._own.get(sort, 0) + 1
        self.costs = [_Cost(s, self._formula(s.formula)) for s in dom.sentences + dom.properties]
        if "HoldsAt" in dom.symbols and "Happens" in dom.symbols:
            self.costs.append(_Cost(None, _mul(self.sort_size("fluent"), {1: 1})))
        self.total: Poly = {}
        for cost in self.costs:
            self.total = _add(self.total, cost.poly)
        self._checked_up_to = -1

    def check(self, tmin: int, tmax: int) -> None:
        """Refuse to ground over timepoints tmin..tmax if the estimate exceeds the limit."""
        limit = _limit
        timepoints = max(1, tmax - tmin + 1)
        if limit is None or timepoints <= self._checked_up_to:
            return
        total = _at(self.total, timepoints)
        if total <= limit:
            self._checked_up_to = timepoints  # estimates only grow with the horizon
            return
        worst = max(self.costs, key=lambda c: _at(c.poly, timepoints))
        need = _at(worst.poly, timepoints)
        advice = f"raise --max-instances (now {limit:,})"
        what = "this sentence" if worst.what is not None else "the DEC axioms"
        if worst.what is None:
            fluents = _at(self.sort_size("fluent"), timepoints)
            what += f" ({fluents:,} fluents x {timepoints} timepoints)"
        if need > limit:
            message = f"grounding {what} needs ~{need:,} instances; {advice}"
        else:
            message = (
                f"grounding needs ~{total:,} instances over {timepoints} timepoints, "
                f"most of them (~{need:,}) for {what}; {advice}"
            )
        raise DecSemanticError(message, worst.what.span if worst.what else self._where())

    def _where(self) -> Span | None:
        """Where the horizon is declared (or the main file), for the DEC axioms."""
        span = self.dom.range_spans.get("time")
        if span is not None:
            return span
        return Span(self.dom.files[0], 1, 1) if self.dom.files else None

    # ------------------------------------------------------------ sizes

    def sort_size(self, sort: str) -> Poly:
        """The number of values of a sort, as a polynomial in T (no value is built)."""
        cached = self._sizes.get(sort)
        if cached is not None:
            return cached
        self._sizes[sort] = _ONE  # a reified sort reaching itself counts once
        dom = self.dom
        size: Poly
        if sort == "time":
            size = {1: 1}
        elif dom.is_integer_sort(sort):
            low, high = dom.ranges.get(sort, (0, 0))
            size = {0: max(1, high - low + 1)}
        elif dom.is_reified(sort):
            subs = set(dom.subsorts(sort))
            size = {}
            for sym in dom.symbols.values():
                if sym.kind == "ctor" and sym.sort in subs:
                    term = _ONE
                    for arg in sym.arg_sorts:
                        term = _mul(term, self.sort_size(arg))
                    size = _add(size, term)
        else:
            size = {0: sum(self._own.get(s, 0) for s in dom.subsorts(sort))}
        self._sizes[sort] = size
        return size

    def _formula(self, f: ir.Formula, pol: bool = True) -> Poly:
        """Variable bindings enumerated to ground `f` at polarity `pol` (at least 1)."""
        return _sum([poly for poly, _pins in self._terms(f, pol)])

    def _terms(self, f: ir.Formula, pol: bool) -> list[tuple[Poly, frozenset[str]]]:
        """The bindings enumerated for one binding of f's free variables, one term per
        part, each with the free variables it pins (see `_quant`)."""
        if isinstance(f, ir.FQuant):
            return self._quant(f, pol)
        if isinstance(f, ir.FNot):
            return self._terms(f.operand, not pol)
        if isinstance(f, ir.FAnd | ir.FOr):
            return [t for p in f.parts for t in self._terms(p, pol)]
        if isinstance(f, ir.FImp):
            return self._terms(f.left, not pol) + self._terms(f.right, pol)
        if isinstance(f, ir.FIff):
            return [t for g in (f.left, f.right) for q in (pol, not pol) for t in self._terms(g, q)]
        return [(_ONE, frozenset())]

    def _quant(self, f: ir.FQuant, pol: bool) -> list[tuple[Poly, frozenset[str]]]:
        """A quantifier loop as the grounder plans it (`Grounder._quant_loop`).

        Nested quantifiers of the same mode are merged; a variable that an equation
        part determines (`x = t`, `t` free of the loop's other unbound variables) is
        solved, not enumerated. Each part costs its own bindings times the sizes of
        the loop's enumerated variables, except those it pins: a part inside a loop
        whose variable-free parts include `v = t` for an outer `v` is reached for one
        value of v only (the grounder evaluates such parts first and stops).
        """
        from seecer.dec.shapes import quant_pieces

        universal, variables, pieces = quant_pieces(f, pol)
        names = {name for name, _ in variables}
        unbound = set(names)
        solved = True
        while solved:
            solved = False
            for g, p in pieces:
                name = _solved_variable(g, p, universal, unbound)
                if name is not None:
                    unbound.discard(name)
                    solved = True
        pinned: set[str] = set()
        for g, p in pieces:
            if not ir.free_vars(g) & names:
                outer = _solved_variable(g, p, universal, set(ir.free_vars(g)))
                if outer is not None:
                    pinned.add(outer)
        out: list[tuple[Poly, frozenset[str]]] = []
        for g, p in pieces:
            for cost, pins in self._terms(g, p):
                for name, sort in variables:
                    if name in unbound and name not in pins:
                        cost = _mul(cost, self.sort_size(sort))
                out.append((cost, frozenset(pinned | (pins - names))))
        return out or [(_ONE, frozenset(pinned))]


def _sum(polys: list[Poly]) -> Poly:
    out: Poly = {}
    for p in polys:
        out = _add(out, p)
    return out or _ONE


def _solved_variable(f: ir.Formula, pol: bool, universal: bool, unbound: set[str]) -> str | None:
    """The one unbound variable an equation part determines, as `Planner._solve_step`
    does (the part prunes unless its sides are equal, one side is the variable)."""
    if not isinstance(f, ir.FCmp) or f.op not in ("=", "!="):
        return None
    if (f.op == "=") != (pol != universal):
        return None
    missing = (ir.term_vars(f.left) | ir.term_vars(f.right)) & unbound
    if len(missing) != 1:
        return None
    (name,) = missing
    for side, other in ((f.left, f.right), (f.right, f.left)):
        if isinstance(side, ir.TVar) and side.name == name and not ir.term_vars(other) & unbound:
            return name
    return None
