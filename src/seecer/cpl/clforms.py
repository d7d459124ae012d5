"""Common Lisp special forms and macros beyond `specials.py`, lowered to core nodes.

Local functions (`flet`, `labels`), multiple values, `destructuring-bind`,
`prog1`/`prog2`, `unwind-protect`, conditions (`handler-case`, `ignore-errors`,
`error`, `assert`, `check-type`), `typecase`, `apply`, output to streams. The CRAM
wrappers and CPL fluents are in `cplforms.py`.

Conditions: `error`, `assert`, `check-type` and `cpl:fail` signal a condition that
`handler-case` and `with-failure-handling` catch by type.  An error a builtin raises
on bad arguments (`(car 5)`) stays a run-time error of the plan; no handler sees it.
"""

from __future__ import annotations

from seecer.cpl import core as c
from seecer.cpl import designators, lambdalist
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, SList, String, Symbol, head_name, show
from seecer.cpl.lowering import datum, error, let, nargs, slist, symbol
from seecer.cpl.scope import Scope
from seecer.cpl.specials import SPECIALS, Special, special
from seecer.cpl.values import condition_type


def _body(ex: ExpansionContext, forms: tuple[Form, ...], scope: Scope, where: Form) -> c.Expr:
    return ex.body(forms, scope, where)


def _is_nil(form: Form) -> bool:
    return isinstance(form, Symbol) and form.name == "NIL"


# ---------------------------------------------------------------- local functions


def _local_function(
    ex: ExpansionContext, definition: Form, scope: Scope, body_scope: Scope
) -> tuple[str, c.Lambda]:
    items = slist(definition, "a local function (name lambda-list body...)").items
    if len(items) < 2:
        raise error("a local function needs a name and a lambda list", definition)
    name = symbol(items[0], "a function name").name
    ll = lambdalist.parse(items[1], "function")
    inner = body_scope.with_block(name)
    params, inner, prologue = lambdalist.lower(ex, ll, inner, name)
    body_forms = items[2:]
    if len(body_forms) > 1 and isinstance(body_forms[0], String):
        body_forms = body_forms[1:]
    body = c.Block(name, let(prologue, _body(ex, body_forms, inner, definition), definition.span))
    return name, c.Lambda(params, body, definition.span)


