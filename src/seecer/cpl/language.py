"""The Common Lisp layer over the CPL core: per-program state of the expander and the
top-level pass that runs before functions are declared.

`normalize` turns a file's top-level forms into the `defun` / `defparameter` forms
the expander declares: `progn` and `eval-when` are flattened; `defmacro` defines a
macro (`macros.py`) and a macro call at top level is expanded; `defclass`,
`defgeneric`, `defmethod`, `defstruct` and `define-condition` become defuns
(`clos.py`); the Lisp prelude (`prelude.py`: `remove-if`, `reduce`, `sort`, `pi`, ...)
contributes the definitions the program mentions and does not define itself.

Importing this module registers the special forms of `clforms.py`, `cplforms.py`,
`places.py` and the other form modules.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from seecer.cpl import (  # noqa: F401
    clforms,
    clos,
    cplforms,
    crammacros,
    designators,
    macros,
    places,
    prelude,
    roslisp,
    structs,
)
from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.errors import CplError
from seecer.cpl.forms import Form, SList, Symbol, head_name
from seecer.cpl.lispobjects import LispClass
from seecer.cpl.lowering import error
from seecer.cpl.scope import Scope
from seecer.cpl.toplevel import DEFUNS, IGNORED


@dataclass
class LangState:
    """What the Lisp layer knows while one program is expanded."""

    macros: dict[str, macros.Macro] = field(default_factory=dict)
    classes: dict[str, LispClass] = field(default_factory=dict)
    generics: dict[str, clos.Generic] = field(default_factory=dict)
    #: core variable of a local function -> its parameters (arity checks)
    local_params: dict[str, c.Params] = field(default_factory=dict)
    macro_depth: int = 0
    #: forms seecer only partly explores (a pursue's other children): warnings the
    #: loader reports with the files' problems
    warnings: list[CplError] = field(default_factory=list)

    def head(self, ex: ExpansionContext, head: Symbol, form: SList, scope: Scope) -> c.Expr | None:
        """A call of a local function or a macro, expanded; None for anything else."""
        local = scope.functions.get(head.name)
        if local is not None:
            params = self.local_params.get(local)
            n = len(form.items) - 1
            if params is not None and not params.accepts(n):
                raise error(f"{head.name} expects {params.describe()} arguments, got {n}", form)
            fn = c.VarRef(local, head.span)
            return c.Call(fn, ex.exprs(form.items[1:], scope), form.span)
        macro = self.macros.get(head.name)
        if macro is not None:
            return macros.expand_in(ex, macro, form, scope)
        return None


def normalize(ex: ExpansionContext, forms: list[Form]) -> list[Form]:
    """The program's top-level forms as defuns and globals (see the module docstring)."""
    out: list[Form] = []
    for form in forms:
        _toplevel(ex, form, out)
    out.extend(clos.generic_functions(ex))
    return prelude.definitions(out) + out


def _toplevel(ex: ExpansionContext, form: Form, out: list[Form]) -> None:
    name = head_name(form)
    if not isinstance(form, SList) or name is None:
        out.append(form)
        return
    if name in ("PROGN", "LOCALLY"):
        for item in form.items[1:]:
            _toplevel(ex, item, out)
    elif name == "EVAL-WHEN":
        for item in form.items[2:]:
            _toplevel(ex, item, out)
    elif name == "DEFMACRO":
        macro = macros.define(ex, form)
        ex.lang.macros[macro.name] = macro
    elif name in ex.lang.macros:
        expansion = macros.expand(ex, ex.lang.macros[name], form)
        ex.lang.macro_depth += 1
        try:
            if ex.lang.macro_depth > macros.MAX_DEPTH:
                raise error(f"macro {name} expands more than {macros.MAX_DEPTH} times", form)
            _toplevel(ex, expansion, out)
        finally:
            ex.lang.macro_depth -= 1
    elif name == "DEFCLASS":
        out.extend(clos.defclass(ex, form))
    elif name == "DEFGENERIC":
        out.extend(clos.defgeneric(ex, form))
    elif name == "DEFMETHOD":
        out.extend(clos.defmethod(ex, form))
    elif name == "DEFSTRUCT":
        out.extend(structs.defstruct(ex, form))
    elif name == "DEFINE-CONDITION":
        out.extend(structs.define_condition(ex, form))
    elif name in DEFUNS and len(form.items) > 1 and isinstance(form.items[1], SList):
        # (defun (setf name) (value args...) body)
        renamed = Symbol(clos.function_name(form.items[1]), None, form.items[1].span)
        out.append(SList((form.items[0], renamed, *form.items[2:]), form.span))
    elif name in ("LET", "LET*") and _let_over_globals(form):
        # (let ((y -0.38)) (defparameter *poses* `((0 ,y)))): each global's value is
        # computed in the let (its bindings are literals: evaluating them again is the same)
        for item in form.items[2:]:
            assert isinstance(item, SList)
            init = SList((form.items[0], form.items[1], *item.items[2:3]), item.span)
            out.append(SList((*item.items[:2], init, *item.items[3:]), item.span))
    elif name not in IGNORED:
        out.append(form)


_GLOBAL_DEFINERS = ("DEFPARAMETER", "DEFVAR", "DEFCONSTANT")


def _literal(form: Form) -> bool:
    if isinstance(form, SList):
        return head_name(form) == "QUOTE"
    return not isinstance(form, Symbol) or form.name in ("T", "NIL")


def _let_over_globals(form: SList) -> bool:
    """A top-level let of literal bindings around global definitions (with values) only."""
    if len(form.items) < 3 or not isinstance(form.items[1], SList):
        return False
    for b in form.items[1].items:
        if isinstance(b, SList) and (len(b.items) > 2 or not all(map(_literal, b.items[1:]))):
            return False
    return all(
        head_name(item) in _GLOBAL_DEFINERS and isinstance(item, SList) and len(item.items) >= 3
        for item in form.items[2:]
    )
