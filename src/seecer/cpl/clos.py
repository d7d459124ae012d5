"""CLOS basics, `defstruct` and `define-condition`, translated at top level into
ordinary `defun` forms over the `lispnatives` instance helpers.

- `defclass` records a `LispClass` (precedence list: depth-first over the
  superclasses, duplicates kept at their last place, then STANDARD-OBJECT and T; exact
  for single inheritance) and gives a constructor `%MAKE-<class>` (initargs checked,
  initforms evaluated at each `make-instance`) and reader/writer/accessor methods.
- `defgeneric` / `defmethod`: each method is a defun taking the list of the next
  methods and the argument list before its own parameters; the generic is a defun
  that asks `%METHODS` for the applicable methods, most specific first (class and
  `eql` specializers, standard order), and applies the first.  `call-next-method`
  and `next-method-p` use the hidden parameters.  `:before`, `:after` and `:around`
  methods combine as the standard method combination does (`_dispatchers`); a
  generic no file read declares, whose primary methods are all in other files, calls
  an external for them.  The qualifiers of other method combinations are a located
  "not supported" for a generic defined in the files read; a generic of another file
  that gets such a method here is left undefined (a function seecer does not know),
  since which method runs depends on the methods and combination of that file.
- `(setf (name args) v)` calls `%SETF-<name>` (accessors, defstruct slots, and
  `(defmethod (setf name) ...)`); see `places.py`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, Number, SList, String, Symbol, show
from seecer.cpl.lispnatives import register
from seecer.cpl.lispobjects import Instance, LispClass, class_precedence
from seecer.cpl.lowering import datum, error, nargs, slist, symbol
from seecer.cpl.natives import NativeError, as_list, eql
from seecer.cpl.scope import Scope
from seecer.cpl.specials import special
from seecer.cpl.values import lisp_text
from seecer.errors import Span

NEXT = "%NEXT-METHODS"
ARGS = "%METHOD-ARGS"


@dataclass(eq=False)
class Method:
    """One method: specializers per required parameter (None: T), its defun's name."""

    specializers: tuple[tuple[str, Any] | None, ...]
    function: str
    qualifier: str | None = None  # BEFORE, AFTER or AROUND (standard combination)


@dataclass(eq=False)
class Generic:
    """A generic function: its methods and the required-argument count."""

    name: str
    required: int
    methods: list[Method] = field(default_factory=list)
    span: Span | None = None
    declared: bool = False  # a defgeneric was read
    qualified: Form | None = None  # the first non-standard method qualifier seen


def is_nil(form: Form) -> bool:
    return isinstance(form, Symbol) and form.name == "NIL"


def sym(name: str, span: Span) -> Symbol:
    return Symbol(name, None, span)


def lst(*items: Form, span: Span) -> SList:
    return SList(tuple(items), span)


def quoted(value: Form, span: Span) -> SList:
    return lst(sym("QUOTE", span), value, span=span)


def setf_name(name: str) -> str:
    """The function `(setf (name ...) v)` calls."""
    return f"%SETF-{name}"


def function_name(form: Form) -> str:
    """`name` or `(setf name)`."""
    if isinstance(form, SList) and len(form.items) == 2 and isinstance(form.items[0], Symbol):
        if form.items[0].name == "SETF":
            return setf_name(symbol(form.items[1], "a function name").name)
    return symbol(form, "a function name").name


# ---------------------------------------------------------------- defclass


