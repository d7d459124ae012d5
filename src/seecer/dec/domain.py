"""The symbol table of a loaded domain: sorts, constants, symbols, options.

`Domain.declared` reads the flat statement list the loader produced and records
every declaration; `seecer.dec.check.build_domain` then checks each sentence against
them, so that everything after that works on typed formulas. This module does not
import the checker: the checker builds on it.
"""

from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass, field

from seecer.dec import syntax as st
from seecer.dec.errors import DecSemanticError
from seecer.dec.ir import Formula, Value

KNOWN_OPTIONS = {
    "debug",
    "encoding",
    "finalstatefile",
    "manualrelease",
    "modeldiff",
    "renaming",
    "showpred",
    "solver",
    "timediff",
    "tmpfilerm",
    "trajectory",
    "weighted",
}

DEFAULT_OPTIONS = {
    "timediff": "on",
    "modeldiff": "off",
    "showpred": "on",
    "renaming": "on",
    "trajectory": "off",
    "manualrelease": "off",
    "encoding": "2",
    "debug": "off",
}


@dataclass
class SortInfo:
    name: str
    parents: list[str]
    reified: bool
    span: st.Span


@dataclass(frozen=True)
class Symbol:
    """A constructor (fluent, event, other reified sort), predicate or function."""

    name: str
    kind: str  # "ctor", "predicate", "function"
    sort: str  # constructor: its reified sort; function: result sort; predicate: "boolean"
    arg_sorts: tuple[str, ...]
    span: st.Span


@dataclass
class Sentence:
    """A checked sentence: typed formula, its label and where it came from."""

    formula: Formula
    label: str | None
    span: st.Span
    kind: str = "axiom"
    name: str | None = None
    source: st.Formula | None = None


