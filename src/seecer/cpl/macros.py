"""`defmacro`: a macro is a function from its call form to a new form, run in the
concrete interpreter at expansion time.

The macro's lambda list (with `&whole`, `&optional`, `&rest`/`&body`, `&key`,
nested patterns) destructures the call form's arguments, given as quoted data; its
body computes the expansion (usually with backquote) from builtins, specials and the
macros defined before it.  The resulting value is turned back into forms located at
the call, and expanded again in the call's scope.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from seecer.cpl import core as c
from seecer.cpl import lambdalist
from seecer.cpl.context import ExpansionContext
from seecer.cpl.errors import CplError
from seecer.cpl.forms import Form, Keyword, Number, SList, String, Symbol
from seecer.cpl.lowering import datum, error, let, nargs, symbol
from seecer.cpl.scope import Scope
from seecer.errors import Span

MAX_DEPTH = 200  # nested expansions before a macro is taken to expand forever


@dataclass(frozen=True)
class Macro:
    """A defined macro: the core function that computes an expansion."""

    name: str
    function: c.FunctionDef


def define(ex: ExpansionContext, form: SList) -> Macro:
    """Compile `(defmacro name lambda-list body...)`."""
    args = nargs(form, 2, None)
    name = symbol(args[0], "a macro name").name
    ll = lambdalist.parse(args[1], "macro")
    body_forms = list(args[2:])
    if len(body_forms) > 1 and isinstance(body_forms[0], String):
        body_forms.pop(0)
    whole = ex.fresh("FORM")
    tail = ex.fresh("ARGS")
    scope = Scope().with_block(name)
    sp = form.span
    bindings: list[tuple[str, c.Expr]] = [(tail, c.Call("CDR", (c.VarRef(whole, sp),), sp))]
    if ll.whole is not None:
        core, scope = ex.bind(scope, ll.whole)
        bindings.append((core, c.VarRef(whole, sp)))
    inner = lambdalist.LambdaList(
        ll.form, ll.required, ll.optional, ll.rest, ll.keys, ll.allow_other_keys, ll.aux, None
    )
    scope = lambdalist.destructure(ex, inner, tail, scope, name, bindings)
    body = c.Block(name, let(bindings, ex.body(body_forms, scope, form), sp), sp)
    fn = c.FunctionDef(f"{name} (macro)", c.Params((whole,)), body, None, sp)
    return Macro(name, fn)


def expand(ex: ExpansionContext, macro: Macro, form: SList) -> Form:
    """The expansion of one call of `macro`, located at the call."""
    from seecer.cpl.interp import CplFailure, Interpreter

    state = ex.lang
    if state.macro_depth >= MAX_DEPTH:
        raise error(f"macro {macro.name} expands more than {MAX_DEPTH} times in a row", form)
    functions = {m.function.name: m.function for m in state.macros.values()}
    interp = Interpreter(c.Program(functions), _NoWorld())
    try:
        value = interp.apply(macro.function.name, [datum(form)], form.span)
    except CplFailure as failure:
        raise error(f"macro {macro.name} signalled {failure.failure.type}", form) from failure
    except CplError as exc:
        raise error(f"while expanding macro {macro.name}: {exc.message}", form) from exc
    return to_form(value, form.span, macro.name)


def expand_in(ex: ExpansionContext, macro: Macro, form: SList, scope: Scope) -> c.Expr:
    """Expand a macro call and the expansion (depth-limited)."""
    expansion = expand(ex, macro, form)
    ex.lang.macro_depth += 1
    try:
        return ex.expr(expansion, scope)
    finally:
        ex.lang.macro_depth -= 1


def to_form(value: Any, span: Span, name: str) -> Form:
    """Run-time data as source forms (the expansion of a macro)."""
    if value is None:
        return Symbol("NIL", None, span)
    if value is True:
        return Symbol("T", None, span)
    if isinstance(value, int | Fraction):
        return Number(value, "", span)
    if isinstance(value, str):
        return String(value, span)
    if isinstance(value, Keyword):
        return Keyword(value.name, span)
    if isinstance(value, Symbol):
        return Symbol(value.name, value.package, span)
    if isinstance(value, tuple):
        return SList(tuple(to_form(v, span, name) for v in value), span)
    raise CplError(f"macro {name} expanded into {value!r}, which is not code", span)


class _NoWorld:
    """Macro bodies run at expansion time: there is no robot to perform anything."""

    def perform(self, designator: dict[str, Any]) -> Any:
        raise CplError(f"a macro performed {designator} while expanding")