def defclass(ex: ExpansionContext, form: SList) -> list[Form]:
    args = nargs(form, 3, None)
    sp = form.span
    name = symbol(args[0], "a class name").name
    supers = [symbol(s, "a superclass name").name for s in items_of(args[1], "superclasses")]
    slots: dict[str, tuple[str | None, Any]] = {}
    order: list[str] = []
    for s in supers:
        parent = ex.lang.classes.get(s)
        if parent is not None:
            for slot, spec in parent.slots.items():
                slots.setdefault(slot, spec)
    out: list[Form] = []
    accessors: list[tuple[str, str, str]] = []  # (kind, function, slot)
    for spec in items_of(args[2], "slot specifiers"):
        slot_name, options = slot_spec(spec)
        initarg, initform = slots.get(slot_name, (None, None))
        for key, value in options:
            if key == "INITARG":
                initarg = keyword_name(value)
            elif key == "INITFORM":
                initform = value
            elif key in ("READER", "ACCESSOR", "WRITER"):
                accessors.append((key, function_name(value), slot_name))
        slots[slot_name] = (initarg, initform)
        order.append(slot_name)
    cls = LispClass(name, precedence(ex, name, supers, "STANDARD-OBJECT"), slots)
    ex.lang.classes[name] = cls
    out.append(_constructor(cls, sp))
    obj, value = sym("%OBJ", sp), sym("%VALUE", sp)
    for kind, fname, slot in accessors:
        get = lst(sym("SLOT-VALUE", sp), obj, quoted(sym(slot, sp), sp), span=sp)
        put = lst(sym("%SET-SLOT-VALUE", sp), obj, quoted(sym(slot, sp), sp), value, span=sp)
        if kind in ("READER", "ACCESSOR"):
            out.append(_method(ex, fname, [(obj, sym(name, sp))], [], get, span=sp))
        if kind in ("WRITER", "ACCESSOR"):
            writer = setf_name(fname) if kind == "ACCESSOR" else fname
            params = [(value, None), (obj, sym(name, sp))]
            out.append(_method(ex, writer, params, [], put, span=sp))
    return out


def items_of(form: Form, what: str) -> tuple[Form, ...]:
    if isinstance(form, Symbol) and form.name == "NIL":
        return ()
    return slist(form, f"a list of {what}").items


def keyword_name(form: Form) -> str:
    if isinstance(form, Keyword | Symbol):
        return form.name
    raise error(f"expected a keyword, got {show(form)}", form)


def slot_spec(spec: Form) -> tuple[str, list[tuple[str, Form]]]:
    if isinstance(spec, Symbol):
        return spec.name, []
    items = slist(spec, "a slot specifier").items
    name = symbol(items[0], "a slot name").name
    rest = items[1:]
    if len(rest) % 2:
        raise error(f"slot options must be :key value pairs in {show(spec)}", spec)
    return name, [(keyword_name(k), v) for k, v in zip(rest[::2], rest[1::2], strict=True)]


def precedence(ex: ExpansionContext, name: str, supers: list[str], root: str) -> tuple[str, ...]:
    walk: list[str] = [name]
    for s in supers:
        parent = ex.lang.classes.get(s)
        walk.extend(parent.precedence[:-2] if parent is not None else (s,))
    seen: list[str] = []
    for n in reversed(walk):
        if n not in seen:
            seen.append(n)
    return (*reversed(seen), root, "T")


def _constructor(cls: LispClass, sp: Span) -> Form:
    """`(defun %make-<class> (&rest initargs) ...)`: check, allocate, fill slots."""
    initargs, obj = sym("%INITARGS", sp), sym("%OBJ", sp)
    keys = sorted({k for k, _ in cls.slots.values() if k is not None})
    allowed = lst(*(Keyword(k, sp) for k in keys), span=sp) if keys else sym("NIL", sp)
    body: list[Form] = [
        lst(
            sym("%CHECK-KEYS", sp),
            quoted(sym(cls.name, sp), sp),
            initargs,
            quoted(allowed, sp),
            sym("NIL", sp),
            span=sp,
        )
    ]
    for slot, (initarg, initform) in cls.slots.items():
        put = sym("%SET-SLOT-VALUE", sp)
        slot_q = quoted(sym(slot, sp), sp)
        default = None
        if initform is not None:
            default = lst(put, obj, slot_q, initform, span=sp)
        if initarg is None:
            if default is not None:
                body.append(default)
            continue
        found = lst(sym("%KEY-FIND", sp), initargs, Keyword(initarg, sp), span=sp)
        given = lst(put, obj, slot_q, lst(sym("CAR", sp), sym("%FOUND", sp), span=sp), span=sp)
        test = lst(sym("IF", sp), sym("%FOUND", sp), given, default or sym("NIL", sp), span=sp)
        body.append(
            lst(sym("LET", sp), lst(lst(sym("%FOUND", sp), found, span=sp), span=sp), test, span=sp)
        )
    alloc = lst(
        sym("%ALLOCATE-INSTANCE", sp), lst(sym("%CLASS", sp), sym(cls.name, sp), span=sp), span=sp
    )
    let = lst(sym("LET", sp), lst(lst(obj, alloc, span=sp), span=sp), *body, obj, span=sp)
    params = lst(sym("&REST", sp), initargs, span=sp)
    return lst(sym("DEFUN", sp), sym(f"%MAKE-{cls.name}", sp), params, let, span=sp)


