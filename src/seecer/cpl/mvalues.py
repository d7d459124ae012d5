"""Multiple values: what `multiple-value-list` (and so `multiple-value-bind`,
`nth-value`) sees of a form.

Values are not first-class: everywhere else only the primary value exists, so the
interpreters evaluate as usual and only a form in a multiple-value context is walked
here, through its tail positions (progn, let, if, block / return-from, the body of a
called function or closure, apply, unwind-protect).  `values` and the natives of
`MULTIPLE_VALUES` (floor, gethash, ...) give several values; every other form one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from seecer.cpl import core as c
from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.lispnatives import MULTIPLE_VALUES
from seecer.cpl.natives import NativeError, as_list

if TYPE_CHECKING:
    from seecer.cpl.interp import Env, Interpreter


_TAILS = {c.Values, c.Seq, c.Let, c.If, c.Block, c.Call, c.Apply, c.UnwindProtect}


def values_of(interp: Interpreter, e: c.Expr, env: Env) -> tuple:
    """Every value of `e` (a tuple, possibly empty: `(values)`)."""
    from seecer.cpl import interp as ip

    kind = type(e)
    if kind not in _TAILS or not may_return_values(e, interp.program, _memo(interp)):
        return (interp.eval(e, env),)  # (the symbolic interpreter may merge its branches)
    interp.trace.steps += 1
    if interp.trace.steps > interp.max_steps:
        raise StepLimit(f"more than {interp.max_steps} evaluation steps", e.span)
    if kind is c.Values:
        items = interp.eval(e.expr, env)
        if items is not None and not isinstance(items, tuple):  # a symbolic list
            items = interp.concrete(items, e.span)
        try:
            return as_list(items)
        except NativeError as exc:
            raise CplError(f"VALUES-LIST: {exc}", e.span) from exc
    if kind is c.Seq:
        if not e.exprs:
            return (None,)
        for x in e.exprs[:-1]:
            interp.eval(x, env)
        return values_of(interp, e.exprs[-1], env)
    if kind is c.Let:
        inner = ip.Env(env)
        for name, init in e.bindings:
            inner.vars[name] = interp.eval(init, inner)
        return values_of(interp, e.body, inner)
    if kind is c.If:
        test = interp.eval(e.test, env)
        return values_of(interp, e.then if interp._truthy(test, e.test.span) else e.else_, env)
    if kind is c.Block:
        token = object()
        inner = ip.Env(env)
        inner.vars[ip._block_key(e.name)] = token
        try:
            return values_of(interp, e.body, inner)
        except ip._Return as ret:
            if ret.token is token:
                return ret.values
            raise
    if kind is c.Call or kind is c.Apply:
        if kind is c.Call:
            args = [interp.eval(a, env) for a in e.args]
            fn = e.fn if isinstance(e.fn, str) else interp.eval(e.fn, env)
        else:
            fn, args = interp.apply_args(e, env)
        return _call_values(interp, fn, args, e.span)
    if kind is c.UnwindProtect:
        try:
            values = values_of(interp, e.body, env)
        except (ip._Return, ip._Retry, ip.CplFailure):
            interp.eval(e.cleanup, env)
            raise
        interp.eval(e.cleanup, env)
        return values
    raise AssertionError(kind)


def _memo(interp: Interpreter) -> dict[int, bool]:
    memo = interp.__dict__.get("_values_memo")
    if memo is None:
        memo = interp.__dict__["_values_memo"] = {}
    return memo


def may_return_values(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    """Whether `e` can return other than exactly one value (static, conservative:
    a call of a function value or a recursive function may)."""
    key = id(e)
    known = memo.get(key)
    if known is not None:
        return known
    memo[key] = True  # a recursive function: assume it may
    result = _may(e, program, memo)
    memo[key] = result
    return result


def _may(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    kind = type(e)
    if kind is c.Values or kind is c.Apply:
        return True
    if kind is c.Seq:
        return bool(e.exprs) and may_return_values(e.exprs[-1], program, memo)
    if kind is c.Let:
        return may_return_values(e.body, program, memo)
    if kind is c.If:
        return may_return_values(e.then, program, memo) or may_return_values(e.else_, program, memo)
    if kind is c.UnwindProtect:
        return may_return_values(e.body, program, memo)
    if kind is c.Block:
        return may_return_values(e.body, program, memo) or _returns_values(e.body, program, memo)
    if kind is c.Call:
        if not isinstance(e.fn, str):
            return True
        fn = program.functions.get(e.fn)
        if fn is not None:
            return may_return_values(fn.body, program, memo)
        return e.fn in MULTIPLE_VALUES
    return False


def _returns_values(e: object, program: c.Program, memo: dict[int, bool]) -> bool:
    """A return-from inside `e` whose value may be several values."""
    if isinstance(e, c.ReturnFrom):
        return may_return_values(e.value, program, memo)
    if isinstance(e, tuple):
        return any(_returns_values(x, program, memo) for x in e)
    fields = getattr(e, "__dataclass_fields__", None)
    if fields is None or isinstance(e, c.Lambda):
        return False
    return any(_returns_values(getattr(e, f), program, memo) for f in fields if f != "span")


def _call_values(interp: Interpreter, fn: Any, args: list[Any], span: Any) -> tuple:
    from seecer.cpl import interp as ip

    if isinstance(fn, ip.FunctionValue):
        fn = fn.name
    if isinstance(fn, str) and fn in interp.program.functions:
        f = interp.program.functions[fn]
        return values_of(interp, f.body, interp.frame(fn, f.params, ip.Env(), args, span))
    if isinstance(fn, ip.Closure):
        return values_of(interp, fn.body, interp.frame("LAMBDA", fn.params, fn.env, args, span))
    if isinstance(fn, str) and fn in MULTIPLE_VALUES:
        concrete = [interp.concrete(a, span) for a in args]
        try:
            return MULTIPLE_VALUES[fn](*concrete)
        except (NativeError, TypeError) as exc:
            raise CplError(f"{fn}: {exc}", span) from exc
    return (interp.apply(fn, args, span),)
