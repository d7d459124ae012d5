"""Special forms and macros of the surface language, each lowered to core nodes.

`SPECIALS` maps an upper-case head name (package prefix ignored) to its expander.
"""

from __future__ import annotations

from collections.abc import Callable

from seecer.cpl import core as c
from seecer.cpl import lambdalist
from seecer.cpl.builtins import BUILTINS
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import (
    QUASIQUOTE,
    UNQUOTE,
    UNQUOTE_SPLICING,
    Form,
    SList,
    String,
    Symbol,
    head_name,
    show,
)
from seecer.cpl.lowering import and_, datum, error, let, nargs, seq, slist, symbol
from seecer.cpl.scope import Scope
from seecer.cpl.toplevel import TOP_LEVEL_ONLY
from seecer.cpl.values import condition_type

Special = Callable[[ExpansionContext, SList, Scope], c.Expr]
SPECIALS: dict[str, Special] = {}


def special(*names: str) -> Callable[[Special], Special]:
    """Register an expander under the given head names."""

    def register(fn: Special) -> Special:
        for name in names:
            SPECIALS[name] = fn
        return fn

    return register


def _body(ex: ExpansionContext, forms: tuple[Form, ...], scope: Scope, where: Form) -> c.Expr:
    return ex.body(forms, scope, where)


# ---------------------------------------------------------------- quoting