# ---------------------------------------------------------------- defgeneric / defmethod


def defgeneric(ex: ExpansionContext, form: SList) -> list[Form]:
    args = nargs(form, 2, None)
    name = function_name(args[0])
    ll = items_of(args[1], "parameters")
    required = 0
    for item in ll:
        if isinstance(item, Symbol) and item.name.startswith("&"):
            break
        required += 1
    _generic(ex, name, required, form).declared = True
    out: list[Form] = []
    for option in args[2:]:
        if isinstance(option, SList) and option.items and _is_kw(option.items[0], "METHOD"):
            method = SList((sym("DEFMETHOD", option.span), args[0], *option.items[1:]), option.span)
            out.extend(defmethod(ex, method))
    return out


def _is_kw(form: Form, name: str) -> bool:
    return isinstance(form, Keyword) and form.name == name


def _generic(ex: ExpansionContext, name: str, required: int, where: Form) -> Generic:
    generic = ex.lang.generics.get(name)
    if generic is None:
        generic = Generic(name, required, span=where.span)
        ex.lang.generics[name] = generic
    elif generic.required != required:
        raise error(
            f"method of {name} takes {required} required arguments, not {generic.required}", where
        )
    return generic


def defmethod(ex: ExpansionContext, form: SList) -> list[Form]:
    args = nargs(form, 2, None)
    name = function_name(args[0])
    rest = list(args[1:])
    qualifiers = []
    while rest and not isinstance(rest[0], SList) and not is_nil(rest[0]):
        qualifiers.append(rest.pop(0))
    if not rest:
        raise error("DEFMETHOD needs a lambda list", form)
    qualifier = None
    if len(qualifiers) == 1 and isinstance(qualifiers[0], Keyword):
        if qualifiers[0].name in _STANDARD:
            qualifier = qualifiers[0].name
            qualifiers = []
    if qualifiers:
        # the qualifiers of a method combination of another package (CRAM's
        # `:heuristics 20`): the generic is not modelled
        required = sum(1 for _ in _required(items_of(rest[0], "parameters")))
        generic = _generic(ex, name, required, form)
        generic.qualified = generic.qualified or qualifiers[0]
        return []
    ll = items_of(rest[0], "parameters")
    body = rest[1:]
    params: list[tuple[Form, Form | None]] = []
    tail: list[Form] = []
    for i, item in enumerate(ll):
        if isinstance(item, Symbol) and item.name.startswith("&"):
            tail = list(ll[i:])
            break
        if isinstance(item, SList):
            if len(item.items) != 2:
                raise error(f"malformed specialized parameter {show(item)}", item)
            params.append((item.items[0], item.items[1]))
        else:
            params.append((item, None))
    return [_method(ex, name, params, tail, *body, span=form.span, qualifier=qualifier)]


#: the qualifiers of the standard method combination
_STANDARD = ("BEFORE", "AFTER", "AROUND")


def _required(ll: tuple[Form, ...]) -> list[Form]:
    out = []
    for item in ll:
        if isinstance(item, Symbol) and item.name.startswith("&"):
            break
        out.append(item)
    return out


