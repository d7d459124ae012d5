"""CRAM macros of packages seecer does not read, whose body is plan code.

A macro no file defines may do anything with its body, so an unknown one is never taken
for an external.  The few that CRAM plans use most are expanded here as CRAM defines
them, with the functions they call from unread packages left as externals:

- `common-fail:retry-with-designator-solutions`, `retry-with-loc-designator-solutions`
  and `retry-with-list-solutions` (`(macro iterator retries (&key ...) body...)`): in a
  failure handler, while the retry counter lasts and the next solution (an external's
  value: a branch explores both) exists, set the iterator to it, run the body and
  `(cpl:retry)`; when none is left, `(cpl:fail rethrow-failure)` if one is given (else
  the handler returns and the failure goes on).  So the body runs zero or more times.
- `proj-reasoning:with-projected-task-tree (designators n cost-function body...)`: in
  projection, or with projection reasoning off (external variables: both sides), the body
  runs as it is; otherwise the n projected runs happen in a simulated world (no effect
  on the environment: not run), then the designators are bound to the parameters the
  cost function picks (external values) and the body runs.  A projected run may have
  set variables the body assigns: those visible at the call are given external values.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, SList, Symbol, head_name
from seecer.cpl.lispnatives import register
from seecer.cpl.lowering import error, nargs, slist
from seecer.cpl.natives import NATIVES
from seecer.cpl.reader import read_text
from seecer.cpl.scope import Scope
from seecer.cpl.specials import special

if TYPE_CHECKING:
    from seecer.errors import Span

_RETRY = """
(progn
  %warn
  (do-retry %retries
    (let ((%seecer-next %next))
      (if %seecer-next
          (progn (setf %iterator %advance)
                 (dolist (%seecer-d %reset) (desig:reset %seecer-d))
                 %body
                 (retry))
          nil)))
  %rethrow)
"""

_PROJECTED = """
(if (or cram-projection:*projection-environment*
        (not proj-reasoning::*projection-reasoning-enabled*))
    (progn %body)
    (progn
      %havoc
      (let ((%seecer-best (funcall %cost nil)))
        (let %bindings %body))))
"""

#: macro -> (its keyword options, how the next solution is found: "loc" / "desig" / "list")
_RETRIES = {
    "RETRY-WITH-DESIGNATOR-SOLUTIONS": (
        ("ERROR-OBJECT-OR-STRING", "WARNING-NAMESPACE", "RESET-DESIGNATORS", "RETHROW-FAILURE"),
        "desig",
    ),
    "RETRY-WITH-LOC-DESIGNATOR-SOLUTIONS": (
        (
            "ERROR-OBJECT-OR-STRING",
            "WARNING-NAMESPACE",
            "RESET-DESIGNATORS",
            "DISTANCE-THRESHOLD",
            "RETHROW-FAILURE",
        ),
        "loc",
    ),
    "RETRY-WITH-LIST-SOLUTIONS": (
        ("ERROR-OBJECT-OR-STRING", "WARNING-NAMESPACE", "RETHROW-FAILURE"),
        "list",
    ),
}


@cache
def _template(text: str) -> Form:
    return read_text(text, "<cram macro>")[0]


def _fill(form: Form, subst: dict[str, Form | list[Form]], span: Span) -> Form:
    """`form` with each `%name` symbol replaced (a list is spliced), at the call's span."""
    if isinstance(form, Symbol):
        if form.name.startswith("%") and not form.name.startswith("%SEECER-"):
            value = subst[form.name[1:]]
            assert not isinstance(value, list), form.name
            return value
        return Symbol(form.name, form.package, span)
    if isinstance(form, SList):
        items: list[Form] = []
        for item in form.items:
            if isinstance(item, Symbol) and item.name.startswith("%"):
                value = subst.get(item.name[1:])
                if isinstance(value, list):
                    items.extend(value)
                    continue
            items.append(_fill(item, subst, span))
        return SList(tuple(items), span)
    return form


def _call(name: str, *args: Form, package: str | None = None, span: Span) -> SList:
    return SList((Symbol(name, package, span), *args), span)


def _options(form: Form, known: tuple[str, ...]) -> dict[str, Form]:
    """The `(&key ...)` options of a retry macro: keyword -> form (not yet evaluated)."""
    items = slist(form, "the options list (&key ...)").items
    if len(items) % 2:
        raise error("the options list needs keyword / value pairs", form)
    out: dict[str, Form] = {}
    for key, value in zip(items[::2], items[1::2], strict=True):
        if not isinstance(key, Keyword) or key.name not in known:
            raise error(f"unknown option {key} of this CRAM macro", key)
        out[key.name] = value
    return out


