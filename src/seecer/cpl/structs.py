"""`defstruct` and `define-condition`, expanded into the class machinery of
`clos.py`: a structure is a class with a constructor, accessors and a copier; a
condition type is a class under the condition hierarchy with its slots."""

from __future__ import annotations

from typing import Any

from seecer.cpl.clos import (
    function_name,
    is_nil,
    items_of,
    keyword_name,
    lst,
    precedence,
    quoted,
    setf_name,
    slot_spec,
    sym,
)
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, SList, String, Symbol, show
from seecer.cpl.lispnatives import register
from seecer.cpl.lispobjects import LispClass
from seecer.cpl.lowering import error, nargs, slist, symbol
from seecer.cpl.natives import NativeError
from seecer.cpl.values import CONDITION_PARENTS, Failure, lisp_text
from seecer.errors import Span

# ---------------------------------------------------------------- defstruct


def defstruct(ex: ExpansionContext, form: SList) -> list[Form]:
    args = nargs(form, 1, None)
    sp = form.span
    head = args[0]
    options: list[Form] = []
    if isinstance(head, SList):
        name = symbol(head.items[0], "a structure name").name
        options = list(head.items[1:])
    else:
        name = symbol(head, "a structure name").name
    conc = f"{name}-"
    constructors: list[tuple[str, Form | None]] = []
    default_constructor = True
    predicate, copier = f"{name}-P", f"COPY-{name}"
    include: str | None = None
    for opt in options:
        key, values = (opt.name, ()) if isinstance(opt, Keyword) else (None, ())
        if isinstance(opt, SList) and opt.items:
            key, values = keyword_name(opt.items[0]), opt.items[1:]
        if key == "CONC-NAME":
            conc = "" if not values or is_nil(values[0]) else _string_of(values[0])
        elif key == "CONSTRUCTOR":
            if values and is_nil(values[0]):
                default_constructor = False
            elif values:
                default_constructor = False
                constructors.append(
                    (
                        symbol(values[0], "a constructor name").name,
                        values[1] if len(values) > 1 else None,
                    )
                )
        elif key in ("PREDICATE", "COPIER") and values:
            name_of = "" if is_nil(values[0]) else symbol(values[0], "a name").name
            if key == "PREDICATE":
                predicate = name_of
            else:
                copier = name_of
        elif key == "INCLUDE" and values:
            include = symbol(values[0], "a structure name").name
        elif key not in ("TYPE", "NAMED", "PRINT-FUNCTION", "PRINT-OBJECT", "PREDICATE", "COPIER"):
            raise error(f"defstruct option {show(opt)} is not supported", opt)
    if default_constructor:
        constructors.append((f"MAKE-{name}", None))
    fields = list(args[1:])
    if fields and isinstance(fields[0], String):
        fields.pop(0)
    slots: dict[str, tuple[str | None, Any]] = {}
    if include is not None:
        parent = ex.lang.classes.get(include)
        if parent is None or not parent.struct:
            raise error(f"unknown structure {include} in :include", form)
        slots.update(parent.slots)
    for f in fields:
        if isinstance(f, SList):
            slot = symbol(f.items[0], "a slot name").name
            slots[slot] = (slot, f.items[1] if len(f.items) > 1 else None)
        else:
            slots[symbol(f, "a slot name").name] = (symbol(f, "a slot name").name, None)
    supers = [include] if include else []
    cls = LispClass(name, precedence(ex, name, supers, "STRUCTURE-OBJECT"), slots, struct=True)
    ex.lang.classes[name] = cls
    out: list[Form] = []
    obj, value = sym("%OBJ", sp), sym("%VALUE", sp)
    cls_form = lst(sym("%CLASS", sp), sym(name, sp), span=sp)
    for cname, boa in constructors:
        if boa is None:
            keys = [
                lst(sym(s, sp), init or sym("NIL", sp), span=sp) for s, (_, init) in slots.items()
            ]
            ll = lst(sym("&KEY", sp), *keys, span=sp)
        else:
            ll = boa
        sets = [
            lst(
                sym("%SET-SLOT-VALUE", sp),
                obj,
                quoted(sym(s, sp), sp),
                _boa_value(s, slots[s][1], boa, sp),
                span=sp,
            )
            for s in slots
        ]
        alloc = lst(sym("%ALLOCATE-INSTANCE", sp), cls_form, span=sp)
        body = lst(sym("LET", sp), lst(lst(obj, alloc, span=sp), span=sp), *sets, obj, span=sp)
        out.append(lst(sym("DEFUN", sp), sym(cname, sp), ll, body, span=sp))
    for s in slots:
        accessor = f"{conc}{s}"
        get = lst(sym("%STRUCT-REF", sp), cls_form, quoted(sym(s, sp), sp), obj, span=sp)
        out.append(lst(sym("DEFUN", sp), sym(accessor, sp), lst(obj, span=sp), get, span=sp))
        put = lst(
            sym("PROGN", sp),
            get,
            lst(sym("%SET-SLOT-VALUE", sp), obj, quoted(sym(s, sp), sp), value, span=sp),
            span=sp,
        )
        out.append(
            lst(
                sym("DEFUN", sp),
                sym(setf_name(accessor), sp),
                lst(value, obj, span=sp),
                put,
                span=sp,
            )
        )
    if predicate:
        test = lst(sym("TYPEP", sp), obj, quoted(sym(name, sp), sp), span=sp)
        out.append(lst(sym("DEFUN", sp), sym(predicate, sp), lst(obj, span=sp), test, span=sp))
    if copier:
        copy = lst(sym("%COPY-INSTANCE", sp), obj, span=sp)
        out.append(lst(sym("DEFUN", sp), sym(copier, sp), lst(obj, span=sp), copy, span=sp))
    return out