def _method(
    ex: ExpansionContext,
    name: str,
    params: list[tuple[Form, Form | None]],
    tail: list[Form],
    *body: Form,
    span: Span,
    qualifier: str | None = None,
) -> Form:
    generic = _generic(ex, name, len(params), SList((), span))
    specs = tuple(_specializer(ex, s) for _, s in params)
    fname = f"{name}%METHOD{len(generic.methods) + 1}"
    generic.methods.append(Method(specs, fname, qualifier))
    if any(isinstance(t, Symbol) and t.name == "&KEY" for t in tail):
        if not any(isinstance(t, Symbol) and t.name == "&ALLOW-OTHER-KEYS" for t in tail):
            aux = next(
                (i for i, t in enumerate(tail) if isinstance(t, Symbol) and t.name == "&AUX"),
                len(tail),
            )
            tail = [*tail[:aux], sym("&ALLOW-OTHER-KEYS", span), *tail[aux:]]
    lambda_list = lst(sym(NEXT, span), sym(ARGS, span), *(p for p, _ in params), *tail, span=span)
    doc_free = list(body)
    if len(doc_free) > 1 and isinstance(doc_free[0], String):
        doc_free.pop(0)
    return lst(sym("DEFUN", span), sym(fname, span), lambda_list, *doc_free, span=span)


def _specializer(ex: ExpansionContext, form: Form | None) -> tuple[str, Any] | None:
    if form is None:
        return None
    if isinstance(form, Symbol):
        return None if form.name == "T" else ("class", form.name)
    items = slist(form, "a specializer").items
    if len(items) == 2 and isinstance(items[0], Symbol) and items[0].name == "EQL":
        value = items[1]
        if isinstance(value, SList) and value.items and isinstance(value.items[0], Symbol):
            if value.items[0].name == "QUOTE" and len(value.items) == 2:
                return ("eql", datum(value.items[1]))
        if isinstance(value, SList | Symbol) and not (
            isinstance(value, Symbol) and value.name in ("T", "NIL")
        ):
            raise error(f"eql specializer must be a literal, got {show(value)}", value)
        return ("eql", datum(value))
    raise error(f"unsupported specializer {show(form)}", form)


def generic_functions(ex: ExpansionContext) -> list[Form]:
    """The dispatching defuns of every generic (after all methods are known)."""
    out: list[Form] = []
    for generic in ex.lang.generics.values():
        if generic.qualified is not None:
            if generic.declared:
                what = show(generic.qualified)
                raise error(f"method qualifier {what} is not supported", generic.qualified)
            # methods added to a generic of a file not read, one of them qualified:
            # which method runs depends on that file, so the generic stays unknown
            continue
        out.extend(_dispatchers(ex, generic))
    return out


