"""Symbolic plan values: Booleans and choices whose truth the DEC environment decides.

A symbolic value never holds solver variables directly: it is built from ground
atom keys, which the environment's side turns into its own formulas
(`seecer.verify.store.build`). So it stays meaningful when a session is
re-ground (time-as-data domains) and equal values have equal identities (used
to replay paths).

Conditions are hash-consed `Expr` nodes: equal conditions are the same object,
their hash is computed once, and equality is identity. A path re-executes the
plan and looks its conditions up in several tables; with plain nested tuples
each lookup re-hashed the whole condition tree.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

Key = tuple  # (pred, args) of a ground atom


class Expr:
    """A condition: ("atom", key) / ("not", x) / ("or", (x, ...)) / ("and", (x, ...)) /
    ("const", bool). Build with `atom`, `negation`, `conj`, `disj`, `TRUE`, `FALSE`."""

    __slots__ = ("kind", "arg", "_hash")

    def __init__(self, kind: str, arg: Any, hash_: int) -> None:
        self.kind = kind
        self.arg = arg
        self._hash = hash_

    def __hash__(self) -> int:
        return self._hash

    def __getitem__(self, i: int) -> Any:
        return self.kind if i == 0 else self.arg

    def __repr__(self) -> str:
        return f"{self.kind}{self.arg!r}"

    def __reduce__(self):
        return (_make, (self.kind, self.arg))


_TABLE: dict[tuple, Expr] = {}


def _make(kind: str, arg: Any) -> Expr:
    key = (kind, arg)
    e = _TABLE.get(key)
    if e is None:
        e = Expr(kind, arg, hash(key))
        _TABLE[key] = e
    return e


TRUE = _make("const", True)
FALSE = _make("const", False)


def atom(key: Key) -> Expr:
    return _make("atom", key)


def negation(x: Expr) -> Expr:
    if x is TRUE:
        return FALSE
    if x is FALSE:
        return TRUE
    if x.kind == "not":
        return x.arg
    return _make("not", x)


def _junction(kind: str, parts: Iterable[Expr], unit: Expr, zero: Expr) -> Expr:
    """An "and"/"or" simplified on constants: `unit` parts drop out, a `zero` part
    decides it."""
    kept = []
    for p in parts:
        if p is zero:
            return zero
        if p is not unit:
            kept.append(p)
    if not kept:
        return unit
    return kept[0] if len(kept) == 1 else _make(kind, tuple(kept))


def conj(parts: Iterable[Expr]) -> Expr:
    """The conjunction, simplified on constants."""
    return _junction("and", parts, TRUE, FALSE)


def disj(parts: Iterable[Expr]) -> Expr:
    """The disjunction, simplified on constants."""
    return _junction("or", parts, FALSE, TRUE)


@dataclass(frozen=True)
class SymBool:
    """A Boolean whose value is a condition over ground atoms."""

    expr: Expr
    origin: str = ""

    @staticmethod
    def atom(key: Key, origin: str = "") -> SymBool:
        return SymBool(atom(key), origin)

    def negate(self) -> SymBool:
        return SymBool(negation(self.expr), self.origin)

    def __repr__(self) -> str:
        return f"SymBool({self.origin or self.expr!r})"


@dataclass(frozen=True)
class SymChoice:
    """A value of a DEC sort not known yet: option v holds when its condition does.

    `options` pairs a plan value with a condition. For the values the environment
    returns, the environment should make exactly one hold in every model; a model
    in which none holds is not an execution of the plan (the action returned no
    value). For an unconstrained input each value is possible (conditions `TRUE`).
    """

    sort: str
    options: tuple[tuple[Any, Expr], ...]
    origin: str = ""
    _hash: list = field(default_factory=list, compare=False, repr=False)

    def __hash__(self) -> int:
        # Options may hold lists of other symbolic values: hash them once.
        if not self._hash:
            self._hash.append(hash((self.sort, self.options, self.origin)))
        return self._hash[0]

    def condition(self, value: Any) -> SymBool:
        exprs = [cond for v, cond in self.options if v == value]
        return SymBool(disj(exprs), self.origin)

    def __repr__(self) -> str:
        return f"SymChoice({self.origin or self.sort})"


class Failed:
    """The outcome of a native on some values of a symbolic argument: an error.

    `values` are the arguments that raise it (for reports). The symbolic
    interpreter settles failures where the native is called, as the concrete
    interpreter raises there: a path that can take it ends with the error, the
    others go on with the remaining options (`SymbolicInterpreter.settle`)."""

    __slots__ = ("error", "values")

    def __init__(self, error: Exception, values: tuple = ()) -> None:
        self.error = error
        self.values = values

    def __hash__(self) -> int:
        return hash(("Failed", str(self.error)))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Failed) and str(other.error) == str(self.error)

    def __repr__(self) -> str:
        return f"Failed({self.error})"

    def __str__(self) -> str:
        return f"error: {getattr(self.error, 'message', self.error)}"


def is_symbolic(value: Any) -> bool:
    return isinstance(value, (SymBool, SymChoice))
