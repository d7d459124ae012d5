"""Designator forms as CRAM writes them: `(desig:a kind property...)`, also `an`,
`all` and `the` (the quantifier does not change what seecer does with it).

A property is `(key value)`, `(desig:when test (key value))` (present only when the
test is true), or a `?variable` whose value is a `(key value)` list or a list of them
(absent when NIL).  In a value, as in CRAM: `?x` and global variables are evaluated, other symbols
are keywords, a nested designator form is a designator, and a list is data whose
elements are read the same way (`(gripper (left right))` is the list `(:left
:right)`), unless its head is a function, macro or special form seecer knows: then
it is a call (CRAM reads every list as data, but plans written for seecer compute
values there, e.g. `(pose (make-identity-pose))`), unless it calls a global function
with a number of arguments it does not take.

`when` clauses become one `core.Designator` per combination of their tests (so a
symbolic test merges or splits as any branch); past `MAX_WHEN` of them (CRAM's
atomic actions have 11), each is spliced in where its test is true instead.
`?variable` properties are spliced in at run time by `%DESIG-SPLICE`.
"""

from __future__ import annotations

from typing import Any

from seecer.cpl import core as c
from seecer.cpl.builtins import BUILTINS
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, Number, SList, String, Symbol, head_name, show
from seecer.cpl.lispnatives import register
from seecer.cpl.lowering import error, nargs, symbol
from seecer.cpl.natives import NativeError, as_list
from seecer.cpl.scope import Scope
from seecer.cpl.specials import SPECIALS, special
from seecer.cpl.values import DesignatorValue, lisp_text

QUANTIFIERS = ("A", "AN", "ALL", "THE")
MAX_WHEN = 4  # when clauses in one designator written as 2^n variants


def is_designator_form(form: Form) -> bool:
    """`(the location ...)` is a designator, `(the fixnum x)` the CL special form."""
    if head_name(form) not in QUANTIFIERS or not isinstance(form, SList) or len(form.items) < 2:
        return False
    kind = form.items[1]
    return isinstance(kind, Symbol) and kind.name.lower() in c.DESIGNATOR_KINDS


