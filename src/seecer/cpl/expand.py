"""Expand-and-check: lower surface CPL forms to the core language of `core.py`.

Everything that can be found before running is found here and raised as a located
`CplError`: unsupported forms, unknown functions, unbound variables, wrong arities,
`return` outside a block, `(retry)` outside a handler.
"""

from __future__ import annotations

from collections.abc import Sequence

from seecer.cpl import core as c
from seecer.cpl import lambdalist
from seecer.cpl.builtins import BUILTINS, arity_text
from seecer.cpl.errors import CplError
from seecer.cpl.forms import Form, Keyword, Number, SList, String, Symbol, head_name, show
from seecer.cpl.lambdalist import LambdaList
from seecer.cpl.language import LangState, normalize
from seecer.cpl.lowering import error, let, nargs, seq, symbol
from seecer.cpl.scope import Scope
from seecer.cpl.specials import SPECIALS
from seecer.cpl.toplevel import DEFUNS, GLOBAL_DEFS, IGNORED


def expand_program(forms: Sequence[Form]) -> c.Program:
    """Expand a file's top-level forms into a `Program`."""
    return Expander(forms).program()


def expand_expr(form: Form, variables: Sequence[str] = ()) -> c.Expr:
    """Expand one expression with the given (upper-case) variable names bound; for tests."""
    ex = Expander([])
    scope = Scope()
    for name in variables:
        scope = scope.with_var(name, name)
    return ex.expr(form, scope)