@special(*_RETRIES)
def _retry_with_solutions(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`common-fail:retry-with-...-solutions`, as CRAM defines them (see the module)."""
    name = head_name(form) or ""
    known, how = _RETRIES[name]
    args = nargs(form, 3, None)
    iterator, retries, options = args[0], args[1], _options(args[2], known)
    sp = form.span
    nil = Symbol("NIL", None, sp)
    if how == "list":
        nxt: Form = _call(
            "LAZY-CAR", _call("LAZY-CDR", iterator, package="CUT", span=sp), package="CUT", span=sp
        )
        advance: Form = _call("LAZY-CDR", iterator, package="CUT", span=sp)
    elif how == "loc":
        threshold = options.get("DISTANCE-THRESHOLD")
        extra = (threshold,) if threshold is not None else ()
        nxt = _call(
            "NEXT-DIFFERENT-LOCATION-SOLUTION", iterator, *extra, package="COMMON-FAIL", span=sp
        )
        advance = Symbol("%SEECER-NEXT", None, sp)
    else:
        nxt = _call("NEXT-SOLUTION", iterator, package="DESIG", span=sp)
        advance = Symbol("%SEECER-NEXT", None, sp)
    rethrow = options.get("RETHROW-FAILURE")
    expansion = _fill(
        _template(_RETRY),
        {
            # the warning's text is computed (ros-warn is an external: nothing else)
            "WARN": options.get("ERROR-OBJECT-OR-STRING", nil),
            "RETRIES": retries,
            "NEXT": nxt,
            "ITERATOR": iterator,
            "ADVANCE": advance,
            "RESET": options.get("RESET-DESIGNATORS", nil),
            "BODY": list(args[3:]),
            "RETHROW": _call("FAIL", rethrow, span=sp) if rethrow is not None else nil,
        },
        sp,
    )
    return ex.expr(expansion, scope)


def _assigned(form: Form, out: list[str]) -> None:
    """The plain variables `setf` / `setq` / `push` / `incf` ... assign in `form`."""
    if not isinstance(form, SList) or not form.items:
        return
    head = head_name(form)
    if head == "QUOTE":
        return
    args = form.items[1:]
    targets: tuple[Form, ...] = ()
    if head in ("SETF", "SETQ", "PSETF", "PSETQ"):
        targets = args[::2]
    elif head in ("INCF", "DECF") and args:
        targets = args[:1]
    elif head in ("PUSH", "PUSHNEW") and len(args) >= 2:
        targets = args[1:2]
    elif head == "POP" and args:
        targets = args[:1]
    for t in targets:
        if isinstance(t, Symbol) and t.name not in out:
            out.append(t.name)
    for item in form.items:
        _assigned(item, out)


@special("WITH-PROJECTED-TASK-TREE")
def _with_projected_task_tree(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`proj-reasoning:with-projected-task-tree`, as CRAM defines it (see the module)."""
    args = nargs(form, 3, None)
    names = slist(args[0], "a list of designator variables").items
    for n in names:
        if not isinstance(n, Symbol):
            raise error("a designator variable must be a symbol", n)
    sp = form.span
    body = list(args[3:])
    assigned: list[str] = []
    for f in body:
        _assigned(f, assigned)
    havoc: list[Form] = [
        _call(
            "SETF",
            Symbol(v, None, sp),
            _call("%PROJECTED-VALUE", package="PROJ-REASONING", span=sp),
            span=sp,
        )
        for v in assigned
        if v in scope.vars or v in ex.globals
    ]
    best = Symbol("%SEECER-BEST", None, sp)
    bindings = SList(
        tuple(
            SList((n, _call("%PICKED-NTH", _number(i, sp), best, span=sp)), sp)
            for i, n in enumerate(names)
        ),
        sp,
    )
    expansion = _fill(
        _template(_PROJECTED),
        {
            "BODY": body,
            "HAVOC": havoc or [Symbol("NIL", None, sp)],
            "COST": args[2],
            "BINDINGS": bindings,
        },
        sp,
    )
    return ex.expr(expansion, scope)


# The i-th of the parameters a projection's cost function picked: CRAM's cost
# functions return a list of them (their contract), so on an external's value this
# is not an assumption about the plan (`seecer.symex.externals.TOTAL`).
register("%PICKED-NTH", lambda i, best: NATIVES["NTH"](i, best), 2, 2)


def _number(i: int, span: Span) -> Form:
    from seecer.cpl.forms import Number

    return Number(i, str(i), span)
