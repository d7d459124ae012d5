"""Loading real plan code: several files or an ASDF system, packages, externals, and
every problem found (not only the first).

`load_plan_files(paths)` reads the files in order (a `.asd` stands for the files of its
`defsystem`, see `seecer.cpl.asdf`), resolves packages (`seecer.cpl.packages`) and
expands the forms.  A top-level form that does not expand is set aside with its error
and expansion goes on without it, so every problem is listed.  With an entry function,
a problem in a definition the entry never reaches is only a warning.

A function called but defined nowhere in the files read and not a built-in is an
*external*; so is a free variable.  An external function's call returns an opaque
value (`seecer.symex.externals`); an external variable is a global initialised to
one.  Every external is listed once with its first location.  Names that look like
macros (`with-...`, `do-...`, `def...`) are not taken for external functions: a macro
can do anything with its body, so it is an "unsupported" error instead.  An external
given a list that is no form (`(:key value)`) is taken for a macro whose other
arguments run once, in order, with a warning.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from seecer.cpl import core as c
from seecer.cpl.builtins import BUILTINS
from seecer.cpl.errors import CplError
from seecer.cpl.expand import Expander
from seecer.cpl.forms import Form, SList, Symbol, head_name, show
from seecer.cpl.lowering import datum
from seecer.cpl.packages import DEFINERS, Resolved, resolve
from seecer.cpl.reader import read_file
from seecer.cpl.scope import Scope
from seecer.cpl.specials import SPECIALS
from seecer.errors import Span

#: Top-level forms read as declarations and not expanded (prolog facts: a query is an
#: external call wherever a plan makes one).
DECLARATIONS = frozenset({"DEF-FACT-GROUP", "<-"})
#: Prefixes of names taken for macros, never for external functions.
MACRO_PREFIXES = ("WITH-", "DO-", "DEF")
#: The most top-level forms set aside before giving up.
MAX_PROBLEMS = 500


@dataclass(frozen=True)
class External:
    """A function or global the files read do not define: its name and first use."""

    name: str
    kind: str  # "function" or "variable"
    span: Span
    shown: str  # as written at the first use, e.g. `btr:object`


@dataclass
class Loaded:
    """What loading found: the program and every problem."""

    program: c.Program
    resolved: Resolved
    errors: list[CplError] = field(default_factory=list)
    warnings: list[CplError] = field(default_factory=list)
    externals: list[External] = field(default_factory=list)
    functions: int = 0  # definitions of functions in the files read
    supported: int = 0  # of those, the ones that expand
    entry: str | None = None  # the entry's canonical name, if one was given
    failed: set[str] = field(default_factory=set)  # names whose definitions do not expand


def load_plan_files(
    paths: Sequence[str | Path],
    features: Iterable[str] | None = None,
    entry: str | None = None,
    strict: bool = False,
) -> Loaded:
    """Read, resolve and expand the plan files; see the module docstring."""
    from seecer.cpl.asdf import source_files

    files = source_files(paths)
    forms_by_file = [read_file(path, features) for path in files]
    resolved = resolve(forms_by_file, frozenset(BUILTINS) | frozenset(SPECIALS))
    forms = [f for f in resolved.forms if head_name(f) not in DECLARATIONS]
    set_aside: dict[int, CplError] = {}
    ignored: list[CplError] = []
    while True:
        kept = [f for i, f in enumerate(forms) if i not in set_aside]
        expander = _LenientExpander(kept)
        try:
            program = expander.program()
            break
        except CplError as err:
            index = _containing(forms, err.span)
            if index is None or index in set_aside or len(set_aside) >= MAX_PROBLEMS:
                raise
            set_aside[index] = err
            if _external_toplevel(forms[index], forms, err):
                ignored.append(
                    CplError(
                        f"top-level form {show(forms[index], 40)} of an external ignored "
                        "(an external has no effect on the environment)",
                        forms[index].span,
                    )
                )
    entry_name = resolved.function_name(entry) if entry is not None else None
    defined = {i: _defined(forms[i]) for i in set_aside}
    failed_names = {name for name in defined.values() if name is not None}
    externals = [
        e for e in expander.externals.values() if e.name not in failed_names or e.kind != "function"
    ]
    program = dataclasses.replace(
        program,
        globals=program.globals + tuple(expander.external_globals()),
        externals={n: n.lower() for n in failed_names}
        | {e.name: e.shown.lower() for e in externals},
        assumed_macros=dict(expander.assumed_macros),
    )
    loaded = Loaded(program, resolved, externals=externals, entry=entry_name, failed=failed_names)
    reach = reachable(program, entry_name) if entry_name is not None else None
    ignored_spans = {w.span for w in ignored}
    loaded.warnings.extend(ignored)
    loaded.warnings.extend(expander.arity_warnings)
    loaded.warnings.extend(expander.lang.warnings)
    for index in sorted(set_aside):
        err = set_aside[index]
        name = defined[index]
        if forms[index].span in ignored_spans:
            continue
        if reach is not None and name is not None and name not in reach:
            loaded.warnings.append(
                CplError(f"{err.message} (not reachable from the entry)", err.span)
            )
        else:
            loaded.errors.append(err)
    loaded.functions = sum(1 for f in forms if head_name(f) in _FUNCTION_DEFINERS)
    loaded.supported = loaded.functions - sum(
        1 for i in set_aside if head_name(forms[i]) in _FUNCTION_DEFINERS
    )
    if strict:
        used = reach if reach is not None else None
        for ext in externals:
            if used is None or ext.name in used:
                what = "function" if ext.kind == "function" else "variable"
                loaded.errors.append(CplError(f"external {what} {ext.shown} (--strict)", ext.span))
    loaded.errors.sort(key=lambda e: _position(e.span))
    return loaded


_FUNCTION_DEFINERS = frozenset(
    {"DEFUN", "DEF-CRAM-FUNCTION", "DEF-TOP-LEVEL-CRAM-FUNCTION", "DEFMACRO", "DEFMETHOD"}
)


class _LenientExpander(Expander):
    """The expander, with undefined functions and free variables taken as externals."""

    def __init__(self, forms: Sequence[Form]) -> None:
        super().__init__(forms)
        self.externals: dict[str, External] = {}
        # externals taken for macros of unread files (see `call`): name -> why
        self.assumed_macros: dict[str, str] = {}
        self.defer_arity = True

    def check_arity(self, head: Symbol, n: int, form: Form) -> None:
        name = head.name
        # MAKE-INSTANCE reaches here only for a class no file read defines (see
        # seecer.cpl.clos): that class's constructor is an external like its other code
        special = name in SPECIALS and name != "MAKE-INSTANCE"
        if name in self.functions or name in BUILTINS or special:
            super().check_arity(head, n, form)
            return
        if name.rpartition("::")[2].startswith(MACRO_PREFIXES):
            raise CplError(
                f"unsupported form {show(head)}: an unknown macro (in {show(form)})", form.span
            )
        if name not in self.externals:
            self.externals[name] = External(name, "function", form.span, show(head))

    def call(self, head: Symbol, args: Sequence[Form], scope: Scope, form: Form) -> c.Expr:
        """A call of an external whose arguments include a list that is no form (`(:key
        value ...)`): the operator must be a macro of an unread file.  That list is data;
        the other arguments run once, in order, and a warning says so."""
        name = head.name
        known = name in self.functions or name in BUILTINS or name in SPECIALS
        data = [a for a in args if _not_a_form(a)]
        if known or not data or name in self.lang.macros:
            return super().call(head, args, scope, form)
        self.check_arity(head, len(args), form)  # an external, or an unknown-macro error
        self.assumed_macros.setdefault(
            name,
            f"{form.span}: {show(head)} was taken for a macro of an unread file whose other"
            " arguments run once, in order (they may run another number of times)",
        )
        self.arity_warnings.append(
            CplError(
                f"{show(head)} is defined in no file read and is given {show(data[0], 40)},"
                " which is not a form: taken for an external macro whose other arguments"
                " run once, in order",
                form.span,
            )
        )
        exprs = tuple(
            c.Const(datum(a), a.span) if _not_a_form(a) else self.expr(a, scope) for a in args
        )
        return c.Call(name, exprs, form.span)

    def unknown_function(self, name: Symbol, form: Form) -> None:
        if name.name not in self.externals:
            self.externals[name.name] = External(name.name, "function", form.span, show(name))

    def variable(self, form: Symbol, scope: Scope) -> str:
        if form.name in scope.vars or form.name in self.globals:
            return super().variable(form, scope)
        if form.name not in self.externals:
            self.externals[form.name] = External(form.name, "variable", form.span, show(form))
        return form.name

    def external_globals(self) -> list[c.GlobalDef]:
        """A global per external variable, initialised by a call of its external."""
        return [
            c.GlobalDef(e.name, c.Call(e.name, (), e.span), "defvar", e.span)
            for e in self.externals.values()
            if e.kind == "variable"
        ]


def _not_a_form(form: Form) -> bool:
    """A list that cannot be evaluated: its head is a keyword, number, string or a list
    (other than a lambda expression)."""
    if not isinstance(form, SList) or not form.items:
        return False
    head = form.items[0]
    if isinstance(head, SList):
        return head_name(head) != "LAMBDA"
    return not isinstance(head, Symbol)


def _external_toplevel(form: Form, forms: Sequence[Form], err: CplError) -> bool:
    """A top-level call of an external function or macro (`(register-ros-init-function
    init)`, a library's `def...` macro): nothing the plan defines or seecer implements."""
    if not err.message.startswith("unsupported top-level form"):
        return False
    head = form.items[0] if isinstance(form, SList) and form.items else None
    if not isinstance(head, Symbol) or head.name in DEFINERS:
        return False
    if head.name in SPECIALS or head.name in BUILTINS:
        return False
    return all(_defined(f) != head.name for f in forms)


def _defined(form: Form) -> str | None:
    """The name a top-level definition defines (its canonical name), if any."""
    if head_name(form) not in DEFINERS or not isinstance(form, SList) or len(form.items) < 2:
        return None
    target = form.items[1]
    if isinstance(target, SList) and target.items:
        target = target.items[0]
    return target.name if isinstance(target, Symbol) else None


def _position(span: Span | None) -> tuple[str, int, int]:
    return (span.file, span.line, span.column) if span is not None else ("", 0, 0)


def _containing(forms: Sequence[Form], span: Span | None) -> int | None:
    """The index of the top-level form whose text holds `span` (forms are in file order)."""
    if span is None:
        return None
    best = None
    for i, form in enumerate(forms):
        s = form.span
        if s.file == span.file and (s.line, s.column) <= (span.line, span.column):
            best = i
    return best


def reachable(program: c.Program, entry: str) -> set[str]:
    """The names of functions and globals the entry may reach (calls, `#'`, references),
    through the initialisers of every global (they run before the entry)."""
    seen: set[str] = set()
    todo: list[Any] = [g.init for g in program.globals]
    todo.append(c.Call(entry, ()))
    while todo:
        node = todo.pop()
        if isinstance(node, c.Call | c.FunctionRef | c.VarRef):
            name = node.fn if isinstance(node, c.Call) else node.name
            if isinstance(name, str) and name not in seen:
                seen.add(name)
                fn = program.functions.get(name)
                if fn is not None:
                    todo.append(fn)
        if dataclasses.is_dataclass(node) and not isinstance(node, type):
            for f in dataclasses.fields(node):
                value = getattr(node, f.name)
                if isinstance(value, tuple | list):
                    todo.extend(value)
                elif dataclasses.is_dataclass(value) or isinstance(value, c.Call):
                    todo.append(value)
        elif isinstance(node, tuple | list):
            todo.extend(node)
    return seen
