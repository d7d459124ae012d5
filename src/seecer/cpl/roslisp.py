"""roslisp's `with-fields`, the one roslisp macro CRAM plans bind message fields with.

`(with-fields (x (y-pos y) (w (orientation w))) msg body...)` binds `x` to the field
`x` of the message, `y-pos` to its field `y` and `w` to the field `w` of its field
`orientation`, then runs the body.  It expands to roslisp's own accessor,
`(roslisp:msg-slot-value msg :field)`: no file read defines it, so each field is an
external (a value that may be anything, see `seecer.cpl.load`), which is what a message
from a ROS topic is to seecer.  The message is evaluated once, before the fields.
"""

from __future__ import annotations

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, SList, Symbol
from seecer.cpl.lowering import error, nargs
from seecer.cpl.scope import Scope
from seecer.cpl.specials import special

#: roslisp's accessor of a message field (external: no file read defines it)
ACCESSOR = ("MSG-SLOT-VALUE", "ROSLISP")


def _fields(spec: Form) -> tuple[Symbol, list[Symbol]]:
    """The variable a field spec binds and the field path it reads (outermost first)."""
    if isinstance(spec, Symbol):
        return spec, [spec]
    if isinstance(spec, SList) and len(spec.items) == 2 and isinstance(spec.items[0], Symbol):
        path = spec.items[1]
        if isinstance(path, Symbol):
            return spec.items[0], [path]
        if (
            isinstance(path, SList)
            and path.items
            and all(isinstance(p, Symbol) for p in path.items)
        ):
            return spec.items[0], [p for p in path.items if isinstance(p, Symbol)]
    raise error("a with-fields spec is NAME, (VAR FIELD) or (VAR (FIELD ...))", spec)


@special("WITH-FIELDS")
def _with_fields(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    args = nargs(form, 2, None)
    specs, message = args[0], args[1]
    if not isinstance(specs, SList):
        raise error("with-fields needs a list of field specs", specs)
    sp = form.span
    msg = Symbol(ex.fresh("MSG"), None, sp)
    accessor = Symbol(ACCESSOR[0], ACCESSOR[1], sp)
    bindings: list[Form] = [SList((msg, message), sp)]
    for spec in specs.items:
        var, path = _fields(spec)
        value: Form = msg
        for field in path:
            value = SList((accessor, value, Keyword(field.name, field.span)), spec.span)
        bindings.append(SList((var, value), spec.span))
    let = SList((Symbol("LET*", None, sp), SList(tuple(bindings), sp), *args[2:]), sp)
    return ex.expr(let, scope)
