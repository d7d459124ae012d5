"""Small helpers shared by the expander modules: checks and core-building shortcuts."""

from __future__ import annotations

from collections.abc import Sequence

from seecer.cpl import core as c
from seecer.cpl.errors import CplError
from seecer.cpl.forms import Form, Keyword, Number, SList, String, Symbol, head_name, show
from seecer.cpl.values import DottedList
from seecer.errors import Span


def error(message: str, form: Form) -> CplError:
    return CplError(message, form.span)


def symbol(form: Form, what: str) -> Symbol:
    if not isinstance(form, Symbol) or form.name in ("NIL", "T"):
        raise error(f"expected {what}, got {show(form)}", form)
    return form


def slist(form: Form, what: str) -> SList:
    if not isinstance(form, SList):
        raise error(f"expected {what}, got {show(form)}", form)
    if form.tail is not None:
        raise error(f"expected {what}, got the dotted list {show(form)}", form)
    return form


def nargs(form: SList, low: int, high: int | None) -> tuple[Form, ...]:
    """The arguments of `form`, checked against `low..high` (None: unbounded)."""
    args = form.items[1:]
    if len(args) < low or (high is not None and len(args) > high):
        want = (
            f"at least {low}" if high is None else (str(low) if low == high else f"{low} to {high}")
        )
        raise error(f"{head_name(form)} expects {want} arguments, got {len(args)}", form)
    return args


def datum(form: Form) -> c.Value:
    """The runtime value of quoted data."""
    if isinstance(form, Number | String):
        return form.value
    if isinstance(form, Keyword):
        return Keyword(form.name)
    if isinstance(form, Symbol):
        if form.name == "NIL":
            return None
        if form.name == "T":
            return True
        return Symbol(form.name, form.package)
    if not form.items:
        return None
    items = tuple(datum(item) for item in form.items)
    if form.tail is not None:
        return DottedList(items, datum(form.tail))
    return items


def and_(exprs: Sequence[c.Expr], span: Span) -> c.Expr:
    """Short-circuit conjunction of core expressions (T if empty)."""
    if not exprs:
        return c.Const(True, span)
    result = exprs[-1]
    for test in reversed(exprs[:-1]):
        result = c.If(test, result, c.NIL, span)
    return result


def seq(exprs: Sequence[c.Expr], span: Span) -> c.Expr:
    """A `Seq`, or the only expression."""
    return exprs[0] if len(exprs) == 1 else c.Seq(tuple(exprs), span)


def let(bindings: Sequence[tuple[str, c.Expr]], body: c.Expr, span: Span) -> c.Expr:
    """A `Let`, or just the body when there is nothing to bind."""
    return c.Let(tuple(bindings), body, span) if bindings else body
