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
    if kind not in _TAILS:
        return (interp.eval(e, env),)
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