@special("A", "AN", "ALL")
def designator(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    kind = symbol(args[0], "a designator kind").name.lower()
    if kind not in c.DESIGNATOR_KINDS:
        kinds = ", ".join(c.DESIGNATOR_KINDS)
        raise error(f"unknown designator kind {kind.upper()} (expected {kinds})", args[0])
    whens: list[tuple[str, c.Expr]] = []
    splices: list[c.Expr] = []
    entries: list[tuple[str, Any]] = []  # ("prop", (key, expr)) / ("when", i) / ("splice", i)
    for prop in args[1:]:
        if isinstance(prop, Symbol) and prop.name.startswith("?"):
            entries.append(("splice", len(splices)))
            splices.append(ex.expr(prop, scope))
            continue
        if head_name(prop) == "WHEN" and isinstance(prop, SList):
            if len(prop.items) != 3:
                raise error(
                    f"designator WHEN must be (when test (key value)), got {show(prop)}", prop
                )
            tmp = ex.fresh("WHEN")
            whens.append((tmp, ex.expr(prop.items[1], scope)))
            entries.append(("when", (len(whens) - 1, _property(ex, prop.items[2], scope))))
            continue
        entries.append(("prop", _property(ex, prop, scope)))
    sp = form.span
    if len(whens) > MAX_WHEN:
        # too many combinations: each clause is spliced in where its test is true
        for n, (what, item) in enumerate(entries):
            if what == "when":
                i, (key, val) = item
                pair = c.Call("LIST", (c.Const(Keyword(key), sp), val), sp)
                one = c.Call("LIST", (pair,), sp)
                entries[n] = ("splice", len(splices))
                splices.append(c.If(c.VarRef(whens[i][0], sp), one, c.NIL, sp))

    def variant(present: tuple[bool, ...]) -> c.Expr:
        props: list[tuple[str, c.Expr]] = []
        positions: list[tuple[int, c.Expr]] = []
        for what, item in entries:
            if what == "prop":
                props.append(item)
            elif what == "when":
                i, pair = item
                if present[i]:
                    props.append(pair)
            else:
                positions.append((len(props), splices[item]))
        out: c.Expr = c.Designator(kind, tuple(props), sp)
        for index, value in reversed(positions):
            out = c.Call("%DESIG-SPLICE", (out, c.Const(index, sp), value), sp)
        return out

    if not whens:
        return variant(())
    if len(whens) > MAX_WHEN:
        return c.Let(tuple(whens), variant(()), sp)
    tree = _choose(whens, [], variant, sp)
    return c.Let(tuple(whens), tree, sp)


def _choose(whens: list[tuple[str, c.Expr]], chosen: list[bool], variant: Any, sp: Any) -> c.Expr:
    if len(chosen) == len(whens):
        return variant(tuple(chosen))
    test = c.VarRef(whens[len(chosen)][0], sp)
    then = _choose(whens, [*chosen, True], variant, sp)
    else_ = _choose(whens, [*chosen, False], variant, sp)
    return c.If(test, then, else_, sp)


def _property(ex: ExpansionContext, prop: Form, scope: Scope) -> tuple[str, c.Expr]:
    if not isinstance(prop, SList):
        raise error(f"designator property must be (key value), got {show(prop)}", prop)
    items = prop.items
    if len(items) != 2 or not isinstance(items[0], Symbol | Keyword):
        raise error(f"designator property must be (key value), got {show(prop)}", prop)
    return items[0].name, value(ex, items[1], scope)


def value(ex: ExpansionContext, form: Form, scope: Scope) -> c.Expr:
    """A property value read as CRAM reads it (see the module docstring)."""
    sp = form.span
    if isinstance(form, Symbol):
        if form.name in ("T", "NIL") or form.name.startswith("?") or form.name in ex.globals:
            return ex.expr(form, scope)
        return c.Const(Keyword(form.name), sp)
    if isinstance(form, Number | String | Keyword):
        return ex.expr(form, scope)
    if is_designator_form(form) or _is_code(ex, form, scope):
        return ex.expr(form, scope)
    assert isinstance(form, SList)
    if not form.items:
        return c.NIL
    parts = [value(ex, item, scope) for item in form.items]
    if all(isinstance(p, c.Const) for p in parts):
        return c.Const(datum_of(parts), sp)
    return c.Call("LIST", tuple(parts), sp)


def _is_code(ex: ExpansionContext, form: Form, scope: Scope) -> bool:
    """A list whose head is a function, macro or special form seecer knows is a call
    (CRAM would read it as data, but plans written for seecer call functions there).

    Not when the list, or a list in it, calls a global function with a number of
    arguments it does not take (`(pose (make-pose-stamped "map" 0 v
    (cl-transforms:make-quaternion)))`): as a call it could only fail, so it is read as
    CRAM reads it, as data.
    """
    name = head_name(form)
    if name is None:
        return False
    known = (
        name in scope.functions
        or name in ex.functions
        or name in BUILTINS
        or name in SPECIALS
        or name in ex.lang.macros
    )
    return known and not _bad_arity_inside(ex, form, scope)


def _bad_arity_inside(ex: ExpansionContext, form: Form, scope: Scope, depth: int = 0) -> bool:
    """Whether `form` or a list in it calls a global function with the wrong number of
    arguments (quoted lists and nested designators are not looked into)."""
    if not isinstance(form, SList) or not form.items or depth > 50:
        return False
    name = head_name(form)
    if name == "QUOTE" or is_designator_form(form):
        return False
    if name is not None and name not in scope.functions:
        if ex.arity_problem(name, len(form.items) - 1) is not None:
            return True
    return any(_bad_arity_inside(ex, item, scope, depth + 1) for item in form.items[1:])


def datum_of(parts: list[c.Expr]) -> tuple:
    return tuple(p.value for p in parts if isinstance(p, c.Const))


def _splice(desig: Any, index: Any, prop: Any) -> Any:
    if not isinstance(desig, DesignatorValue):
        raise NativeError(f"not a designator: {lisp_text(desig)}")
    if prop is None:
        return desig
    items = as_list(prop)
    pairs = [as_list(p) for p in items] if isinstance(items[0], tuple) else [items]
    props = list(desig.props)
    for i, pair in enumerate(pairs):
        if len(pair) != 2 or not isinstance(pair[0], Keyword | Symbol):
            shown = lisp_text(prop)
            raise NativeError(f"a ?variable property must hold (key value) pairs, not {shown}")
        props.insert(index + i, (pair[0].name, pair[1]))
    return DesignatorValue(desig.kind, tuple(props))


register("%DESIG-SPLICE", _splice, 3, 3, frozenset({1, 2}))