def _dispatchers(ex: ExpansionContext, generic: Generic) -> list[Form]:
    """The generic's defun and, with qualified methods, its inner combination.

    Without qualified methods: `(apply first-method next-methods args args)`.  With
    them (the standard method combination): the `:around` methods, most specific
    first, the last one's next method being the inner combination `G%COMBINED`,
    which runs every `:before` method (most specific first), the primary methods
    (`call-next-method` as usual) and every `:after` method (most specific last);
    its value is the primary's.  A generic no file read declares whose primary
    methods are all elsewhere calls `G%PRIMARY` (an external) for them."""
    sp = generic.span or Span("<generic>", 0, 0)
    name = generic.name
    required = [sym(f"%ARG{i}", sp) for i in range(generic.required)]
    more, as_, ms = sym("%MORE", sp), sym("%AS", sp), sym("%MS", sp)
    args = lst(sym("LIST*", sp), *required, more, span=sp)
    positions = [
        i for i in range(generic.required) if any(m.specializers[i] for m in generic.methods)
    ]

    def methods(qualifier: str, args_of: Callable[[int], Form]) -> Form:
        dispatch = lst(sym("LIST", sp), *(args_of(i) for i in positions), span=sp)
        g = lst(sym("%GENERIC", sp), sym(name, sp), span=sp)
        return lst(sym("%METHODS", sp), g, dispatch, Keyword(qualifier, sp), span=sp)

    def apply_first(var: Form, args_var: Form) -> Form:
        first = lst(sym("CAR", sp), var, span=sp)
        return lst(
            sym("APPLY", sp), first, lst(sym("CDR", sp), var, span=sp), args_var, args_var, span=sp
        )

    lambda_list = lst(*required, sym("&REST", sp), more, span=sp)
    if all(m.qualifier is None for m in generic.methods):
        bindings = lst(
            lst(as_, args, span=sp),
            lst(ms, methods("PRIMARY", lambda i: required[i]), span=sp),
            span=sp,
        )
        body = lst(sym("LET*", sp), bindings, apply_first(ms, as_), span=sp)
        return [lst(sym("DEFUN", sp), sym(name, sp), lambda_list, body, span=sp)]
    combined = f"{name}%COMBINED"
    inner_fn = lst(sym("FUNCTION", sp), sym(combined, sp), span=sp)
    arounds = sym("%AR", sp)
    with_inner = lst(sym("APPEND", sp), arounds, lst(sym("LIST", sp), inner_fn, span=sp), span=sp)
    outer = lst(
        sym("LET*", sp),
        lst(
            lst(as_, args, span=sp),
            lst(arounds, methods("AROUND", lambda i: required[i]), span=sp),
            lst(ms, with_inner, span=sp),
            span=sp,
        ),
        apply_first(ms, as_),
        span=sp,
    )
    nxt, cargs, m = sym("%NEXT", sp), sym("%CARGS", sp), sym("%M", sp)

    def nth(i: int) -> Form:
        return lst(sym("NTH", sp), Number(i, str(i), sp), cargs, span=sp)

    def each(qualifier: str) -> Form:
        call = lst(sym("APPLY", sp), m, sym("NIL", sp), cargs, cargs, span=sp)
        return lst(sym("DOLIST", sp), lst(m, methods(qualifier, nth), span=sp), call, span=sp)

    primaries = methods("PRIMARY", nth)
    if not generic.declared and all(x.qualifier is not None for x in generic.methods):
        primaries = lst(  # the primary methods are in files not read: an external
            sym("LIST", sp),
            lst(sym("FUNCTION", sp), Symbol(f"{name}%PRIMARY", None, sp), span=sp),
            span=sp,
        )
    primary = lst(
        sym("LET", sp), lst(lst(ms, primaries, span=sp), span=sp), apply_first(ms, cargs), span=sp
    )
    inner = lst(
        sym("PROGN", sp),
        each("BEFORE"),
        lst(sym("PROG1", sp), primary, each("AFTER"), span=sp),
        span=sp,
    )
    inner_ll = lst(nxt, cargs, sym("&REST", sp), sym("%PARAMS", sp), span=sp)
    declare = lst(
        sym("DECLARE", sp), lst(sym("IGNORE", sp), nxt, sym("%PARAMS", sp), span=sp), span=sp
    )
    return [
        lst(sym("DEFUN", sp), sym(combined, sp), inner_ll, declare, inner, span=sp),
        lst(sym("DEFUN", sp), sym(name, sp), lambda_list, outer, span=sp),
    ]


def _applicable(generic: Generic, args: tuple) -> list[Method]:
    positions = [
        i for i in range(generic.required) if any(m.specializers[i] for m in generic.methods)
    ]
    values = dict(zip(positions, args, strict=True))
    precedence = {i: class_precedence(v) for i, v in values.items()}

    def applies(m: Method) -> bool:
        for i, spec in enumerate(m.specializers):
            if spec is None:
                continue
            kind, what = spec
            if kind == "eql" and not eql(values[i], what):
                return False
            if kind == "class" and what not in precedence[i]:
                return False
        return True

    def rank(m: Method) -> tuple:
        key = []
        for i in positions:
            spec = m.specializers[i]
            if spec is None:
                key.append(len(precedence[i]))
            elif spec[0] == "eql":
                key.append(-1)
            else:
                key.append(precedence[i].index(spec[1]))
        return tuple(key)

    return sorted((m for m in generic.methods if applies(m)), key=rank)