class Expander:
    """Expands the forms of one program; holds the names defined at top level.

    The special forms see it as a `context.ExpansionContext` (they do not import this
    module); tests/test_cpl_context.py checks that it implements that protocol."""

    def __init__(self, forms: Sequence[Form]) -> None:
        self.forms = list(forms)
        self.functions: dict[str, c.Params] = {}
        self.globals: set[str] = set()
        self._counter = 0
        self.lang = LangState()
        #: when set, a call of a known function with the wrong number of arguments is a
        #: warning kept here and an error only when it runs (see `call`)
        self.defer_arity = False
        self.arity_warnings: list[CplError] = []

    # ------------------------------------------------------------ names
    def fresh(self, base: str) -> str:
        """A variable name no source program can mention."""
        self._counter += 1
        return f"#:{base}.{self._counter}"

    def bind(self, scope: Scope, form: Form) -> tuple[str, Scope]:
        """Bind the variable `form` lexically: its core name and the new scope."""
        sym = symbol(form, "a variable name")
        if sym.name in self.globals:
            raise error(f"cannot bind global variable {sym.name} (dynamic binding)", sym)
        core = self.fresh(sym.name) if sym.name in scope.vars else sym.name
        return core, scope.with_var(sym.name, core)

    def variable(self, form: Symbol, scope: Scope) -> str:
        """The core name of a variable reference, or an unbound-variable error."""
        if form.name in scope.vars:
            return scope.vars[form.name]
        if form.name in self.globals:
            return form.name
        raise error(f"unbound variable {form.name}", form)

    # ------------------------------------------------------------ top level
    def program(self) -> c.Program:
        """Collect names first (so calls may precede definitions), then expand bodies."""
        self.forms = normalize(self, self.forms)
        raw: dict[str, tuple[SList, LambdaList]] = {}
        for form in self.forms:
            name = head_name(form)
            if not isinstance(form, SList) or name is None:
                raise error(f"unsupported top-level form {show(form)}", form)
            if name in DEFUNS:
                fname, params = self._declare_function(form)
                raw[fname] = (form, params)
            elif name in GLOBAL_DEFS:
                args = nargs(form, 1, 3)
                gname = symbol(args[0], "a variable name").name
                self.globals.add(gname)
            elif name not in IGNORED:
                raise error(f"unsupported top-level form {show(form)}", form)
        functions: dict[str, c.FunctionDef] = {}
        globals_: list[c.GlobalDef] = []
        for form in self.forms:
            assert isinstance(form, SList)
            name = head_name(form)
            if name in DEFUNS:
                fname = symbol(form.items[1], "a function name").name
                functions[fname] = self._function(form, fname, raw[fname][1])
            elif name in GLOBAL_DEFS:
                args = form.items[1:]
                gname = symbol(args[0], "a variable name").name
                init = self.expr(args[1], Scope()) if len(args) > 1 else c.NIL
                kind = "defvar" if name == "DEFVAR" else "defparameter"
                globals_.append(c.GlobalDef(gname, init, kind, form.span))
        return c.Program(functions, tuple(globals_))

    def _declare_function(self, form: SList) -> tuple[str, LambdaList]:
        args = nargs(form, 2, None)
        name = symbol(args[0], "a function name")
        if name.name in self.functions:
            raise error(f"function {name.name} is defined twice", name)
        if name.name in BUILTINS or name.name in SPECIALS:
            raise error(f"cannot redefine the builtin {name.name}", name)
        params = self.lambda_list(args[1])
        self.functions[name.name] = lambdalist.arity(params)
        return name.name, params

    def _function(self, form: SList, name: str, raw: LambdaList) -> c.FunctionDef:
        body_forms = list(form.items[3:])
        doc = None
        if len(body_forms) > 1 and isinstance(body_forms[0], String):
            doc = body_forms[0].value
            body_forms.pop(0)
        params, scope, prologue = lambdalist.lower(self, raw, Scope().with_block(name), name)
        body = c.Block(
            name, let(prologue, self.body(body_forms, scope, form), form.span), form.span
        )
        return c.FunctionDef(name, params, body, doc, form.span)

    def lambda_list(self, form: Form) -> LambdaList:
        """An ordinary lambda list (`seecer.cpl.lambdalist`)."""
        return lambdalist.parse(form, "function")

    # ------------------------------------------------------------ expressions
    def body(self, forms: Sequence[Form], scope: Scope, where: Form) -> c.Expr:
        """An implicit progn; leading `(declare ...)` forms are skipped."""
        forms = list(forms)
        while forms and head_name(forms[0]) == "DECLARE":
            forms.pop(0)
        if not forms:
            return c.Const(None, where.span)
        return seq([self.expr(f, scope) for f in forms], where.span)

    def expr(self, form: Form, scope: Scope) -> c.Expr:
        """Expand one form in `scope`."""
        if isinstance(form, Number | String):
            return c.Const(form.value, form.span)
        if isinstance(form, Keyword):
            return c.Const(Keyword(form.name), form.span)
        if isinstance(form, Symbol):
            if form.name == "NIL":
                return c.Const(None, form.span)
            if form.name == "T":
                return c.Const(True, form.span)
            return c.VarRef(self.variable(form, scope), form.span)
        if not form.items:
            return c.Const(None, form.span)
        if form.tail is not None:
            raise error(f"a dotted list is not a form: {show(form)}", form)
        head = form.items[0]
        if isinstance(head, Symbol):
            hooked = self.lang.head(self, head, form, scope)  # local functions, macros
            if hooked is not None:
                return hooked
            special = SPECIALS.get(head.name)
            if special is not None:
                return special(self, form, scope)
            return self.call(head, form.items[1:], scope, form)
        if head_name(head) == "LAMBDA":
            fn = self.expr(head, scope)
            return c.Call(fn, self.exprs(form.items[1:], scope), form.span)
        raise error(f"illegal function call {show(form)}", form)

    def exprs(self, forms: Sequence[Form], scope: Scope) -> tuple[c.Expr, ...]:
        return tuple(self.expr(f, scope) for f in forms)

    def call(self, head: Symbol, args: Sequence[Form], scope: Scope, form: Form) -> c.Expr:
        """A call of a named function, arity-checked.

        With `defer_arity` (as `seecer.cpl.load` reads plan files), a known function called
        with the wrong number of arguments is not an error of the whole file: as in Common
        Lisp (SBCL only warns when it compiles such a call), the call signals a PROGRAM-ERROR
        when it runs, after its arguments are evaluated, and
        code that never reaches it is unaffected.
        """
        problem = self.arity_problem(head.name, len(args)) if self.defer_arity else None
        if problem is not None:
            self.arity_warnings.append(
                CplError(f"{problem}: it signals an error when run", form.span)
            )
            message = c.Const(Symbol("PROGRAM-ERROR"), form.span)
            text = problem.replace("~", "~~")
            control = (c.Const(Keyword("FORMAT-CONTROL"), form.span), c.Const(text, form.span))
            cond = c.Call("MAKE-CONDITION", (message, *control), form.span)
            return c.Seq((*self.exprs(args, scope), c.Fail(cond, (), form.span)), form.span)
        self.check_arity(head, len(args), form)
        lambdalist.check_keywords(head.name, self.functions.get(head.name), args, form)
        return c.Call(head.name, self.exprs(args, scope), form.span)

    def unknown_function(self, name: Symbol, form: Form) -> None:
        """`#'name` of a function defined nowhere (an error here; see `seecer.cpl.load`)."""
        raise error(f"unknown function {name.name}", form)

    def arity_problem(self, name: str, n: int) -> str | None:
        """Why the known function `name` does not take `n` arguments (None: it does, or unknown)."""
        if name in self.functions:
            params = self.functions[name]
            if not params.accepts(n):
                return f"{name} expects {params.describe()} arguments, got {n}"
        elif name in BUILTINS:
            low, high = BUILTINS[name]
            if n < low or (high is not None and n > high):
                return f"{name} expects {arity_text(name)} arguments, got {n}"
        return None

    def check_arity(self, head: Symbol, n: int, form: Form) -> None:
        """Raise unless `head` names a known function that accepts `n` arguments."""
        name = head.name
        problem = self.arity_problem(name, n)
        if problem is not None:
            raise error(problem, form)
        if name not in self.functions and name not in BUILTINS:
            raise error(f"unknown function or unsupported form {name} in {show(form)}", form)
