"""Lambda lists: ordinary (defun, lambda, flet, defmethod), macro and destructuring.

A lambda list of only required, `&optional` (without supplied-p) and `&rest`
parameters maps onto `core.Params` directly.  Anything more (`&key`,
`&allow-other-keys`, supplied-p parameters, `&aux`, nested patterns, `&whole`) is
lowered to the required parameters plus a hidden `&rest` list, which a prologue of
sequential `Let` bindings takes apart with the `%` helpers of `lispnatives`; the
`Params.signature` keeps the surface shape for arity checks.  So both interpreters
run it without knowing about keywords, and a symbolic argument passes through
unchanged (the helpers only move values).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Union

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, SList, Symbol, show
from seecer.cpl.lowering import error, symbol
from seecer.cpl.scope import Scope

Pattern = Union[Symbol, "LambdaList"]

_KEYWORDS = (
    "&OPTIONAL",
    "&REST",
    "&BODY",
    "&KEY",
    "&ALLOW-OTHER-KEYS",
    "&AUX",
    "&WHOLE",
    "&ENVIRONMENT",
)


@dataclass(frozen=True)
class LambdaList:
    """A parsed lambda list; defaults and init forms are not expanded yet."""

    form: Form
    required: tuple[Pattern, ...] = ()
    optional: tuple[tuple[Pattern, Form | None, Symbol | None], ...] = ()
    rest: Pattern | None = None
    keys: tuple[tuple[str, Pattern, Form | None, Symbol | None], ...] | None = None
    allow_other_keys: bool = False
    aux: tuple[tuple[Symbol, Form | None], ...] = ()
    whole: Symbol | None = None
    environment: Symbol | None = None

    def simple(self) -> bool:
        """Fits `core.Params` without a prologue."""
        return (
            self.keys is None
            and not self.aux
            and self.whole is None
            and self.environment is None
            and all(isinstance(p, Symbol) for p in self.required)
            and all(isinstance(p, Symbol) and s is None for p, _, s in self.optional)
            and (self.rest is None or isinstance(self.rest, Symbol))
        )

    def signature(self) -> c.Signature:
        keys = None if self.keys is None else tuple(k for k, _, _, _ in self.keys)
        return c.Signature(
            len(self.required) + len(self.optional),
            self.rest is not None,
            keys,
            self.allow_other_keys,
        )

    def names(self) -> list[str]:
        """Every variable it binds, in order."""
        out: list[str] = []

        def add(p: Pattern | None) -> None:
            if isinstance(p, Symbol):
                out.append(p.name)
            elif isinstance(p, LambdaList):
                out.extend(p.names())

        for sym in (self.whole, self.environment):
            add(sym)
        for p in self.required:
            add(p)
        for p, _, s in self.optional:
            add(p)
            add(s)
        add(self.rest)
        for _, p, _, s in self.keys or ():
            add(p)
            add(s)
        for s, _ in self.aux:
            add(s)
        return out


def parse(form: Form, kind: str = "function") -> LambdaList:
    """Parse a lambda list; `kind` is "function", "macro" or "destructuring"
    (the last two allow nested patterns, `&whole` and `&body`)."""
    if isinstance(form, Symbol) and form.name == "NIL":
        return LambdaList(form)
    if not isinstance(form, SList):
        raise error(f"expected a lambda list, got {show(form)}", form)
    nested = kind != "function"
    required: list[Pattern] = []
    optional: list[tuple[Pattern, Form | None, Symbol | None]] = []
    rest: Pattern | None = None
    keys: list[tuple[str, Pattern, Form | None, Symbol | None]] | None = None
    aux: list[tuple[Symbol, Form | None]] = []
    allow = False
    whole = env = None
    mode = "required"
    order = ["required", "&OPTIONAL", "&REST", "&KEY", "&ALLOW-OTHER-KEYS", "&AUX"]
    items = list(form.items)
    i = 0
    while i < len(items):
        item = items[i]
        name = item.name if isinstance(item, Symbol) else None
        i += 1
        if name in _KEYWORDS:
            if name in ("&WHOLE", "&ENVIRONMENT"):
                if kind != "macro" and not (name == "&WHOLE" and nested):
                    raise error(f"{name} is only allowed in a macro lambda list", item)
                if i >= len(items):
                    raise error(f"{name} needs a variable", item)
                var = symbol(items[i], "a variable name")
                i += 1
                if name == "&WHOLE":
                    if i != 2:
                        raise error("&WHOLE must come first", item)
                    whole = var
                else:
                    env = var
                continue
            if name == "&BODY" and not nested:
                raise error("&BODY is only allowed in a macro lambda list", item)
            step = "&REST" if name == "&BODY" else name
            if order.index(step) <= order.index(mode):
                raise error(f"{name} is misplaced in the lambda list", item)
            mode = step
            if mode == "&KEY":
                keys = []
            elif mode == "&ALLOW-OTHER-KEYS":
                if keys is None:
                    raise error("&ALLOW-OTHER-KEYS without &KEY", item)
                allow = True
            elif mode == "&REST":
                if i >= len(items):
                    raise error(f"{name} needs a parameter name", item)
                rest = _pattern(items[i], nested)
                i += 1
            continue
        if name is not None and name.startswith("&"):
            raise error(f"lambda-list keyword {name} is not supported", item)
        if mode == "required":
            required.append(_pattern(item, nested))
        elif mode == "&OPTIONAL":
            optional.append(_with_default(item, nested, "&optional"))
        elif mode == "&KEY":
            assert keys is not None
            keys.append(_key_param(item, nested))
        elif mode == "&AUX":
            if isinstance(item, SList):
                if not 1 <= len(item.items) <= 2:
                    raise error("&aux parameter must be (name init)", item)
                init = item.items[1] if len(item.items) == 2 else None
                aux.append((symbol(item.items[0], "a variable name"), init))
            else:
                aux.append((symbol(item, "a variable name"), None))
        else:
            raise error(f"unexpected {show(item)} after {mode}", item)
    ll = LambdaList(
        form,
        tuple(required),
        tuple(optional),
        rest,
        None if keys is None else tuple(keys),
        allow,
        tuple(aux),
        whole,
        env,
    )
    names = ll.names()
    if len(set(names)) != len(names):
        raise error("duplicate parameter name", form)
    return ll


def _pattern(form: Form, nested: bool) -> Pattern:
    if isinstance(form, SList) and nested:
        return parse(form, "destructuring")
    return symbol(form, "a parameter name")


def _with_default(
    item: Form, nested: bool, what: str
) -> tuple[Pattern, Form | None, Symbol | None]:
    if isinstance(item, SList):
        if not 1 <= len(item.items) <= 3:
            raise error(f"{what} parameter must be (name [default [supplied-p]])", item)
        default = item.items[1] if len(item.items) > 1 else None
        supplied = symbol(item.items[2], "a supplied-p name") if len(item.items) > 2 else None
        return _pattern(item.items[0], nested), default, supplied
    return symbol(item, "a parameter name"), None, None


def _key_param(item: Form, nested: bool) -> tuple[str, Pattern, Form | None, Symbol | None]:
    if isinstance(item, SList) and item.items and isinstance(item.items[0], SList):
        spec = item.items[0]
        if len(spec.items) != 2 or not isinstance(spec.items[0], Keyword | Symbol):
            raise error("&key parameter name must be ((keyword var) ...)", spec)
        var, default, supplied = _with_default(
            SList((spec.items[1], *item.items[1:]), item.span), nested, "&key"
        )
        return spec.items[0].name, var, default, supplied
    var, default, supplied = _with_default(item, False, "&key")
    assert isinstance(var, Symbol)
    return var.name, var, default, supplied


# ---------------------------------------------------------------- lowering


def arity(ll: LambdaList) -> c.Params:
    """The shape of a function's lambda list, for checks before bodies are expanded."""
    if ll.simple():
        return c.Params(
            tuple(p.name for p in ll.required if isinstance(p, Symbol)),
            tuple((p.name, c.NIL) for p, _, _ in ll.optional if isinstance(p, Symbol)),
            ll.rest.name if isinstance(ll.rest, Symbol) else None,
        )
    names = tuple(p.name for p in ll.required if isinstance(p, Symbol))
    return c.Params(names, (), "#:ARGS", ll.signature())