@dataclass
class Domain:
    """Everything declared by a program, plus its checked sentences."""

    sorts: dict[str, SortInfo] = field(default_factory=dict)
    constants: dict[str, str] = field(default_factory=dict)
    symbols: dict[str, Symbol] = field(default_factory=dict)
    ranges: dict[str, tuple[int, int]] = field(default_factory=dict)
    range_spans: dict[str, st.Span] = field(default_factory=dict)
    options: dict[str, str] = field(default_factory=lambda: dict(DEFAULT_OPTIONS))
    completions: list[st.CompletionDecl] = field(default_factory=list)
    noninertial: set[str] = field(default_factory=set)
    manualrelease: set[str] = field(default_factory=set)
    mutex: list[st.SymbolListDecl] = field(default_factory=list)
    xor: list[st.SymbolListDecl] = field(default_factory=list)
    ignore: set[str] = field(default_factory=set)
    sentences: list[Sentence] = field(default_factory=list)
    properties: list[Sentence] = field(default_factory=list)
    function_tables: dict[str, dict[tuple, Value]] = field(default_factory=dict)
    files: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    _domain_cache: dict[str, tuple] = field(default_factory=dict, repr=False)
    _set_cache: dict[str, frozenset] = field(default_factory=dict, repr=False)
    _super_cache: dict[str, frozenset[str]] = field(default_factory=dict, repr=False)

    # ------------------------------------------------------------ building

    @classmethod
    def declared(
        cls, statements: list[st.Statement], files: list[str] | None = None
    ) -> tuple[Domain, list[st.FormulaStmt]]:
        """A domain with every declaration of `statements`, and their sentences unchecked."""
        dom = cls()
        dom.files = list(files or [])
        formulas: list[st.FormulaStmt] = []
        for stmt in statements:
            if isinstance(stmt, st.FormulaStmt):
                formulas.append(stmt)
            else:
                dom._declare(stmt)
        dom._check_sort_graph()
        return dom, formulas

    def _declare(self, stmt: st.Statement) -> None:
        if isinstance(stmt, st.SortDecl):
            if stmt.parent is not None and stmt.parent not in self.sorts:
                raise DecSemanticError(
                    f"undeclared sort '{stmt.parent}'", stmt.parent_span or stmt.span
                )
            for name in stmt.names:
                self._declare_sort(name, stmt.parent, stmt.reified, stmt.span)
        elif isinstance(stmt, st.SymbolDecl):
            self._declare_symbol(stmt)
        elif isinstance(stmt, st.ConstantDecl):
            self._declare_constants(stmt)
        elif isinstance(stmt, st.RangeDecl):
            if stmt.sort not in self.sorts:
                raise DecSemanticError(f"range of undeclared sort '{stmt.sort}'", stmt.span)
            if not self.is_integer_sort(stmt.sort):
                raise DecSemanticError(
                    f"range of sort '{stmt.sort}', which is not an integer sort "
                    f"(declare it with `sort {stmt.sort}: integer`)",
                    stmt.span,
                )
            if stmt.low > stmt.high:
                raise DecSemanticError(
                    f"empty range for sort '{stmt.sort}': {stmt.low} > {stmt.high}", stmt.span
                )
            self.ranges[stmt.sort] = (stmt.low, stmt.high)
            self.range_spans[stmt.sort] = stmt.span
        elif isinstance(stmt, st.OptionDecl):
            if stmt.name not in KNOWN_OPTIONS:
                msg = f"{stmt.span}: warning: unknown option '{stmt.name}' ignored"
                self.warnings.append(msg)
                warnings.warn(msg, stacklevel=2)
            self.options[stmt.name] = stmt.value
        elif isinstance(stmt, st.CompletionDecl):
            self.completions.append(stmt)
        elif isinstance(stmt, st.SymbolListDecl):
            if stmt.kind == "noninertial":
                self.noninertial.update(stmt.symbols)
            elif stmt.kind == "manualrelease":
                self.manualrelease.update(stmt.symbols)
            elif stmt.kind == "mutex":
                self.mutex.append(stmt)
            elif stmt.kind == "xor":
                self.xor.append(stmt)
            elif stmt.kind == "ignore":
                self.ignore.update(stmt.symbols)
        elif isinstance(stmt, st.LoadDecl):  # pragma: no cover - the loader expands these
            raise DecSemanticError("unexpanded load statement", stmt.span)

    def _declare_sort(self, name: str, parent: str | None, reified: bool, span: st.Span) -> None:
        if parent is not None and parent not in self.sorts:
            raise DecSemanticError(f"undeclared sort '{parent}'", span)
        info = self.sorts.get(name)
        if info is None:
            self.sorts[name] = SortInfo(name, [parent] if parent else [], reified, span)
        else:
            info.reified = info.reified or reified
            if parent and parent not in info.parents:
                info.parents.append(parent)

    def _require_sort(self, name: str, span: st.Span) -> None:
        if name not in self.sorts:
            raise DecSemanticError(f"undeclared sort '{name}'", span)

    def _declare_symbol(self, stmt: st.SymbolDecl) -> None:
        spans = stmt.arg_spans or tuple(stmt.span for _ in stmt.arg_sorts)
        for sort, span in zip(stmt.arg_sorts, spans, strict=False):
            self._require_sort(sort, span)
        if stmt.kind in ("fluent", "event"):
            self._require_sort(stmt.kind, stmt.span)
            sym = Symbol(stmt.name, "ctor", stmt.kind, stmt.arg_sorts, stmt.span)
        elif stmt.kind == "predicate":
            sym = Symbol(stmt.name, "predicate", "boolean", stmt.arg_sorts, stmt.span)
        else:
            assert stmt.result is not None
            self._require_sort(stmt.result, stmt.result_span or stmt.span)
            sym = Symbol(stmt.name, "function", stmt.result, stmt.arg_sorts, stmt.span)
        self._add_symbol(sym)

    def _add_symbol(self, sym: Symbol) -> None:
        old = self.symbols.get(sym.name)
        if old is not None:
            if (old.kind, old.sort, old.arg_sorts) != (sym.kind, sym.sort, sym.arg_sorts):
                raise DecSemanticError(
                    f"'{sym.name}' redeclared differently (first declared at {old.span})", sym.span
                )
            return
        if sym.name in self.constants:
            raise DecSemanticError(f"'{sym.name}' is already a constant", sym.span)
        self.symbols[sym.name] = sym

    def _declare_constants(self, stmt: st.ConstantDecl) -> None:
        info = self.sorts.get(stmt.sort)
        if info is None:
            raise DecSemanticError(f"undeclared sort '{stmt.sort}'", stmt.span)
        reified = self.is_reified(stmt.sort)
        for name, arg_sorts, span in stmt.names:
            if reified:
                for sort in arg_sorts:
                    self._require_sort(sort, span)
                self._add_symbol(Symbol(name, "ctor", stmt.sort, arg_sorts, span))
                continue
            if arg_sorts:
                raise DecSemanticError(
                    f"constant '{name}' of sort '{stmt.sort}' cannot take arguments "
                    f"(only reified sorts have constructors)",
                    span,
                )
            if name in self.symbols:
                raise DecSemanticError(f"'{name}' is already declared as a symbol", span)
            old = self.constants.get(name)
            if old is not None and old != stmt.sort:
                raise DecSemanticError(
                    f"constant '{name}' already declared with sort '{old}'", span
                )
            self.constants[name] = stmt.sort

    def _check_sort_graph(self) -> None:
        for name in self.sorts:
            seen: set[str] = set()
            stack = [name]
            while stack:
                s = stack.pop()
                for p in self.sorts[s].parents:
                    if p == name:
                        raise DecSemanticError(
                            f"sort '{name}' is its own supersort", self.sorts[name].span
                        )
                    if p not in seen:
                        seen.add(p)
                        stack.append(p)

    # ------------------------------------------------------------ queries

    def supersorts(self, sort: str) -> frozenset[str]:
        """The sort itself and all its ancestors."""
        cached = self._super_cache.get(sort)
        if cached is not None:
            return cached
        out = {sort}
        stack = [sort]
        while stack:
            s = stack.pop()
            info = self.sorts.get(s)
            if info is None:
                continue
            for p in info.parents:
                if p not in out:
                    out.add(p)
                    stack.append(p)
        result = frozenset(out)
        self._super_cache[sort] = result
        return result

    def is_subsort(self, sub: str, sup: str) -> bool:
        return sup in self.supersorts(sub)

    def is_integer_sort(self, sort: str) -> bool:
        return "integer" in self.supersorts(sort)

    def is_reified(self, sort: str) -> bool:
        return any(self.sorts[s].reified for s in self.supersorts(sort) if s in self.sorts)

    def subsorts(self, sort: str) -> list[str]:
        return [s for s in self.sorts if self.is_subsort(s, sort)]

    def time_range(self) -> tuple[int, int]:
        if "time" not in self.ranges:
            info = self.sorts.get("time")
            where = st.Span(self.files[0], 1, 1) if self.files else (info.span if info else None)
            raise DecSemanticError("missing range for sort 'time' (add: range time 0 N)", where)
        return self.ranges["time"]

    def domain(self, sort: str) -> tuple:
        """All ground values of a sort (constants of it and its subsorts, a range, or terms)."""
        cached = self._domain_cache.get(sort)
        if cached is not None:
            return cached
        if self.is_integer_sort(sort):
            rng = self.ranges.get(sort)
            if rng is None:
                info = self.sorts.get(sort)
                raise DecSemanticError(
                    f"missing range for integer sort '{sort}' (add: range {sort} LOW HIGH)",
                    info.span if info else None,
                )
            values: tuple = tuple(range(rng[0], rng[1] + 1))
        elif self.is_reified(sort):
            vals: list = []
            subs = set(self.subsorts(sort))
            for sym in self.symbols.values():
                if sym.kind == "ctor" and sym.sort in subs:
                    arg_domains = [self.domain(s) for s in sym.arg_sorts]
                    for combo in itertools.product(*arg_domains):
                        vals.append((sym.name, *combo))
            values = tuple(vals)
        else:
            subs = set(self.subsorts(sort))
            values = tuple(c for c, s in self.constants.items() if s in subs)
        self._domain_cache[sort] = values
        return values

    def set_range(self, sort: str, low: int, high: int) -> None:
        """Change an integer sort's range (e.g. the horizon) and forget cached domains."""
        self.ranges[sort] = (low, high)
        self._domain_cache.clear()
        self._set_cache.clear()

    def domain_set(self, sort: str) -> frozenset:
        cached = self._set_cache.get(sort)
        if cached is None:
            cached = frozenset(self.domain(sort))
            self._set_cache[sort] = cached
        return cached

    def in_sort(self, value: Value, sort: str) -> bool:
        """Is a ground value a member of a sort (ranges respected for integers)?"""
        if isinstance(value, int) and not isinstance(value, bool):
            if not self.is_integer_sort(sort):
                return False
            rng = self.ranges.get(sort)
            if rng is None:
                return sort == "integer"
            return rng[0] <= value <= rng[1]
        if isinstance(value, tuple):
            sym = self.symbols.get(value[0])
            return sym is not None and self.is_subsort(sym.sort, sort)
        own = self.constants.get(value)
        return own is not None and self.is_subsort(own, sort)

    def symbols_of(self, kind: str, sort: str | None = None) -> list[Symbol]:
        return [
            s
            for s in self.symbols.values()
            if s.kind == kind and (sort is None or self.is_subsort(s.sort, sort))
        ]

    def option_on(self, name: str) -> bool:
        return self.options.get(name, "off").lower() in ("on", "true", "1", "yes")
