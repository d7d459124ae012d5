"""Syntax tree of the DEC reasoner language (`.e` files).

Frozen dataclasses produced by the parser and consumed by the domain builder.
Every node carries a `Span` so later stages can report `file:line:col` errors.
The tree is purely syntactic: whether `Foo` is a constant, a 0-ary function or a
fluent term is decided later, when the declarations are known.
"""

from __future__ import annotations

from dataclasses import dataclass, field

# Span lives on the ground floor (seecer.errors); `from seecer.dec.syntax import Span` still works
from seecer.errors import NO_SPAN, Span

# ---------------------------------------------------------------- terms


@dataclass(frozen=True)
class Var:
    """A variable: lowercase letters then digits; its sort is the name without digits."""

    name: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Name:
    """An uppercase identifier used without parentheses: a constant, or a 0-ary symbol."""

    name: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Int:
    """An integer literal."""

    value: int
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class App:
    """`F(t1, ..., tn)` (n >= 0): a function, fluent, event or other reified term."""

    name: str
    args: tuple[Term, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Arith:
    """Binary arithmetic: op is one of + - * / %."""

    op: str
    left: Term
    right: Term
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Neg:
    """Unary minus."""

    operand: Term
    span: Span = field(default=NO_SPAN, compare=False)


Term = Var | Name | Int | App | Arith | Neg


# ---------------------------------------------------------------- formulas


@dataclass(frozen=True)
class Atom:
    """`P(t1, ..., tn)` or a bare `P` used as a formula: a predicate application."""

    pred: str
    args: tuple[Term, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Compare:
    """`t1 op t2` with op one of = != < <= > >=."""

    op: str
    left: Term
    right: Term
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Not:
    operand: Formula
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Binary:
    """A binary connective: op is one of & | -> <->.

    `chain`: an `->`/`<->` whose left operand is an unparenthesised `->`/`<->`
    (`A -> B -> C`, read `(A -> B) -> C` as the DEC reasoner's grammar reads it).
    """

    op: str
    left: Formula
    right: Formula
    span: Span = field(default=NO_SPAN, compare=False)
    chain: bool = field(default=False, compare=False)


@dataclass(frozen=True)
class Quant:
    """`[v1,...] body` (kind "forall") or `{v1,...} body` (kind "exists")."""

    kind: str
    variables: tuple[Var, ...]
    body: Formula
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Const:
    """The formula `true` or `false` (produced by simplification, never parsed)."""

    value: bool
    span: Span = field(default=NO_SPAN, compare=False)


Formula = Atom | Compare | Not | Binary | Quant | Const


# ---------------------------------------------------------------- statements


@dataclass(frozen=True)
class SortDecl:
    """`sort a, b: parent` or `reified sort a`."""

    names: tuple[str, ...]
    parent: str | None
    reified: bool
    span: Span
    parent_span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class SymbolDecl:
    """`fluent F(s1,...)`, `event E(...)`, `predicate P(...)`, `function F(...): s`.

    kind is "fluent", "event", "predicate" or "function"; result is the value
    sort of a function (None otherwise). `arg_spans` locate each argument sort.
    """

    kind: str
    name: str
    arg_sorts: tuple[str, ...]
    result: str | None
    span: Span
    arg_spans: tuple[Span, ...] = ()
    result_span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class ConstantDecl:
    """`agent James, Jessie` (plain sort) or `belief BOn(object,surface)` (reified sort).

    For a plain sort every entry has no argument sorts. For a reified sort an
    entry declares a constructor of that sort with the given argument sorts.
    """

    sort: str
    names: tuple[tuple[str, tuple[str, ...], Span], ...]
    span: Span


@dataclass(frozen=True)
class RangeDecl:
    """`range sort min max`."""

    sort: str
    low: int
    high: int
    span: Span


@dataclass(frozen=True)
class OptionDecl:
    """`option name value`."""

    name: str
    value: str
    span: Span


@dataclass(frozen=True)
class CompletionDecl:
    """`completion [Label] Pred`; label None means every formula."""

    label: str | None
    pred: str
    span: Span


@dataclass(frozen=True)
class SymbolListDecl:
    """`noninertial`, `manualrelease`, `mutex`, `xor`, `ignore` followed by symbol names."""

    kind: str
    symbols: tuple[str, ...]
    span: Span


@dataclass(frozen=True)
class FormulaStmt:
    """A sentence `[Label:] formula.`; kind is "axiom", or "safety"/"goal" for properties."""

    formula: Formula
    label: str | None
    span: Span
    kind: str = "axiom"
    name: str | None = None


@dataclass(frozen=True)
class LoadDecl:
    """`load path` as written (resolution happens in the loader)."""

    path: str
    span: Span


Statement = (
    SortDecl
    | SymbolDecl
    | ConstantDecl
    | RangeDecl
    | OptionDecl
    | CompletionDecl
    | SymbolListDecl
    | FormulaStmt
    | LoadDecl
)


@dataclass(frozen=True)
class SourceFile:
    """One parsed file: its statements in order (loads are not yet expanded)."""

    path: str
    statements: tuple[Statement, ...]


def variable_sort(name: str) -> str:
    """The sort a variable ranges over: its name without trailing digits."""
    return name.rstrip("0123456789")
