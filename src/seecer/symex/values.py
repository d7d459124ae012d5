"""Symbolic plan values: Booleans and choices whose truth the DEC environment decides.

A symbolic value never holds solver variables directly: it is built from ground
atom keys, and `build(session)` turns it into a ground formula of that
session. So it stays meaningful when a session is re-ground (time-as-data
domains) and equal values have equal identities (used to replay paths).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from seecer.dec.cnf import GF, mk_and, mk_or, neg

Key = tuple  # (pred, args) of a ground atom


@dataclass(frozen=True)
class SymBool:
    """A Boolean whose value is a formula over atoms: ("atom", key) / ("not", x) /
    ("or", (x, ...)) / ("and", (x, ...)) / ("const", bool)."""

    expr: tuple
    origin: str = ""

    @staticmethod
    def atom(key: Key, origin: str = "") -> SymBool:
        return SymBool(("atom", key), origin)

    def negate(self) -> SymBool:
        if self.expr[0] == "not":
            return SymBool(self.expr[1], self.origin)
        return SymBool(("not", self.expr), self.origin)

    def build(self, session) -> GF:
        return _build(self.expr, session)

    def __repr__(self) -> str:
        return f"SymBool({self.origin or self.expr!r})"


def _build(expr: tuple, session) -> GF:
    cache = session.__dict__.setdefault("_sym_built", {})
    g = cache.get(expr)
    if g is None:
        g = _build_new(expr, session)
        cache[expr] = g
    return g


def _build_new(expr: tuple, session) -> GF:
    kind = expr[0]
    if kind == "atom":
        pred, args = expr[1]
        return session.literal(pred, args)
    if kind == "not":
        return neg(_build(expr[1], session))
    if kind == "or":
        return mk_or(_build(x, session) for x in expr[1])
    if kind == "and":
        return mk_and(_build(x, session) for x in expr[1])
    return bool(expr[1])


@dataclass(frozen=True)
class SymChoice:
    """A value of a DEC sort not known yet: option v holds when its condition does.

    `options` pairs a DEC value with a SymBool expression; exactly one holds in
    every model the environment allows (the environment's business), or, for an
    unconstrained input, each value is possible (conditions ("const", True)).
    """

    sort: str
    options: tuple[tuple[Any, tuple], ...]
    origin: str = ""

    def condition(self, value: Any) -> SymBool:
        exprs = tuple(cond for v, cond in self.options if v == value)
        if not exprs:
            return SymBool(("const", False), self.origin)
        return SymBool(exprs[0] if len(exprs) == 1 else ("or", exprs), self.origin)

    def __repr__(self) -> str:
        return f"SymChoice({self.origin or self.sort})"


def is_symbolic(value: Any) -> bool:
    return isinstance(value, (SymBool, SymChoice))