def lower(
    ex: ExpansionContext, ll: LambdaList, scope: Scope, fname: str
) -> tuple[c.Params, Scope, list[tuple[str, c.Expr]]]:
    """Bind an ordinary lambda list: the core parameters, the scope of the body and
    the prologue bindings that take the hidden `&rest` list apart."""
    required = []
    for p in ll.required:
        if not isinstance(p, Symbol):
            raise error("destructuring is not allowed in an ordinary lambda list", p.form)
        name, scope = ex.bind(scope, p)
        required.append(name)
    if ll.simple():
        optional = []
        for p, default, _ in ll.optional:
            assert isinstance(p, Symbol)
            value = ex.expr(default, scope) if default is not None else c.NIL
            name, scope = ex.bind(scope, p)
            optional.append((name, value))
        rest = None
        if isinstance(ll.rest, Symbol):
            rest, scope = ex.bind(scope, ll.rest)
        return c.Params(tuple(required), tuple(optional), rest), scope, []
    args = ex.fresh("ARGS")
    bindings: list[tuple[str, c.Expr]] = []
    tail = LambdaList(ll.form, (), ll.optional, ll.rest, ll.keys, ll.allow_other_keys, ll.aux)
    scope = destructure(ex, tail, args, scope, fname, bindings, check_end=False)
    return c.Params(tuple(required), (), args, ll.signature()), scope, bindings