@special("FLET", "LABELS")
def _flet(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    definitions = () if _is_nil(args[0]) else slist(args[0], "a list of local functions").items
    recursive = head_name(form) == "LABELS"
    names: list[tuple[str, str]] = []
    inner = scope
    for d in definitions:
        name = symbol(slist(d, "a local function").items[0], "a function name").name
        core = ex.fresh(f"FN-{name}")
        names.append((name, core))
        inner = inner.with_function(name, core)
    sp = form.span
    lambdas = []
    for d, (_, core) in zip(definitions, names, strict=True):
        _, lam = _local_function(ex, d, scope, inner if recursive else scope)
        ex.lang.local_params[core] = lam.params
        lambdas.append((core, lam))
    body = _body(ex, args[1:], inner, form)
    if not recursive:
        return let(lambdas, body, sp)
    sets = [c.SetVar(core, lam, sp) for core, lam in lambdas]
    return let([(core, c.NIL) for core, _ in lambdas], c.Seq((*sets, body), sp), sp)


# ---------------------------------------------------------------- values, binding


@special("VALUES")
def _values(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return c.Values(c.Call("LIST", ex.exprs(form.items[1:], scope), form.span), form.span)


@special("VALUES-LIST")
def _values_list(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    return c.Values(ex.expr(arg, scope), form.span)


@special("MULTIPLE-VALUE-LIST")
def _mv_list(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (arg,) = nargs(form, 1, 1)
    return c.MultipleValueList(ex.expr(arg, scope), form.span)


@special("NTH-VALUE")
def _nth_value(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    n, arg = nargs(form, 2, 2)
    values = c.MultipleValueList(ex.expr(arg, scope), form.span)
    index = ex.expr(n, scope)
    if isinstance(index, c.Const) and isinstance(index.value, int) and index.value >= 0:
        return _nth(index.value, values, form)
    return c.Call("NTH", (index, values), form.span)


def _nth(i: int, value: c.Expr, where: Form) -> c.Expr:
    """`(nth i value)` as CAR of CDRs (list functions the symbolic interpreter passes
    symbolic elements through)."""
    for _ in range(i):
        value = c.Call("CDR", (value,), where.span)
    return c.Call("CAR", (value,), where.span)


@special("MULTIPLE-VALUE-BIND")
def _mv_bind(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    names = () if _is_nil(args[0]) else slist(args[0], "a list of variables").items
    sp = form.span
    tmp = ex.fresh("VALUES")
    bindings: list[tuple[str, c.Expr]] = [(tmp, c.MultipleValueList(ex.expr(args[1], scope), sp))]
    inner = scope
    for i, name in enumerate(names):
        core, inner = ex.bind(inner, symbol(name, "a variable name"))
        bindings.append((core, _nth(i, c.VarRef(tmp, sp), form)))
    return c.Let(tuple(bindings), _body(ex, args[2:], inner, form), sp)


@special("MULTIPLE-VALUE-CALL")
def _mv_call(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    sp = form.span
    lists = tuple(c.MultipleValueList(ex.expr(a, scope), sp) for a in args[1:])
    return c.Apply(_function_value(ex, args[0], scope), (c.Call("APPEND", lists, sp),), sp)


@special("MULTIPLE-VALUE-PROG1")
def _mv_prog1(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    sp = form.span
    tmp = ex.fresh("VALUES")
    rest = [ex.expr(a, scope) for a in args[1:]]
    body = c.Seq((*rest, c.Values(c.VarRef(tmp, sp), sp)), sp)
    return c.Let(((tmp, c.MultipleValueList(ex.expr(args[0], scope), sp)),), body, sp)


@special("PROG1")
def _prog1(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    return _first_of(ex, args[0], args[1:], scope, form)


@special("PROG2")
def _prog2(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    second = _first_of(ex, args[1], args[2:], scope, form)
    return c.Seq((ex.expr(args[0], scope), second), form.span)


def _first_of(
    ex: ExpansionContext, first: Form, rest: tuple[Form, ...], scope: Scope, form: SList
) -> c.Expr:
    sp = form.span
    tmp = ex.fresh("PROG1")
    body = c.Seq((*(ex.expr(a, scope) for a in rest), c.VarRef(tmp, sp)), sp)
    return c.Let(((tmp, ex.expr(first, scope)),), body, sp)


@special("DESTRUCTURING-BIND")
def _destructuring_bind(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    ll = lambdalist.parse(args[0], "destructuring")
    tmp = ex.fresh("LIST")
    bindings: list[tuple[str, c.Expr]] = [(tmp, ex.expr(args[1], scope))]
    inner = lambdalist.destructure(ex, ll, tmp, scope, "DESTRUCTURING-BIND", bindings)
    return c.Let(tuple(bindings), _body(ex, args[2:], inner, form), form.span)


@special("APPLY")
def _apply(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    fn = _function_value(ex, args[0], scope)
    return c.Apply(fn, ex.exprs(args[1:], scope), form.span)


def _function_value(ex: ExpansionContext, form: Form, scope: Scope) -> c.Expr:
    """A function argument; `'name` of a known function means `#'name`."""
    if head_name(form) == "QUOTE" and isinstance(form, SList) and len(form.items) == 2:
        name = form.items[1]
        if isinstance(name, Symbol) and name.name not in ("T", "NIL"):
            return SPECIALS["FUNCTION"](ex, SList((Symbol("FUNCTION"), name), form.span), scope)
    return ex.expr(form, scope)


@special("THE")
def _the(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(the type form)`, or CRAM's `(desig:the kind property...)`."""
    if designators.is_designator_form(form):
        return designators.designator(ex, form, scope)
    _, value = nargs(form, 2, 2)
    return ex.expr(value, scope)


@special("LOCALLY")
def _locally(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    return _body(ex, form.items[1:], scope, form)


@special("UNWIND-PROTECT")
def _unwind_protect(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    cleanup = _body(ex, args[1:], scope, form)
    return c.UnwindProtect(ex.expr(args[0], scope), cleanup, form.span)


# ---------------------------------------------------------------- conditions


@special("HANDLER-CASE")
def _handler_case(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """Run the form; the first clause whose type matches a signalled condition runs
    after unwinding (outside any handler), with the condition bound to its variable."""
    args = nargs(form, 1, None)
    sp = form.span
    out, inner_block = ex.fresh("HANDLER-CASE"), ex.fresh("HANDLED")
    index, condition = ex.fresh("CLAUSE"), ex.fresh("CONDITION")
    handlers: list[c.Handler] = []
    dispatch: c.Expr = c.NIL
    no_error: SList | None = None
    clauses: list[tuple[int, SList]] = []
    for clause in args[1:]:
        items = slist(clause, "a clause (type (var) body...)").items
        if len(items) < 2:
            raise error("handler-case clause must be (type (var) body...)", clause)
        if isinstance(items[0], Keyword) and items[0].name == "NO-ERROR":
            no_error = SList((Symbol("LAMBDA", None, clause.span), *items[1:]), clause.span)
            continue
        clauses.append((len(clauses), clause))
    for i, clause in reversed(clauses):
        ctype = condition_type(clause.items[0])
        names = () if _is_nil(clause.items[1]) else slist(clause.items[1], "(var)").items
        if len(names) > 1:
            raise error("handler-case clause takes one variable", clause.items[1])
        cs = clause.span
        hvar = ex.fresh("C")
        record = c.Seq(
            (
                c.SetVar(index, c.Const(i, cs), cs),
                c.SetVar(condition, c.VarRef(hvar, cs), cs),
                c.ReturnFrom(inner_block, c.NIL, cs),
            ),
            cs,
        )
        handlers.insert(0, c.Handler(ctype, hvar, record, cs))
        body_scope = scope
        bindings: list[tuple[str, c.Expr]] = []
        if names:
            core, body_scope = ex.bind(scope, names[0])
            bindings.append((core, c.VarRef(condition, cs)))
        body = let(bindings, _body(ex, clause.items[2:], body_scope, clause), cs)
        test = c.Call("EQL", (c.VarRef(index, cs), c.Const(i, cs)), cs)
        dispatch = c.If(test, body, dispatch, cs)
    protected = ex.expr(args[0], scope)
    if no_error is not None:
        values = ex.fresh("VALUES")
        success = c.Apply(ex.expr(no_error, scope), (c.VarRef(values, sp),), sp)
        guarded = c.WithFailureHandling(tuple(handlers), c.MultipleValueList(protected, sp), sp)
        leave: c.Expr = c.Let(((values, guarded),), c.ReturnFrom(out, success, sp), sp)
    else:
        leave = c.ReturnFrom(out, c.WithFailureHandling(tuple(handlers), protected, sp), sp)
    inner = c.Block(inner_block, leave, sp)
    state = ((index, c.NIL), (condition, c.NIL))
    return c.Block(out, c.Let(state, c.Seq((inner, dispatch), sp), sp), sp)


@special("HANDLER-BIND")
def _handler_bind(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(handler-bind ((type handler)...) body...)`: the handlers (functions, evaluated
    first) are called with a condition of their type, in order; one that returns
    normally declines and the condition goes on to outer handlers.  As seecer's
    `with-failure-handling`, a handler runs where the handler-bind is, once the code
    between has been left (its `unwind-protect` cleanups run first)."""
    args = nargs(form, 1, None)
    sp = form.span
    bindings: list[tuple[str, c.Expr]] = []
    handlers: list[c.Handler] = []
    clauses = () if _is_nil(args[0]) else slist(args[0], "a list of (type handler)").items
    for clause in clauses:
        items = slist(clause, "a clause (type handler)").items
        if len(items) != 2:
            raise error("handler-bind clause must be (type handler)", clause)
        fn, cvar = ex.fresh("HANDLER"), ex.fresh("C")
        bindings.append((fn, ex.expr(items[1], scope)))
        cs = clause.span
        call = c.Call(c.VarRef(fn, cs), (c.VarRef(cvar, cs),), cs)
        handlers.append(c.Handler(condition_type(items[0]), cvar, call, cs))
    body = _body(ex, args[1:], scope, form)
    return let(bindings, c.WithFailureHandling(tuple(handlers), body, sp), sp)


#: forms that bind variables, and where their names are
_BINDERS = ("LET", "LET*", "LAMBDA", "DOLIST", "DOTIMES", "MULTIPLE-VALUE-BIND")
_BINDERS_2 = ("DESTRUCTURING-BIND",)


def _bound_here(form: SList) -> list[str]:
    """The variables a binding form binds (for the shadowing check of `with-slots`)."""
    head = head_name(form)
    items = form.items
    if len(items) < 2 or not isinstance(items[1], SList):
        return []
    spec = items[1].items
    if head in ("LET", "LET*"):
        spec = tuple(b.items[0] if isinstance(b, SList) and b.items else b for b in spec)
    elif head in ("DOLIST", "DOTIMES"):
        spec = spec[:1]
    return [x.name for x in spec if isinstance(x, Symbol)]


def _symbol_macros(form: Form, table: dict[str, Form], where: Form) -> Form:
    """`form` with each variable of `table` replaced by its expansion (the symbol
    macros of `with-slots` / `with-accessors`); quoted data and function names stay."""
    if isinstance(form, Symbol):
        return table.get(form.name, form)
    if not isinstance(form, SList) or not form.items:
        return form
    head = head_name(form)
    if head in ("QUOTE", "FUNCTION"):
        return form
    if head in _BINDERS or head in _BINDERS_2:
        again = [n for n in _bound_here(form) if n in table]
        if again:
            raise error(
                f"{show(where.items[0])}: its variable {again[0]} is bound again inside"
                " (not supported)",
                form,
            )
    items = list(form.items)
    first = 1 if isinstance(items[0], Symbol) else 0
    rest = [_symbol_macros(x, table, where) for x in items[first:]]
    return SList((*items[:first], *rest), form.span, form.tail)


@special("WITH-SLOTS", "WITH-ACCESSORS")
def _with_slots(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(with-slots (slot (var slot)...) instance body...)` and `(with-accessors ((var
    accessor)...) instance body...)`: the instance is evaluated once; each variable
    stands for `(slot-value instance 'slot)` / `(accessor instance)`, which `setf`
    writes through."""
    args = nargs(form, 2, None)
    sp = form.span
    accessors = head_name(form) == "WITH-ACCESSORS"
    tmp = ex.fresh("INSTANCE")
    obj = Symbol(tmp, None, sp)
    table: dict[str, Form] = {}
    for spec in () if _is_nil(args[0]) else slist(args[0], "a list of slots").items:
        if isinstance(spec, Symbol) and not accessors:
            var, slot = spec, spec
        else:
            pair = slist(spec, "(variable name)").items
            if len(pair) != 2:
                raise error("a slot entry must be (variable name)", spec)
            var, slot = symbol(pair[0], "a variable"), symbol(pair[1], "a name")
        quote = SList((Symbol("QUOTE", None, sp), slot), sp)
        access = (
            SList((slot, obj), sp)
            if accessors
            else SList((Symbol("SLOT-VALUE", None, sp), obj, quote), sp)
        )
        table[var.name] = access
    body = tuple(_symbol_macros(f, table, form) for f in args[2:])
    inner = scope.with_var(tmp, tmp)
    return c.Let(((tmp, ex.expr(args[1], scope)),), _body(ex, body, inner, form), sp)


@special("IGNORE-ERRORS")
def _ignore_errors(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    sp = form.span
    body = SList((Symbol("PROGN", None, sp), *form.items[1:]), sp)
    c_ = Symbol("%CONDITION", None, sp)
    clause = SList(
        (
            Symbol("ERROR", None, sp),
            SList((c_,), sp),
            SList((Symbol("VALUES", None, sp), Symbol("NIL", None, sp), c_), sp),
        ),
        sp,
    )
    return _handler_case(ex, SList((Symbol("HANDLER-CASE", None, sp), body, clause), sp), scope)


@special("ERROR")
def _error(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    # A message is formatted from concrete arguments; a condition's initargs (and so
    # its slots) may stay symbolic.
    helper = "%ERROR-OBJECT" if isinstance(args[0], String) else "%CONDITION-OBJECT"
    cond = c.Call(helper, ex.exprs(args, scope), form.span)
    return c.Fail(cond, (), form.span)


@special("WARN")
def _warn(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    return c.Seq((*ex.exprs(args, scope), c.NIL), form.span)


@special("ASSERT")
def _assert(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    sp = form.span
    if len(args) > 2:
        cond = c.Call("%ERROR-OBJECT", ex.exprs(args[2:], scope), sp)
    else:
        message = f"The assertion {show(args[0], 200)} failed."
        cond = c.Call("%ERROR-OBJECT", (c.Const(message.replace("~", "~~"), sp),), sp)
    return c.If(ex.expr(args[0], scope), c.NIL, c.Fail(cond, (), sp), sp)


@special("CHECK-TYPE")
def _check_type(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, 3)
    sp = form.span
    value = ex.expr(args[0], scope)
    test = c.Call("TYPEP", (value, c.Const(datum(args[1]), sp)), sp)
    cond = c.Call("MAKE-CONDITION", (c.Const(Symbol("TYPE-ERROR"), sp),), sp)
    return c.If(test, c.NIL, c.Fail(cond, (), sp), sp)


@special("TYPECASE", "ETYPECASE", "CTYPECASE")
def _typecase(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    sp = form.span
    tmp = ex.fresh("KEY")
    key = c.VarRef(tmp, sp)
    result: c.Expr = c.NIL
    if head_name(form) != "TYPECASE":
        cond = c.Call("MAKE-CONDITION", (c.Const(Symbol("TYPE-ERROR"), sp),), sp)
        result = c.Fail(cond, (), sp)
    for i, clause in enumerate(reversed(args[1:])):
        items = slist(clause, "a typecase clause (type form...)").items
        if not items:
            raise error("empty typecase clause", clause)
        body = _body(ex, items[1:], scope, clause)
        if isinstance(items[0], Symbol) and items[0].name in ("OTHERWISE", "T") and i == 0:
            result = body
            continue
        test = c.Call("TYPEP", (key, c.Const(datum(items[0]), clause.span)), clause.span)
        result = c.If(test, body, result, clause.span)
    return c.Let(((tmp, ex.expr(args[0], scope)),), result, sp)


# ---------------------------------------------------------------- output

_ORIGINAL_FORMAT = SPECIALS["FORMAT"]


@special("FORMAT")
def _format(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`format` to T, NIL, a stream variable, `*standard-output*` or a string stream."""
    args = nargs(form, 2, None)
    dest = args[0]
    if isinstance(dest, Symbol) and dest.name in ("T", "NIL"):
        return _ORIGINAL_FORMAT(ex, form, scope)
    if not isinstance(args[1], String):
        raise error("FORMAT control must be a string literal", args[1])
    return _write(ex, ex.expr(dest, scope), args[1:], scope, form)


def _write(
    ex: ExpansionContext, dest: c.Expr, control_args: tuple[Form, ...], scope: Scope, form: Form
) -> c.Expr:
    sp = form.span
    tmp = ex.fresh("STREAM")
    ref = c.VarRef(tmp, sp)
    exprs = ex.exprs(control_args, scope)
    values = [ex.fresh("ARG") for _ in exprs]
    refs = tuple(c.VarRef(v, sp) for v in values)
    text = c.Print("format", refs, True, sp)
    to_stream = c.Call("%STREAM-WRITE", (ref, text), sp)
    printed = c.Print("format", refs, False, sp)
    body = c.If(c.Call("%STRING-STREAM-P", (ref,), sp), to_stream, c.If(ref, printed, text, sp), sp)
    return c.Let(((tmp, dest), *zip(values, exprs, strict=True)), body, sp)


def _stream_output(control: str, returns_arg: bool) -> Special:
    def expand(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
        args = nargs(form, 0 if not returns_arg else 1, 2 if returns_arg else 1)
        sp = form.span
        value = args[0] if returns_arg else None
        stream = args[-1] if len(args) == (2 if returns_arg else 1) else None
        dest = ex.expr(stream, scope) if stream is not None else c.Const(True, sp)
        ctl = String(control, sp)
        if value is None:
            return c.Seq((_write(ex, dest, (ctl,), scope, form), c.NIL), sp)
        tmp = ex.fresh("VALUE")
        holder = Symbol(tmp, None, sp)
        inner = scope.with_var(tmp, tmp)
        write = _write(ex, dest, (ctl, holder), inner, form)
        return c.Let(((tmp, ex.expr(value, scope)),), c.Seq((write, c.VarRef(tmp, sp)), sp), sp)

    return expand


for _name, _control, _returns in (
    ("PRINC", "~a", True),
    ("PRIN1", "~s", True),
    ("WRITE-STRING", "~a", True),
    ("WRITE-LINE", "~a~%", True),
    ("TERPRI", "~%", False),
):
    SPECIALS[_name] = _stream_output(_control, _returns)


@special("WITH-OUTPUT-TO-STRING")
def _with_output_to_string(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 1, None)
    spec = slist(args[0], "(var)").items
    if len(spec) != 1:
        raise error("WITH-OUTPUT-TO-STRING needs (var)", args[0])
    sp = form.span
    var, inner = ex.bind(scope, spec[0])
    body = _body(ex, args[1:], inner, form)
    contents = c.Call("%STREAM-CONTENTS", (c.VarRef(var, sp),), sp)
    return c.Let(((var, c.Call("%MAKE-STRING-STREAM", (), sp)),), c.Seq((body, contents), sp), sp)
