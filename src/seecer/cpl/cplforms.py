"""CRAM and CPL forms beyond Common Lisp, lowered to core nodes: the wrappers that
only run their body (`with-simulated-robot`, `top-level`, `with-tags`, ...), fact
groups read as declarations, and CPL fluents (`make-fluent`, fluent networks,
`wait-for`, `whenever`, `par` and `pursue` with monitors) as far as one sequential
run gives them a meaning."""

from __future__ import annotations

from collections.abc import Callable

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.errors import CplError, NotModelled
from seecer.cpl.forms import Form, Keyword, SList, Symbol, head_name
from seecer.cpl.lispnatives import register
from seecer.cpl.lowering import error, let, nargs, slist, symbol
from seecer.cpl.natives import NativeError, truthy
from seecer.cpl.scope import Scope
from seecer.cpl.specials import special
from seecer.cpl.values import Fluent, FluentNet

# ---------------------------------------------------------------- CRAM wrappers


@special(
    "WITH-SIMULATED-ROBOT",
    "WITH-PROJECTED-ROBOT",
    "WITH-REAL-ROBOT",
    "WITH-PROJECTION-ENVIRONMENT",
    "WITH-PROCESS-MODULES-RUNNING",
    "TOP-LEVEL",
)
def _wrapper(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """Wrappers that set up the robot or the task tree: the body runs as it is."""
    args = form.items[1:]
    if head_name(form) in _SETUP_ARGUMENT:
        args = nargs(form, 1, None)[1:]
    return ex.body(args, scope, form)


#: wrappers whose first argument configures them (process modules, environment)
_SETUP_ARGUMENT = ("WITH-PROJECTION-ENVIRONMENT", "WITH-PROCESS-MODULES-RUNNING")


@special("DEF-FACT-GROUP")
def _def_fact_group(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """A prolog fact group inside a function (CRAM's setup code): read as a declaration,
    as at top level; the prolog queries that could see it are externals."""
    nargs(form, 1, None)
    return c.NIL


@special("NAMED-TOP-LEVEL")
def _named_top_level(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    return ex.body(args[1:], scope, form)


def _untag(form: Form, tags: list[Form]) -> Form:
    """`(:tag name body...)` inside `with-tags` as `(progn body...)`."""
    if not isinstance(form, SList) or not form.items or head_name(form) == "QUOTE":
        return form
    head = form.items[0]
    if isinstance(head, Keyword) and head.name == "TAG" and len(form.items) >= 2:
        tags.append(form.items[1])
        body = tuple(_untag(f, tags) for f in form.items[2:])
        return SList((Symbol("PROGN", None, form.span), *body), form.span)
    return SList(tuple(_untag(f, tags) for f in form.items), form.span)


@special("WITH-TAGS")
def _with_tags(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`cpl:with-tags`: `(:tag name body...)` runs its body; the names are bound (NIL:
    seecer has no task objects to suspend or inspect)."""
    tags: list[Form] = []
    body = tuple(_untag(f, tags) for f in form.items[1:])
    inner = scope
    bindings = []
    for tag in tags:
        core, inner = ex.bind(inner, symbol(tag, "a tag name"))
        bindings.append((core, c.NIL))
    return let(bindings, ex.body(body, inner, form), form.span)


# ---------------------------------------------------------------- CPL fluents


def _make_fluent(*options: object) -> Fluent:
    opts = dict(zip(options[::2], options[1::2], strict=False))
    for key in opts:
        if key not in (Keyword("NAME"), Keyword("VALUE"), Keyword("ALLOW-TRACING")):
            raise NativeError(f"unknown keyword argument {key}")
    return Fluent(opts.get(Keyword("NAME")), opts.get(Keyword("VALUE")))


def _fluent_value(x: object) -> object:
    """`value` of a cell or a plain value (a network's is computed by the interpreter)."""
    return x.value if isinstance(x, Fluent) else x


def _set_fluent_value(value: object, f: object) -> object:
    if not isinstance(f, Fluent):
        raise NativeError(f"(SETF VALUE) of a non-fluent {f!r}")
    f.value = value
    return value


def _wait_for(value: object, *options: object) -> object:
    if not truthy(value):
        raise NativeError(
            "the fluent is false: waiting would block forever in a sequential run (not supported)"
        )
    return True


def _fluent_net(fn: object, *args: object) -> FluentNet:
    return FluentNet(fn, args)


def _fl_apply(fn: object, *args: object) -> FluentNet:
    if not args:
        raise NativeError("FL-APPLY needs a list of arguments")
    last = args[-1]
    if last is not None and not isinstance(last, tuple):
        raise NativeError(f"FL-APPLY: the last argument {last!r} is not a list")
    return FluentNet(fn, (*args[:-1], *(last or ())))


def _fl_and(*values: object) -> object:
    if not values:
        return True
    return values[-1] if all(truthy(v) for v in values) else None


def _fl_or(*values: object) -> object:
    return next((v for v in values if truthy(v)), None)


def _wait_forever(what: object) -> object:
    raise NotModelled(f"{what} never returns: the run would wait here forever", None)


register("MAKE-FLUENT", _make_fluent, 0, None, frozenset())
register("VALUE", _fluent_value, 1, 1)  # an external's value read: a fresh one each time
register("%SETF-VALUE", _set_fluent_value, 2, 2, frozenset({1}))
register("WAIT-FOR", _wait_for, 1, 3)
register("%FLUENT-NET", _fluent_net, 1, None, frozenset())  # symbolic arguments kept
register("%FL-APPLY", _fl_apply, 1, None, frozenset())
register("%FL-AND", _fl_and, 0, None)
register("%FL-OR", _fl_or, 0, None)
register("%WAIT-FOREVER", _wait_forever, 1, 1)


@special("WAIT-FOR")
def _wait_for_form(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(wait-for fluent)`: returns at once when the fluent is true; when it is false
    nothing in a sequential run could make it true, so that is a run-time error.  An
    external's value may become true (another thread changes it): the wait ends then.
    As a child of `pursue` it is a monitor (`c.Monitored`)."""
    args = nargs(form, 1, 3)
    sp = form.span
    value = c.Call("VALUE", (ex.expr(args[0], scope),), sp)
    return c.Call("WAIT-FOR", (value, *ex.exprs(args[1:], scope)), sp)


#: fluent network operators -> the function of the arguments' values they apply
_NETS = {
    "FL-AND": "%FL-AND",
    "FL-OR": "%FL-OR",
    "FL-NOT": "NOT",
    "FL<": "<",
    "FL>": ">",
    "FL=": "=",
    "FL+": "+",
    "FL-": "-",
    "FL*": "*",
    "FL/": "/",
    "FL-EQ": "EQ",
    "FL-EQL": "EQL",
    "FL-MEMBER": "MEMBER",
    "PULSED": "IDENTITY",
    "FL-PULSED": "IDENTITY",
}


@special("FL-FUNCALL", "FL-APPLY", *_NETS)
def _fluent_network(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(fl-funcall fn args...)` and the `fl-...` operators: a fluent network, whose value
    is computed each time it is read.  `pulsed` is read as its fluent's value (a pulse
    is seen where the fluent is read as true)."""
    name = head_name(form)
    sp = form.span
    if name in ("FL-FUNCALL", "FL-APPLY"):
        args = nargs(form, 1, None)
        native = "%FLUENT-NET" if name == "FL-FUNCALL" else "%FL-APPLY"
        return c.Call(native, ex.exprs(args, scope), sp)
    args = nargs(form, 1, 1 if name in ("FL-NOT", "PULSED", "FL-PULSED") else None)
    if name in ("PULSED", "FL-PULSED"):
        args = args[:1]
    fn = c.FunctionRef(_NETS[name or ""], sp)
    return c.Call("%FLUENT-NET", (fn, *ex.exprs(args, scope)), sp)


def _monitor(ex: ExpansionContext, form: Form, scope: Scope) -> c.Monitor | None:
    """A `whenever` / `wait-for` child of `pursue` / `par` as a monitor, else None."""
    name = head_name(form)
    if name == "WAIT-FOR" and isinstance(form, SList):
        args = nargs(form, 1, 3)
        return c.Monitor("until", ex.expr(args[0], scope), None, form.span)
    if name == "WHENEVER" and isinstance(form, SList):
        args = nargs(form, 1, None)
        spec = slist(args[0], "(fluent &key wait-status)").items
        if not spec:
            raise error("WHENEVER needs (fluent ...)", args[0])
        body = ex.body(args[1:], scope.with_block(None), form)
        return c.Monitor("whenever", ex.expr(spec[0], scope), c.Block(None, body), form.span)
    return None


def monitored(
    ex: ExpansionContext, form: SList, scope: Scope, plain: Callable[[tuple[c.Expr, ...]], c.Expr]
) -> c.Expr:
    """`pursue` / `par` (`plain` builds it from its other children) with its `whenever`
    children, and a pursue's `wait-for` children, as monitors of the others (a par
    waits for all its children: there a wait-for is one of them, run in its turn)."""
    children = form.items[1:]
    kinds = {head_name(f) for f in children}
    par = head_name(form) == "PAR"
    if "WHENEVER" not in kinds and (par or "WAIT-FOR" not in kinds or kinds <= {"WAIT-FOR"}):
        return plain(ex.exprs(children, scope))  # no monitor, or nothing else to watch
    monitors: list[c.Monitor] = []
    others: list[c.Expr] = []
    for child in children:
        m = None if par and head_name(child) == "WAIT-FOR" else _monitor(ex, child, scope)
        if m is not None:
            monitors.append(m)
        else:
            others.append(ex.expr(child, scope))
    sp = form.span
    body = plain(tuple(others)) if others else c.NIL
    if par or not others:  # a whenever never ends: nor does the par
        body = c.Seq((body, c.Call("%WAIT-FOREVER", (c.Const(head_name(form), sp),), sp)), sp)
    return c.Monitored(tuple(monitors), body, sp)


@special("PAR")
def _par(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return monitored(ex, form, scope, lambda kids: c.Par(kids, form.span))


@special("PURSUE")
def _pursue(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`pursue`: its whenever / wait-for children watch the others; of those, only the
    first runs (it finishes first when run sequentially), which a warning says when
    there are several: the performs of the others are not explored."""
    others = [f for f in form.items[1:] if head_name(f) not in ("WHENEVER", "WAIT-FOR")]
    if len(others) > 1:
        ex.lang.warnings.append(
            CplError(
                f"PURSUE with {len(others)} children that are not whenever / wait-for: seecer"
                " runs the first only (it finishes first when run sequentially); what the"
                " others do is not explored",
                form.span,
            )
        )
    return monitored(ex, form, scope, lambda kids: c.Pursue(kids, form.span))


@special("WHENEVER")
def _whenever(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(whenever (fluent) body...)` on its own: its body may run any number of times,
    then the run waits forever (verdict Unknown there), as no other code runs."""
    monitor = _monitor(ex, form, scope)
    assert monitor is not None
    sp = form.span
    body = c.Call("%WAIT-FOREVER", (c.Const("WHENEVER", sp),), sp)
    return c.Monitored((monitor,), body, sp)


@special(
    "FL-VALUE-CHANGED",
    "WITH-TASK-SUSPENDED",
    "SUSPEND-PROTECTED",
)
def _concurrent(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    name = head_name(form)
    raise error(
        f"{name} is not supported: it needs fluents that change while the plan runs,"
        " and seecer runs a plan sequentially",
        form,
    )
