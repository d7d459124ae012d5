"""Typed, resolved formulas: what the grounder instantiates.

The checker turns syntax-tree formulas into these nodes once every name is
known to be a constant, a constructor of a reified sort (fluent, event, ...),
a function or a predicate, and every variable is bound with its sort.

Ground values are plain Python data: a constant is its name (`str`), an integer
is an `int`, and a reified term such as `Awake(James)` is a tuple
`("Awake", "James")` (a 0-ary fluent `Alive()` is `("Alive",)`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from seecer.dec.syntax import NO_SPAN, Span

Value = str | int | tuple


@dataclass(frozen=True, slots=True)
class TVar:
    name: str
    sort: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class TConst:
    value: Value
    sort: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class TCtor:
    """A reified term `F(args)`: its value is the tuple (F, *arg values)."""

    name: str
    args: tuple[Term, ...]
    sort: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class TFunc:
    """A function application, evaluated from the function's table."""

    name: str
    args: tuple[Term, ...]
    sort: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class TArith:
    op: str
    left: Term
    right: Term
    sort: str = "integer"
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class TNeg:
    operand: Term
    sort: str = "integer"
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class TEnd:
    """The reserved constant `End` of goal properties: the last timepoint."""

    sort: str = "time"
    span: Span = field(default=NO_SPAN, compare=False)


Term = TVar | TConst | TCtor | TFunc | TArith | TNeg | TEnd


@dataclass(frozen=True, slots=True)
class FAtom:
    pred: str
    args: tuple[Term, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FCmp:
    op: str
    left: Term
    right: Term
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FNot:
    operand: Formula
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FAnd:
    parts: tuple[Formula, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FOr:
    parts: tuple[Formula, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FImp:
    left: Formula
    right: Formula
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FIff:
    left: Formula
    right: Formula
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FQuant:
    """kind "forall" or "exists"; variables as (name, sort) pairs."""

    kind: str
    variables: tuple[tuple[str, str], ...]
    body: Formula
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True, slots=True)
class FBool:
    value: bool
    span: Span = field(default=NO_SPAN, compare=False)


Formula = FAtom | FCmp | FNot | FAnd | FOr | FImp | FIff | FQuant | FBool


def term_vars(term: Term) -> frozenset[str]:
    """Names of the variables occurring in a term."""
    if isinstance(term, TVar):
        return frozenset((term.name,))
    if isinstance(term, (TConst, TEnd)):
        return frozenset()
    if isinstance(term, (TCtor, TFunc)):
        out: frozenset[str] = frozenset()
        for a in term.args:
            out |= term_vars(a)
        return out
    if isinstance(term, TArith):
        return term_vars(term.left) | term_vars(term.right)
    return term_vars(term.operand)


def free_vars(f: Formula) -> frozenset[str]:
    """Names of the variables free in a formula."""
    if isinstance(f, FAtom):
        out: frozenset[str] = frozenset()
        for a in f.args:
            out |= term_vars(a)
        return out
    if isinstance(f, FCmp):
        return term_vars(f.left) | term_vars(f.right)
    if isinstance(f, FNot):
        return free_vars(f.operand)
    if isinstance(f, (FAnd, FOr)):
        out = frozenset()
        for p in f.parts:
            out |= free_vars(p)
        return out
    if isinstance(f, (FImp, FIff)):
        return free_vars(f.left) | free_vars(f.right)
    if isinstance(f, FQuant):
        return free_vars(f.body) - {n for n, _ in f.variables}
    return frozenset()


def subformulas(f: Formula):
    """Every formula node of f, f itself first (depth first)."""
    yield f
    if isinstance(f, FNot):
        yield from subformulas(f.operand)
    elif isinstance(f, (FAnd, FOr)):
        for p in f.parts:
            yield from subformulas(p)
    elif isinstance(f, (FImp, FIff)):
        yield from subformulas(f.left)
        yield from subformulas(f.right)
    elif isinstance(f, FQuant):
        yield from subformulas(f.body)


def subterms(t: Term):
    """Every term node of t, t itself first."""
    yield t
    if isinstance(t, (TCtor, TFunc)):
        for a in t.args:
            yield from subterms(a)
    elif isinstance(t, TArith):
        yield from subterms(t.left)
        yield from subterms(t.right)
    elif isinstance(t, TNeg):
        yield from subterms(t.operand)


def terms_of(f: Formula):
    """Every term node occurring in the atoms and comparisons of f."""
    for g in subformulas(f):
        if isinstance(g, FAtom):
            for a in g.args:
                yield from subterms(a)
        elif isinstance(g, FCmp):
            yield from subterms(g.left)
            yield from subterms(g.right)


def strip_forall(f: Formula) -> tuple[list[tuple[str, str]], Formula]:
    """The variables of a formula's universal prefix, and the formula under it."""
    variables: list[tuple[str, str]] = []
    while isinstance(f, FQuant) and f.kind == "forall":
        variables.extend(f.variables)
        f = f.body
    return variables, f


def format_value(v: Value) -> str:
    """Render a ground value the way the DEC reasoner prints it: `Awake(James)`, `3`."""
    if isinstance(v, tuple):
        return f"{v[0]}({', '.join(format_value(a) for a in v[1:])})"
    return str(v)


def format_atom(pred: str, args: tuple) -> str:
    """Render a ground atom: `HoldsAt(Awake(James), 1)`."""
    return f"{pred}({', '.join(format_value(a) for a in args)})"


def time_offset(term: Term, tvar: str) -> int | None:
    """c when `term` is `tvar + c` (or `tvar - c`, or `tvar` itself), else None."""
    if isinstance(term, TVar):
        return 0 if term.name == tvar else None
    if (
        isinstance(term, TArith)
        and term.op in ("+", "-")
        and isinstance(term.left, TVar)
        and term.left.name == tvar
        and isinstance(term.right, TConst)
        and isinstance(term.right.value, int)
    ):
        return term.right.value if term.op == "+" else -term.right.value
    return None
