"""Ground formulas in negation normal form, and their conversion to CNF.

A ground formula is `True`, `False`, a literal (non-zero int, DIMACS style) or
an interned `Node` ("and"/"or" over ground formulas). Interning gives
structure sharing: the same subformula built twice is the same object, so its
Tseitin variable is made once. CNF conversion uses polarity-aware renaming
(Plaisted-Greenbaum): a subformula gets a fresh variable only where
distributing would grow the clause set, and only the implication directions
its occurrences need.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Union

GF = Union[bool, int, "Node"]


class Node:
    """An interned conjunction or disjunction of ground formulas."""

    __slots__ = ("op", "kids", "serial", "_neg", "__weakref__")

    def __init__(self, op: str, kids: tuple, serial: int) -> None:
        self.op = op
        self.kids = kids
        self.serial = serial
        self._neg: GF | None = None

    def __repr__(self) -> str:
        return f"{self.op}{list(self.kids)!r}"


_table: dict[tuple, Node] = {}
_serial = [0]


def _key(g: GF) -> tuple[int, int]:
    if isinstance(g, Node):
        return (1, g.serial)
    return (0, g)


def _intern(op: str, kids: list) -> Node:
    kids.sort(key=_key)
    key = (op, tuple(kids))
    node = _table.get(key)
    if node is None:
        _serial[0] += 1
        node = Node(op, key[1], _serial[0])
        _table[key] = node
    return node


def clear_interned() -> None:
    """Forget interned nodes (between unrelated problems, to free memory)."""
    _table.clear()


def mk_and(items: Iterable[GF]) -> GF:
    """Conjunction, simplified: flattened, constants folded, duplicates removed."""
    out: list = []
    lits: set[int] = set()
    nodes: set[int] = set()
    for g in items:
        if g is True:
            continue
        if g is False:
            return False
        if isinstance(g, Node) and g.op == "and":
            sub = g.kids
        else:
            sub = (g,)
        for k in sub:
            if isinstance(k, Node):
                if k.serial not in nodes:
                    nodes.add(k.serial)
                    out.append(k)
            else:
                if -k in lits:
                    return False
                if k not in lits:
                    lits.add(k)
                    out.append(k)
    if not out:
        return True
    if len(out) == 1:
        return out[0]
    return _intern("and", out)


def mk_or(items: Iterable[GF]) -> GF:
    """Disjunction, simplified like `mk_and`."""
    out: list = []
    lits: set[int] = set()
    nodes: set[int] = set()
    for g in items:
        if g is False:
            continue
        if g is True:
            return True
        if isinstance(g, Node) and g.op == "or":
            sub = g.kids
        else:
            sub = (g,)
        for k in sub:
            if isinstance(k, Node):
                if k.serial not in nodes:
                    nodes.add(k.serial)
                    out.append(k)
            else:
                if -k in lits:
                    return True
                if k not in lits:
                    lits.add(k)
                    out.append(k)
    if not out:
        return False
    if len(out) == 1:
        return out[0]
    return _intern("or", out)


def neg(g: GF) -> GF:
    """Negation pushed to the literals (De Morgan), cached per node."""
    if g is True:
        return False
    if g is False:
        return True
    if isinstance(g, int):
        return -g
    if g._neg is None:
        kids = [neg(k) for k in g.kids]
        g._neg = mk_or(kids) if g.op == "and" else mk_and(kids)
    return g._neg


class CnfBuilder:
    """Collects clauses; new variables come from `new_var` (shared with the atom pool)."""

    DISTRIBUTE_LIMIT = 8

    def __init__(self, new_var) -> None:
        self.new_var = new_var
        self.clauses: list[list[int]] = []
        self.origins: list[int] = []
        self.groups: list[object] = []
        self.origin = -1
        # Incremental use: literals appended to every asserted clause (the negated
        # activation literal of a layer or scope), and the group clauses belong to.
        # Renaming definitions are never guarded: they only constrain fresh variables
        # and may be shared by clauses of any group.
        self.guard: list[int] = []
        self.group: object = None
        self._pos: dict[int, int] = {}
        self._neg: dict[int, int] = {}

    def emit(self, clause: list[int]) -> None:
        """An asserted clause (guarded when a guard is set)."""
        if self.guard:
            clause = clause + self.guard
        self.clauses.append(clause)
        self.origins.append(self.origin)
        self.groups.append(self.group)

    def _define(self, clause: list[int]) -> None:
        """A renaming definition: never guarded, belongs to no group."""
        self.clauses.append(clause)
        self.origins.append(self.origin)
        self.groups.append(None)

    def add(self, g: GF) -> None:
        """Assert a ground formula."""
        if g is True:
            return
        if g is False:
            self.emit([])
            return
        if isinstance(g, int):
            self.emit([g])
            return
        if g.op == "and":
            for k in g.kids:
                self.add(k)
            return
        self._add_or(g.kids)

    def _add_or(self, kids: tuple) -> None:
        lits: list[int] = []
        conj: list[Node] = []
        for k in kids:
            if isinstance(k, int):
                lits.append(k)
            elif k.op == "or":  # pragma: no cover - mk_or flattens
                lits.append(self.lit_pos(k))
            else:
                conj.append(k)
        if not conj:
            self.emit(lits)
            return
        size = 1
        for c in conj:
            size *= len(c.kids)
        if size <= self.DISTRIBUTE_LIMIT and all(
            all(isinstance(x, int) for x in c.kids) for c in conj
        ):
            self._distribute(lits, conj, 0)
            return
        for c in conj:
            lits.append(self.lit_pos(c))
        self.emit(lits)

    def _distribute(self, prefix: list[int], conj: list[Node], i: int) -> None:
        if i == len(conj):
            self.emit(list(prefix))
            return
        for x in conj[i].kids:
            prefix.append(x)
            self._distribute(prefix, conj, i + 1)
            prefix.pop()

    def lit_pos(self, g: GF) -> int:
        """A literal x with x -> g."""
        if isinstance(g, int):
            return g
        if isinstance(g, bool):
            return self._const_lit(g)
        x = self._pos.get(g.serial)
        if x is not None:
            return x
        x = self._neg.get(g.serial) or self.new_var()
        self._pos[g.serial] = x
        if g.op == "and":
            for k in g.kids:
                self._define([-x, self.lit_pos(k)])
        else:
            self._define([-x] + [self.lit_pos(k) for k in g.kids])
        return x

    def lit_neg(self, g: GF) -> int:
        """A literal x with g -> x."""
        if isinstance(g, int):
            return g
        if isinstance(g, bool):
            return self._const_lit(g)
        x = self._neg.get(g.serial)
        if x is not None:
            return x
        x = self._pos.get(g.serial) or self.new_var()
        self._neg[g.serial] = x
        if g.op == "and":
            self._define([x] + [-self.lit_neg(k) for k in g.kids])
        else:
            for k in g.kids:
                self._define([x, -self.lit_neg(k)])
        return x

    def lit_equiv(self, g: GF) -> int:
        """A literal equivalent to g (both directions defined)."""
        x = self.lit_pos(g)
        if isinstance(g, Node):
            y = self.lit_neg(g)
            assert x == y
        return x

    def _const_lit(self, value: bool) -> int:
        x = self.new_var()
        self._define([x] if value else [-x])
        return x