def _methods(generic: Any, args: Any, qualifier: Any = None) -> Any:
    """The applicable methods of one qualifier (`:primary`: unqualified; an error when
    there is none), in the order they run."""
    from seecer.cpl.interp import FunctionValue

    which = None if qualifier is None or qualifier.name == "PRIMARY" else qualifier.name
    found = [m for m in _applicable(generic, as_list(args)) if m.qualifier == which]
    if which == "AFTER":
        found.reverse()
    if not found and which is None:
        shown = " ".join(lisp_text(a) for a in as_list(args))
        raise NativeError(f"no applicable method of {generic.name} for ({shown})")
    return tuple(FunctionValue(m.function) for m in found)


def _allocate(cls: Any) -> Instance:
    return Instance(cls, {})


def _call_next(next_methods: Any, args: Any) -> Any:
    if next_methods is None:
        raise NativeError("CALL-NEXT-METHOD: there is no next method")
    return next_methods


register("%METHODS", _methods, 2, 3)
register("%ALLOCATE-INSTANCE", _allocate, 1, 1, frozenset({0}))
register("%NEXT-METHOD", _call_next, 2, 2, frozenset({0}))


@special("%CLASS")
def _class(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (name,) = nargs(form, 1, 1)
    cls = ex.lang.classes.get(symbol(name, "a class name").name)
    if cls is None:
        raise error(f"unknown class {show(name)}", name)
    return c.Const(cls, form.span)  # type: ignore[arg-type]


@special("%GENERIC")
def _generic_ref(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    (name,) = nargs(form, 1, 1)
    generic = ex.lang.generics.get(symbol(name, "a name").name)
    if generic is None:
        raise error(f"unknown generic function {show(name)}", name)
    return c.Const(generic, form.span)  # type: ignore[arg-type]


@special("MAKE-INSTANCE")
def _make_instance(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(make-instance 'class initargs...)` of a class defined in the program calls its
    constructor; any other make-instance (a class of an unread file, a computed class)
    is a call of the undefined function MAKE-INSTANCE, like any function seecer does
    not know."""
    args = nargs(form, 1, None)
    cls = args[0]
    if isinstance(cls, SList) and len(cls.items) == 2 and isinstance(cls.items[0], Symbol):
        if cls.items[0].name == "QUOTE" and isinstance(cls.items[1], Symbol):
            known = ex.lang.classes.get(cls.items[1].name)
            if known is not None and not known.struct:
                head = Symbol(f"%MAKE-{known.name}", None, form.span)
                return ex.call(head, args[1:], scope, form)
    head = form.items[0]
    assert isinstance(head, Symbol)
    return ex.call(head, args, scope, form)


@special("CALL-NEXT-METHOD")
def _call_next_method(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    if NEXT not in scope.vars:
        raise error("CALL-NEXT-METHOD outside a method", form)
    sp = form.span
    nxt = c.Call("%NEXT-METHOD", (c.VarRef(scope.vars[NEXT], sp), c.NIL), sp)
    args: c.Expr = c.VarRef(scope.vars[ARGS], sp)
    if len(form.items) > 1:
        args = c.Call("LIST", ex.exprs(form.items[1:], scope), sp)
    tmp, atmp = ex.fresh("NEXT"), ex.fresh("ARGS")
    call = c.Apply(
        c.Call("CAR", (c.VarRef(tmp, sp),), sp),
        (c.Call("CDR", (c.VarRef(tmp, sp),), sp), c.VarRef(atmp, sp), c.VarRef(atmp, sp)),
        sp,
    )
    return c.Let(((tmp, nxt), (atmp, args)), call, sp)


@special("NEXT-METHOD-P")
def _next_method_p(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    nargs(form, 0, 0)
    if NEXT not in scope.vars:
        raise error("NEXT-METHOD-P outside a method", form)
    return c.Call("CONSP", (c.VarRef(scope.vars[NEXT], form.span),), form.span)