def destructure(
    ex: ExpansionContext,
    ll: LambdaList,
    var: str,
    scope: Scope,
    fname: str,
    bindings: list[tuple[str, c.Expr]],
    check_end: bool = True,
) -> Scope:
    """Append to `bindings` what binds `ll` against the list in core variable `var`;
    the scope after it."""
    sp = ll.form.span
    name = c.Const(fname, sp)

    def ref(v: str) -> c.VarRef:
        return c.VarRef(v, sp)

    def bind(pattern: Pattern, value: c.Expr, scope: Scope) -> Scope:
        if isinstance(pattern, Symbol):
            core, scope = ex.bind(scope, pattern)
            bindings.append((core, value))
            return scope
        tmp = ex.fresh("PART")
        bindings.append((tmp, c.Call("%DLIST", (name, value), sp)))
        return destructure(ex, pattern, tmp, scope, fname, bindings)

    def advance(cur: str) -> str:
        nxt = ex.fresh("TAIL")
        bindings.append((nxt, c.Call("CDR", (ref(cur),), sp)))
        return nxt

    if ll.whole is not None:
        scope = bind(ll.whole, ref(var), scope)
    if ll.environment is not None:
        scope = bind(ll.environment, c.NIL, scope)
    cur = var
    for p in ll.required:
        scope = bind(p, c.Call("%DCAR", (name, ref(cur)), sp), scope)
        cur = advance(cur)
    for p, default, supplied in ll.optional:
        present = c.Call("CONSP", (ref(cur),), sp)
        fallback = ex.expr(default, scope) if default is not None else c.NIL
        value = c.If(present, c.Call("CAR", (ref(cur),), sp), fallback, sp)
        scope = bind(p, value, scope)
        if supplied is not None:
            scope = bind(supplied, present, scope)
        cur = advance(cur)
    if ll.rest is not None:
        scope = bind(ll.rest, ref(cur), scope)
    if ll.keys is not None:
        allowed = tuple(Keyword(k) for k, _, _, _ in ll.keys) or None
        check = c.Call(
            "%CHECK-KEYS", (name, ref(cur), c.Const(allowed), c.Const(ll.allow_other_keys)), sp
        )
        bindings.append((ex.fresh("KEYS"), check))
        for key, p, default, supplied in ll.keys:
            found = ex.fresh("FOUND")
            bindings.append((found, c.Call("%KEY-FIND", (ref(cur), c.Const(Keyword(key))), sp)))
            fallback = ex.expr(default, scope) if default is not None else c.NIL
            value = c.If(ref(found), c.Call("CAR", (ref(found),), sp), fallback, sp)
            scope = bind(p, value, scope)
            if supplied is not None:
                flag = c.If(ref(found), c.Const(True, sp), c.NIL, sp)
                scope = bind(supplied, flag, scope)
    elif ll.rest is None and check_end:
        bindings.append((ex.fresh("END"), c.Call("%CHECK-END", (name, ref(cur)), sp)))
    for sym, init in ll.aux:
        scope = bind(sym, ex.expr(init, scope) if init is not None else c.NIL, scope)
    return scope


def check_keywords(fname: str, params: c.Params | None, args: Sequence[Form], where: Form) -> None:
    """A call with literal keywords a function does not accept is an error here."""
    sig = params.signature if params is not None else None
    if sig is None or sig.keys is None or sig.allow_other_keys or len(args) <= sig.positional:
        return
    for key in args[sig.positional :: 2]:
        if isinstance(key, Keyword) and key.name == "ALLOW-OTHER-KEYS":
            return
    for key in args[sig.positional :: 2]:
        if isinstance(key, Keyword) and key.name not in sig.keys:
            expected = " ".join(f":{k}" for k in sig.keys) or "none"
            raise error(f"{fname}: unknown keyword argument {key} (expected {expected})", key)
