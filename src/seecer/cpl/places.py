"""Places: `setf`, `setq`, `push`, `pop`, `incf`, `decf` on variables and on
`car`/`cdr`/`first`.../`nth`/`getf`, `gethash`, `slot-value`, `aref`/`svref`, `value`
(fluents), defstruct and CLOS accessors, and any function with a `(setf name)`.

A place is its subforms evaluated once into temporaries, a reader and a writer.
Hash tables, instances and arrays are mutable objects and are updated in place.
Lists are immutable tuples at run time, so setting a part of a list (`car`, `nth`,
`getf`, ...) builds the new list and stores it in the enclosing place (the variable
holding it); another variable that holds the same list does not see the change (in
Common Lisp it would).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from seecer.cpl import core as c
from seecer.cpl.builtins import BUILTINS
from seecer.cpl.clos import setf_name
from seecer.cpl.context import ExpansionContext
from seecer.cpl.errors import NotModelled
from seecer.cpl.forms import Form, SList, Symbol, head_name, show
from seecer.cpl.lispnatives import register
from seecer.cpl.lowering import error, let, nargs, seq, symbol
from seecer.cpl.scope import Scope
from seecer.cpl.specials import SPECIALS, special


@dataclass
class Place:
    """Temporaries to bind first, the reader, and a writer of a value expression
    (whose value is the value written)."""

    bindings: list[tuple[str, c.Expr]]
    read: Callable[[], c.Expr]
    set: Callable[[c.Expr], c.Expr]

    def get(self) -> c.Expr:
        """The reader (built only when the place is read: `setf` never reads)."""
        return self.read()


_NTH = {"FIRST": 0, "SECOND": 1, "THIRD": 2, "FOURTH": 3, "FIFTH": 4, "CADR": 1, "CADDR": 2}
_MUTABLE = {
    "GETHASH": ("%PUTHASH", 2),
    "SLOT-VALUE": ("%SET-SLOT-VALUE", 2),
    "AREF": ("%SET-AREF", 2),
    "SVREF": ("%SET-AREF", 2),
}


def place(ex: ExpansionContext, form: Form, scope: Scope) -> Place:
    """The place `form` denotes (a located error when it is not one)."""
    sp = form.span
    if isinstance(form, Symbol):
        name = ex.variable(symbol(form, "a variable"), scope)
        return Place([], lambda: c.VarRef(name, sp), lambda v: c.SetVar(name, v, sp))
    if not isinstance(form, SList) or head_name(form) is None:
        raise error(f"cannot assign to {show(form)}", form)
    head = head_name(form)
    assert head is not None
    args = form.items[1:]
    if head in ("CAR", "CDR", "REST", "NTH", "GETF") or head in _NTH:
        return _list_part(ex, form, head, scope)
    if head in _MUTABLE:
        setter, count = _MUTABLE[head]
        nargs(form, count, 3 if head == "GETHASH" else count)
        temps = [(ex.fresh("PLACE"), ex.expr(a, scope)) for a in args]
        refs = tuple(c.VarRef(t, sp) for t, _ in temps)
        get = c.Call(head, refs, sp)
        return Place(temps, lambda: get, lambda v: c.Call(setter, (*refs[:count], v), sp))
    if head == "VALUE":
        nargs(form, 1, 1)
        tmp = ex.fresh("FLUENT")
        ref = c.VarRef(tmp, sp)
        get = c.Call("VALUE", (ref,), sp)
        return Place(
            [(tmp, ex.expr(args[0], scope))],
            lambda: get,
            lambda v: c.Call("%SETF-VALUE", (v, ref), sp),
        )
    writer = setf_name(head)
    if writer in ex.functions:
        temps = [(ex.fresh("PLACE"), ex.expr(a, scope)) for a in args]
        refs = tuple(c.VarRef(t, sp) for t, _ in temps)
        get = c.Call(head, refs, sp)
        return Place(temps, lambda: get, lambda v: c.Call(writer, (v, *refs), sp))
    if head in ex.functions or head in BUILTINS or head in SPECIALS or head in ex.lang.macros:
        raise error(f"cannot assign to {show(form)}: {head} is not a place seecer knows", form)
    return _unknown_place(ex, form, scope)


def _unknown_place(ex: ExpansionContext, form: SList, scope: Scope) -> Place:
    """`(setf (f args...) v)` of a function no file defines (`btr:joint-state`): reading
    calls `f`, writing calls its setf function `%SETF-F`, both functions seecer does
    not know (externals, once those exist)."""
    sp = form.span
    head = form.items[0]
    assert isinstance(head, Symbol)
    temps = [(ex.fresh("PLACE"), ex.expr(a, scope)) for a in form.items[1:]]
    inner = scope
    for t, _ in temps:
        inner = inner.with_var(t, t)
    arg_forms = [Symbol(t, None, sp) for t, _ in temps]
    writer = Symbol(setf_name(head.name), head.package, head.span)

    def write(value: c.Expr) -> c.Expr:
        val = ex.fresh("VALUE")
        call = ex.call(writer, [Symbol(val, None, sp), *arg_forms], inner.with_var(val, val), form)
        return c.Let(((val, value),), call, sp)  # the value is the setf function's

    return Place(temps, lambda: ex.call(head, arg_forms, inner, form), write)


def _list_part(ex: ExpansionContext, form: SList, head: str, scope: Scope) -> Place:
    sp = form.span
    if head == "NTH":
        index_form, inner_form = nargs(form, 2, 2)
        index: c.Expr | None = ex.expr(index_form, scope)
    elif head == "GETF":
        inner_form, key_form, *default = nargs(form, 2, 3)
        index = ex.expr(key_form, scope)
    else:
        (inner_form,) = nargs(form, 1, 1)
        index = c.Const(_NTH[head], sp) if head in _NTH else None
    inner = _enclosing(ex, inner_form, scope)
    cur = ex.fresh("LIST")
    temps = [*inner.bindings, (cur, inner.get())]
    ref = c.VarRef(cur, sp)
    key = None
    if index is not None:
        key = ex.fresh("INDEX")
        temps.append((key, index))
    kref: c.Expr = c.VarRef(key, sp) if key is not None else c.NIL
    if head in ("CAR", "CDR", "REST"):
        get = c.Call("CAR" if head == "CAR" else "CDR", (ref,), sp)
    elif head == "GETF":
        get = c.Call("GETF", (ref, kref), sp)
    else:
        get = c.Call("NTH", (kref, ref), sp)

    def write(value: c.Expr) -> c.Expr:
        val = ex.fresh("VALUE")
        vref = c.VarRef(val, sp)
        if head == "CAR":
            new = c.Call("CONS", (vref, c.Call("CDR", (ref,), sp)), sp)
        elif head in ("CDR", "REST"):
            new = c.Call("CONS", (c.Call("CAR", (ref,), sp), vref), sp)
        elif head == "GETF":
            new = c.Call("%PUTF", (ref, kref, vref), sp)
        else:
            new = c.Call("%SET-NTH", (kref, ref, vref), sp)
        return c.Let(((val, value),), c.Seq((inner.set(new), vref), sp), sp)

    return Place(temps, lambda: get, write)


def _enclosing(ex: ExpansionContext, form: Form, scope: Scope) -> Place:
    """The place holding a list a part of which is set.  A list a function returns
    (`(setf (cadr (find :arm props :key #'car)) v)`) may be shared with other data
    (CRAM changes a designator's description so): seecer's lists are immutable, so
    writing it cuts the path (`%SHARED-SETF`, verdict Unknown) instead of being lost."""
    head = head_name(form)
    known = head in ex.functions or head in BUILTINS or head in SPECIALS
    if (
        not isinstance(form, SList)
        or not known
        or head in _PLACES
        or setf_name(head or "") in ex.functions
    ):
        return place(ex, form, scope)
    sp = form.span
    tmp = ex.fresh("SHARED")
    ref = c.VarRef(tmp, sp)
    return Place(
        [(tmp, ex.expr(form, scope))],
        lambda: ref,
        lambda v: c.Seq((v, c.Call("%SHARED-SETF", (ref,), sp)), sp),
    )


#: heads `place` knows (besides variables, `(setf f)` functions and unknown functions)
_PLACES = frozenset({"CAR", "CDR", "REST", "NTH", "GETF", "VALUE", *_NTH, *_MUTABLE})


def _shared_setf(_: object) -> object:
    raise NotModelled(
        "setting a part of a list a function returned (it may be shared) is not modelled",
        None,
    )


register("%SHARED-SETF", _shared_setf, 1, 1)


@special("SETF", "SETQ", "PSETF")
def _setf(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = form.items[1:]
    name = head_name(form)
    if len(args) % 2:
        raise error(f"{name} needs place/value pairs", form)
    if name == "PSETF":
        raise error("PSETF is not supported", form)
    sets: list[c.Expr] = []
    for target, value in zip(args[::2], args[1::2], strict=True):
        if name == "SETQ" and not isinstance(target, Symbol):
            raise error(f"only variables can be assigned with SETQ, not {show(target)}", target)
        p = place(ex, target, scope)
        sets.append(let(p.bindings, p.set(ex.expr(value, scope)), target.span))
    return seq(sets, form.span) if sets else c.NIL


@special("PUSH")
def _push(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    item, target = nargs(form, 2, 2)
    sp = form.span
    p = place(ex, target, scope)
    if not p.bindings:  # a variable: the item is evaluated before it is read anyway
        return p.set(c.Call("CONS", (ex.expr(item, scope), p.get()), sp))
    tmp = ex.fresh("ITEM")
    value = c.Call("CONS", (c.VarRef(tmp, sp), p.get()), sp)
    return c.Let(((tmp, ex.expr(item, scope)), *p.bindings), p.set(value), sp)


@special("PUSHNEW")
def _pushnew(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    item, target, options = args[0], args[1], args[2:]
    sp = form.span
    tmp = ex.fresh("ITEM")
    p = place(ex, target, scope)
    ref = c.VarRef(tmp, sp)
    if options:  # :test / :key: the prelude's keyword adjoin
        opts = ex.exprs(options, scope)
        value: c.Expr = c.Call("%ADJOIN-KEYED", (ref, p.get(), *opts), sp)
        if "%ADJOIN-KEYED" not in ex.functions:
            raise error("PUSHNEW with keyword arguments needs the prelude's ADJOIN", form)
    else:
        value = c.Call("ADJOIN", (ref, p.get()), sp)
    return c.Let(((tmp, ex.expr(item, scope)), *p.bindings), p.set(value), sp)


@special("POP")
def _pop(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (target,) = nargs(form, 1, 1)
    sp = form.span
    p = place(ex, target, scope)
    tmp = ex.fresh("POP")
    body = c.Seq((p.set(c.Call("CDR", (p.get(),), sp)), c.VarRef(tmp, sp)), sp)
    return c.Let((*p.bindings, (tmp, c.Call("CAR", (p.get(),), sp))), body, sp)


@special("INCF", "DECF")
def _incf(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, 2)
    sp = form.span
    p = place(ex, args[0], scope)
    delta = ex.expr(args[1], scope) if len(args) == 2 else c.Const(1, sp)
    op = "+" if head_name(form) == "INCF" else "-"
    return let(p.bindings, p.set(c.Call(op, (p.get(), delta), sp)), sp)