def _boa_value(slot: str, init: Form | None, boa: Form | None, sp: Span) -> Form:
    if boa is None:
        return sym(slot, sp)
    names = {
        (
            p.name
            if isinstance(p, Symbol)
            else symbol(slist(p, "a parameter").items[0], "a name").name
        )
        for p in slist(boa, "a lambda list").items
        if not (isinstance(p, Symbol) and p.name.startswith("&"))
    }
    return sym(slot, sp) if slot in names else (init or sym("NIL", sp))


def _string_of(form: Form) -> str:
    if isinstance(form, String):
        return form.value.upper()
    if isinstance(form, Symbol | Keyword):
        return form.name
    raise error(f"expected a name, got {show(form)}", form)


# ---------------------------------------------------------------- define-condition


def define_condition(ex: ExpansionContext, form: SList) -> list[Form]:
    args = nargs(form, 2, None)
    sp = form.span
    name = symbol(args[0], "a condition name").name
    parents = [symbol(p, "a condition type").name for p in items_of(args[1], "parent types")]
    CONDITION_PARENTS[name] = parents[0] if parents else "CONDITION"
    out: list[Form] = []
    cond = sym("%COND", sp)
    for spec in items_of(args[2], "slot specifiers") if len(args) > 2 else ():
        slot, options = slot_spec(spec)
        initarg = next((keyword_name(v) for k, v in options if k == "INITARG"), None)
        initform = next((v for k, v in options if k == "INITFORM"), sym("NIL", sp))
        for key, value in options:
            if key in ("READER", "ACCESSOR") and initarg is not None:
                get = lst(sym("%CONDITION-SLOT", sp), cond, Keyword(initarg, sp), initform, span=sp)
                out.append(
                    lst(
                        sym("DEFUN", sp),
                        sym(function_name(value), sp),
                        lst(cond, span=sp),
                        get,
                        span=sp,
                    )
                )
    return out


def _condition_slot(cond: Any, initarg: Any, default: Any = None) -> Any:
    if not isinstance(cond, Failure):
        raise NativeError(f"not a condition: {lisp_text(cond)}")
    items = cond.args
    for i in range(0, len(items) - 1, 2):
        if items[i] == initarg:
            return items[i + 1]
    return default


register("%CONDITION-SLOT", _condition_slot, 2, 3)


# ---------------------------------------------------------------- expression forms