@special("QUOTE")
def _quote(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    return c.Const(datum(arg), form.span)


@special(QUASIQUOTE)
def _quasiquote(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    return _qq(ex, arg, scope)


def _has_unquote(form: Form) -> bool:
    return isinstance(form, SList) and (
        head_name(form) in (UNQUOTE, UNQUOTE_SPLICING, QUASIQUOTE)
        or any(_has_unquote(item) for item in form.items)
    )


def _qq(ex: ExpansionContext, form: Form, scope: Scope) -> c.Expr:
    """Backquote lowered to LIST / APPEND calls."""
    if not _has_unquote(form):
        return c.Const(datum(form), form.span)
    assert isinstance(form, SList)
    head = head_name(form)
    if head == UNQUOTE:
        (arg,) = nargs(form, 1, 1)
        return ex.expr(arg, scope)
    if head == UNQUOTE_SPLICING:
        raise error("',@' is not inside a list", form)
    if head == QUASIQUOTE:
        raise error("nested backquote is not supported", form)
    if form.tail is not None:
        raise error("a dotted list with ',' inside a backquote is not supported", form)
    segments: list[c.Expr] = []
    group: list[c.Expr] = []
    for item in form.items:
        if head_name(item) == UNQUOTE_SPLICING:
            assert isinstance(item, SList)
            (arg,) = nargs(item, 1, 1)
            if group:
                segments.append(c.Call("LIST", tuple(group), form.span))
                group = []
            segments.append(ex.expr(arg, scope))
        else:
            group.append(_qq(ex, item, scope))
    if group:
        segments.append(c.Call("LIST", tuple(group), form.span))
    if len(segments) == 1 and isinstance(segments[0], c.Call) and segments[0].fn == "LIST":
        return segments[0]
    return c.Call("APPEND", tuple(segments), form.span)


@special(UNQUOTE, UNQUOTE_SPLICING)
def _comma(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    raise error("comma is not inside a backquote", form)


@special("FUNCTION")
def _function(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    if head_name(arg) == "LAMBDA":
        return ex.expr(arg, scope)
    name = symbol(arg, "a function name")
    if name.name in scope.functions:
        return c.VarRef(scope.functions[name.name], form.span)
    if name.name not in ex.functions and name.name not in BUILTINS:
        ex.unknown_function(name, arg)
    return c.FunctionRef(name.name, form.span)


# ---------------------------------------------------------------- control


@special("IF")
def _if(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, 3)
    else_ = ex.expr(args[2], scope) if len(args) == 3 else c.NIL
    return c.If(ex.expr(args[0], scope), ex.expr(args[1], scope), else_, form.span)


@special("WHEN", "UNLESS")
def _when(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    test = ex.expr(args[0], scope)
    body = _body(ex, args[1:], scope, form)
    if head_name(form) == "WHEN":
        return c.If(test, body, c.NIL, form.span)
    return c.If(test, c.NIL, body, form.span)


@special("COND")
def _cond(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    result: c.Expr = c.NIL
    for clause in reversed(form.items[1:]):
        items = slist(clause, "a cond clause (test form...)").items
        if not items:
            raise error("empty cond clause", clause)
        test = ex.expr(items[0], scope)
        if len(items) == 1:
            tmp = ex.fresh("COND")
            ref = c.VarRef(tmp, clause.span)
            result = c.Let(((tmp, test),), c.If(ref, ref, result, clause.span), clause.span)
        elif isinstance(test, c.Const) and test.value is True:
            result = _body(ex, items[1:], scope, clause)
        else:
            result = c.If(test, _body(ex, items[1:], scope, clause), result, clause.span)
    return result


@special("CASE", "ECASE")
def _case(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    tmp = ex.fresh("KEY")
    key = c.VarRef(tmp, form.span)
    clauses = args[1:]
    result: c.Expr = c.NIL
    if head_name(form) == "ECASE":
        result = c.Fail(c.Const(Symbol("CASE-FAILURE"), form.span), (key,), form.span)
    for i, clause in enumerate(reversed(clauses)):
        items = slist(clause, "a case clause (keys form...)").items
        if not items:
            raise error("empty case clause", clause)
        keys, body = items[0], _body(ex, items[1:], scope, clause)
        if isinstance(keys, Symbol) and keys.name in ("OTHERWISE", "T"):
            if i != 0 or head_name(form) == "ECASE":
                raise error(f"{keys.name} clause must be the last clause of CASE", clause)
            result = body
            continue
        values = keys.items if isinstance(keys, SList) else (keys,)
        tests = [c.Call("EQL", (key, c.Const(datum(k), k.span)), k.span) for k in values]
        test = _or_tests(tests, clause)
        result = c.If(test, body, result, clause.span)
    return c.Let(((tmp, ex.expr(args[0], scope)),), result, form.span)


def _or_tests(tests: list[c.Expr], where: Form) -> c.Expr:
    """Disjunction of boolean tests (T / NIL values only)."""
    if not tests:
        return c.NIL
    result = tests[-1]
    for test in reversed(tests[:-1]):
        result = c.If(test, c.Const(True, where.span), result, where.span)
    return result


@special("AND")
def _and(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return and_([ex.expr(a, scope) for a in form.items[1:]], form.span)


@special("OR")
def _or(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = form.items[1:]
    if not args:
        return c.Const(None, form.span)
    result = ex.expr(args[-1], scope)
    for arg in reversed(args[:-1]):
        tmp = ex.fresh("OR")
        ref = c.VarRef(tmp, arg.span)
        result = c.Let(((tmp, ex.expr(arg, scope)),), c.If(ref, ref, result, arg.span), arg.span)
    return result


@special("PROGN")
def _progn(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return _body(ex, form.items[1:], scope, form)


@special("BLOCK")
def _block(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    name = None if _is_nil(args[0]) else symbol(args[0], "a block name").name
    inner = scope.with_block(name)
    return c.Block(name, _body(ex, args[1:], inner, form), form.span)


@special("RETURN")
def _return(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 0, 1)
    return _return_to(ex, None, args, scope, form)


@special("RETURN-FROM")
def _return_from(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, 2)
    name = None if _is_nil(args[0]) else symbol(args[0], "a block name").name
    return _return_to(ex, name, args[1:], scope, form)


def _return_to(
    ex: ExpansionContext, name: str | None, args: tuple[Form, ...], scope: Scope, form: SList
) -> c.Expr:
    if name not in scope.blocks:
        what = "RETURN outside a loop or block NIL" if name is None else f"no block {name}"
        raise error(f"{what}: {show(form)}", form)
    value = ex.expr(args[0], scope) if args else c.NIL
    return c.ReturnFrom(name, value, form.span)


def _is_nil(form: Form) -> bool:
    return isinstance(form, Symbol) and form.name == "NIL"


# ---------------------------------------------------------------- variables


def _bindings(form: Form) -> list[tuple[Form, Form | None]]:
    """`((a 1) (b) c)` as (name form, init form or None) pairs."""
    if _is_nil(form):
        return []
    pairs: list[tuple[Form, Form | None]] = []
    for item in slist(form, "a binding list").items:
        if isinstance(item, SList):
            if not 1 <= len(item.items) <= 2:
                raise error(f"malformed binding {show(item)}", item)
            pairs.append((item.items[0], item.items[1] if len(item.items) == 2 else None))
        else:
            pairs.append((item, None))
    return pairs


@special("LET", "LET*")
def _let(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    parallel = head_name(form) == "LET"
    inner = scope
    bindings: list[tuple[str, c.Expr]] = []
    seen: set[str] = set()
    for name, init in _bindings(args[0]):
        value = ex.expr(init, scope if parallel else inner) if init is not None else c.NIL
        sym = symbol(name, "a variable name")
        if parallel and sym.name in seen:
            raise error(f"variable {sym.name} is bound twice in LET", name)
        seen.add(sym.name)
        core, inner = ex.bind(inner, sym)
        bindings.append((core, value))
    body = _body(ex, args[1:], inner, form)
    return let(bindings, body, form.span) if bindings else body


# ---------------------------------------------------------------- functions


@special("LAMBDA")
def _lambda(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    params, inner, prologue = lambdalist.lower(ex, ex.lambda_list(args[0]), scope, "LAMBDA")
    return c.Lambda(params, let(prologue, _body(ex, args[1:], inner, form), form.span), form.span)


@special("FUNCALL")
def _funcall(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    fn, rest = args[0], args[1:]
    if head_name(fn) == "FUNCTION" and isinstance(fn, SList) and len(fn.items) == 2:
        name = fn.items[1]
        if isinstance(name, Symbol) and name.name not in scope.functions:
            return ex.call(name, rest, scope, form)
    return c.Call(ex.expr(fn, scope), ex.exprs(rest, scope), form.span)


@special("MAPCAR")
def _mapcar(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """Lowered to a loop that conses onto an accumulator, then REVERSE."""
    args = nargs(form, 2, None)
    fn, lists = args[0], args[1:]
    sp = form.span
    bindings: list[tuple[str, c.Expr]] = []
    apply: Callable[[tuple[c.Expr, ...]], c.Expr]
    if head_name(fn) == "LAMBDA":
        assert isinstance(fn, SList)
        lam = _lambda(ex, fn, scope)
        assert isinstance(lam, c.Lambda)
        if lam.params.optional or lam.params.rest or len(lam.params.required) != len(lists):
            raise error(f"lambda must take exactly {len(lists)} arguments here", fn)
        lam_params = lam.params

        def apply(cars: tuple[c.Expr, ...]) -> c.Expr:
            return c.Let(tuple(zip(lam_params.required, cars, strict=True)), lam.body, sp)

    elif (
        head_name(fn) == "FUNCTION"
        and isinstance(fn, SList)
        and isinstance(fn.items[-1], Symbol)
        and fn.items[-1].name not in scope.functions
    ):
        name = fn.items[-1]
        assert isinstance(name, Symbol)
        ex.check_arity(name, len(lists), form)

        def apply(cars: tuple[c.Expr, ...]) -> c.Expr:
            return c.Call(name.name, cars, sp)

    else:
        ftmp = ex.fresh("FN")
        bindings.append((ftmp, ex.expr(fn, scope)))

        def apply(cars: tuple[c.Expr, ...]) -> c.Expr:
            return c.Call(c.VarRef(ftmp, sp), cars, sp)

    temps = []
    for lst in lists:
        tmp = ex.fresh("LIST")
        bindings.append((tmp, ex.expr(lst, scope)))
        temps.append(tmp)
    acc = ex.fresh("ACC")
    bindings.append((acc, c.NIL))
    refs = [c.VarRef(t, sp) for t in temps]
    cars = tuple(c.Call("CAR", (r,), sp) for r in refs)
    body = c.SetVar(acc, c.Call("CONS", (apply(cars), c.VarRef(acc, sp)), sp), sp)
    pairs = zip(temps, refs, strict=True)
    step = seq([c.SetVar(t, c.Call("CDR", (r,), sp), sp) for t, r in pairs], sp)
    loop = c.Loop(and_(refs, sp), body, step, sp)
    result = c.Call("REVERSE", (c.VarRef(acc, sp),), sp)
    return c.Let(tuple(bindings), c.Seq((loop, result), sp), sp)


# ---------------------------------------------------------------- iteration


@special("DOLIST")
def _dolist(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    spec = slist(args[0], "(var list [result])").items
    if not 2 <= len(spec) <= 3:
        raise error("DOLIST needs (var list [result])", args[0])
    sp = form.span
    tmp = ex.fresh("LIST")
    ref = c.VarRef(tmp, sp)
    lst = ex.expr(spec[1], scope)
    var, inner = ex.bind(scope, spec[0])
    inner = inner.with_block(None)
    body = _body(ex, args[1:], inner, form)
    step = c.Seq(
        (
            c.SetVar(tmp, c.Call("CDR", (ref,), sp), sp),
            c.SetVar(var, c.Call("CAR", (ref,), sp), sp),
        ),
        sp,
    )
    result = ex.expr(spec[2], inner) if len(spec) == 3 else c.NIL
    bindings = ((tmp, lst), (var, c.Call("CAR", (ref,), sp)))
    loop = c.Loop(ref, body, step, sp)
    return c.Block(None, c.Let(bindings, c.Seq((loop, result), sp), sp), sp)


@special("DOTIMES")
def _dotimes(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    spec = slist(args[0], "(var count [result])").items
    if not 2 <= len(spec) <= 3:
        raise error("DOTIMES needs (var count [result])", args[0])
    sp = form.span
    bindings: list[tuple[str, c.Expr]] = []
    count = ex.expr(spec[1], scope)
    if not isinstance(count, c.Const):
        tmp = ex.fresh("COUNT")
        bindings.append((tmp, count))
        count = c.VarRef(tmp, sp)
    var, inner = ex.bind(scope, spec[0])
    bindings.append((var, c.Const(0, sp)))
    inner = inner.with_block(None)
    ref = c.VarRef(var, sp)
    test = c.Call("<", (ref, count), sp)
    step = c.SetVar(var, c.Call("1+", (ref,), sp), sp)
    loop = c.Loop(test, _body(ex, args[1:], inner, form), step, sp)
    result = ex.expr(spec[2], inner) if len(spec) == 3 else c.NIL
    return c.Block(None, c.Let(tuple(bindings), c.Seq((loop, result), sp), sp), sp)


@special("LOOP")
def _loop(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    from seecer.cpl.loopmacro import expand_loop

    return expand_loop(ex, form, scope)


# ---------------------------------------------------------------- plans


@special("PERFORM")
def _perform(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    return c.Perform(ex.expr(arg, scope), form.span)


def _children(ex: ExpansionContext, form: SList, scope: Scope) -> tuple[c.Expr, ...]:
    return ex.exprs(form.items[1:], scope)


# `par` and `pursue` are in cplforms.py (their whenever / wait-for children).


@special("SEQ")
def _seqplan(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return c.SeqPlan(_children(ex, form, scope), form.span)


@special("TRY-IN-ORDER")
def _try_in_order(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return c.TryInOrder(_children(ex, form, scope), form.span)


@special("WITH-FAILURE-HANDLING")
def _wfh(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    inner = scope.with_block(None)
    clauses: list[c.Handler] = []
    clause_forms = () if _is_nil(args[0]) else slist(args[0], "a list of clauses").items
    for clause in clause_forms:
        items = slist(clause, "a clause (condition-type (var) body...)").items
        if len(items) < 2:
            raise error("failure clause must be (condition-type (var) body...)", clause)
        ctype = condition_type(items[0])
        lambda_list = () if _is_nil(items[1]) else slist(items[1], "(var)").items
        if len(lambda_list) > 1:
            raise error("failure clause takes one variable", items[1])
        hscope = inner.handler()
        var = None
        if lambda_list:
            var, hscope = ex.bind(hscope, lambda_list[0])
        body = _body(ex, items[2:], hscope, clause)
        clauses.append(c.Handler(ctype, var, body, clause.span))
    body = _body(ex, args[1:], inner, form)
    return c.Block(None, c.WithFailureHandling(tuple(clauses), body, form.span), form.span)


@special("RETRY")
def _retry(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    nargs(form, 0, 0)
    if not scope.in_handler:
        raise error("RETRY outside a WITH-FAILURE-HANDLING clause", form)
    return c.Retry(form.span)


@special("WITH-RETRY-COUNTERS")
def _with_retry_counters(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """Counters become variables: `((tries 3)) body` is a Let of a fresh variable."""
    args = nargs(form, 1, None)
    bindings: list[tuple[str, c.Expr]] = []
    inner = scope
    for name, init in _bindings(args[0]):
        sym = symbol(name, "a counter name")
        if init is None:
            raise error(f"retry counter {sym.name} needs a count", name)
        core = ex.fresh(sym.name)
        bindings.append((core, ex.expr(init, scope)))
        inner = inner.with_counter(sym.name, core)
    return let(bindings, _body(ex, args[1:], inner, form), form.span)


@special("DO-RETRY")
def _do_retry(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(do-retry counter body...)`: if the counter is positive, decrement it and run body."""
    args = nargs(form, 1, None)
    sym = symbol(args[0], "a retry counter")
    if sym.name not in scope.counters:
        raise error(f"unknown retry counter {sym.name}", sym)
    core = scope.counters[sym.name]
    sp = form.span
    ref = c.VarRef(core, sp)
    dec = c.SetVar(core, c.Call("1-", (ref,), sp), sp)
    test = c.Call(">", (ref, c.Const(0, sp)), sp)
    return c.If(test, c.Seq((dec, _body(ex, args[1:], scope, form)), sp), c.NIL, sp)


@special("FAIL")
def _fail(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = form.items[1:]
    condition = ex.expr(args[0], scope) if args else c.NIL
    return c.Fail(condition, ex.exprs(args[1:], scope), form.span)


@special("PRINT")
def _print(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    return c.Print("print", (ex.expr(arg, scope),), False, form.span)


@special("FORMAT")
def _format(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    dest = args[0]
    if not isinstance(dest, Symbol) or dest.name not in ("T", "NIL"):
        raise error(f"FORMAT destination must be T or NIL, got {show(dest)}", dest)
    if not isinstance(args[1], String):
        raise error("FORMAT control must be a string literal", args[1])
    return c.Print("format", ex.exprs(args[1:], scope), dest.name == "NIL", form.span)


# ---------------------------------------------------------------- misplaced


@special(*TOP_LEVEL_ONLY)
def _toplevel_only(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    raise error(f"{head_name(form)} is only allowed at top level", form)


@special("DECLARE")
def _declare(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    raise error("DECLARE is only allowed at the start of a body", form)
