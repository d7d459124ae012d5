"""The core language the surface CPL is lowered to.

Frozen dataclasses; every node has a `span` (not part of equality).  Variable names are
resolved: a local that shadows another visible binding gets a fresh name containing
`#:` (which the reader can never produce), as do expander temporaries, so a core
program has no shadowing.  Names of globals are kept.

Values held by `Const` are runtime data: int / Fraction, str, True (T), None (NIL),
`Keyword`, `Symbol` (quoted symbols) and tuples (non-empty quoted lists); the CLOS
lowering also refers to its class and generic-function objects this way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction

from seecer.cpl.forms import Keyword, Symbol
from seecer.errors import NO_SPAN, Span

Value = int | Fraction | str | bool | None | Keyword | Symbol | tuple

DESIGNATOR_KINDS = ("action", "motion", "location", "object")


@dataclass(frozen=True)
class Const:
    """A literal value."""

    value: Value
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class VarRef:
    """Read a variable (local or global)."""

    name: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class SetVar:
    """Assign a variable; the value of the node is the assigned value."""

    name: str
    expr: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class If:
    """`(if test then else)`; `test` is true unless NIL."""

    test: Expr
    then: Expr
    else_: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Seq:
    """Evaluate in order, value of the last (NIL if empty)."""

    exprs: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Let:
    """Sequential bindings (each init sees the earlier ones), then the body."""

    bindings: tuple[tuple[str, Expr], ...]
    body: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Signature:
    """What a full lambda list (`&key`, supplied-p, ...) accepts, for arity checks.

    Such a lambda list is lowered to required parameters plus a hidden `&rest` list
    that the body's prologue takes apart (`seecer.cpl.lambdalist`); this records the
    surface shape the hidden list hides.  `keys` is None without `&key`.
    """

    positional: int
    rest: bool = False
    keys: tuple[str, ...] | None = None
    allow_other_keys: bool = False


@dataclass(frozen=True)
class Params:
    """A lambda list: required names, `&optional` (name, default) pairs, `&rest` name.

    `signature`, when set, is the surface lambda list behind a hidden `&rest`."""

    required: tuple[str, ...] = ()
    optional: tuple[tuple[str, Expr], ...] = ()
    rest: str | None = None
    signature: Signature | None = None

    def accepts(self, n: int) -> bool:
        """Whether a call with `n` arguments fits this lambda list."""
        if n < len(self.required):
            return False
        sig = self.signature
        if sig is not None:
            if sig.rest:
                return True
            if sig.keys is not None:
                return n <= sig.positional or (n - sig.positional) % 2 == 0
            return n <= sig.positional
        return self.rest is not None or n <= len(self.required) + len(self.optional)

    def describe(self) -> str:
        """`2`, `1 to 3` or `at least 1` arguments."""
        low = len(self.required)
        sig = self.signature
        if sig is not None:
            if sig.keys is not None and not sig.rest:
                return f"{low} to {sig.positional} positional and keyword"
            high = None if sig.rest else sig.positional
        else:
            high = None if self.rest is not None else low + len(self.optional)
        if high is None:
            return f"at least {low}"
        return str(low) if low == high else f"{low} to {high}"


@dataclass(frozen=True)
class Lambda:
    """An anonymous function (a closure at run time)."""

    params: Params
    body: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class FunctionRef:
    """`#'name`: the function value of a defun or builtin."""

    name: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Call:
    """Call a named function (a builtin of `BUILTINS` or a defun) or a function value."""

    fn: str | Expr
    args: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Block:
    """A named exit point; `name` None is the implicit block of loops (`return`)."""

    name: str | None
    body: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class ReturnFrom:
    """Leave the lexically enclosing block `name` with a value."""

    name: str | None
    value: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Loop:
    """`while test: body; step` — value NIL; results are read from variables afterwards."""

    test: Expr
    body: Expr
    step: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Designator:
    """`(a kind (key value) ...)`: build a designator; keys are keyword names."""

    kind: str
    props: tuple[tuple[str, Expr], ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Perform:
    """`(exe:perform d)`: the world executes the designator and returns a value."""

    designator: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Par:
    """`cpl:par`: children run concurrently; all must succeed; value NIL."""

    children: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class SeqPlan:
    """`cpl:seq`: children in order; value of the last."""

    children: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Pursue:
    """`cpl:pursue`: children run concurrently; the first to finish ends the others."""

    children: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Monitor:
    """A `whenever` (kind "whenever": `body` runs each time the fluent is found true) or
    a `wait-for` (kind "until": the monitored code ends when it is found true) watching
    code that runs concurrently with it (see `Monitored`)."""

    kind: str
    fluent: Expr  # evaluated once, when the monitored code starts
    body: Expr | None = None
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Monitored:
    """`pursue` / `par` with `whenever` or `wait-for` children, run sequentially: the
    fluents are read (and the monitors fire) where the body starts, before each perform
    inside it and where it ends; at each of those points a whenever's body may run any
    number of times and a wait-for may end the body.  Between performs nothing the
    environment sees happens, so those points give every order of the monitors'
    effects and the body's performs."""

    monitors: tuple[Monitor, ...]
    body: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class TryInOrder:
    """`cpl:try-in-order`: the value of the first child that does not fail."""

    children: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Handler:
    """One clause of with-failure-handling: condition type, variable (or None), body."""

    condition: str
    var: str | None
    body: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class WithFailureHandling:
    """Run `body`; a failure matching a clause runs its handler, which may `Retry`.

    The expander wraps this node in `Block(None, ...)`, so `(return v)` in a handler
    (or the body) leaves the form with `v`.  A handler that ends normally declines:
    the failure propagates.
    """

    clauses: tuple[Handler, ...]
    body: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Retry:
    """`(retry)` inside a handler: run the body of the enclosing with-failure-handling again."""

    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Fail:
    """`(cpl:fail ...)`: condition is a symbol (type) or string (message) expression."""

    condition: Expr
    args: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Print:
    """`print` (value: its argument) or `format` (args[0] is the control string)."""

    op: str
    args: tuple[Expr, ...]
    to_string: bool = False
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Apply:
    """`(apply fn a ... list)`: call a function value; the last argument is spread."""

    fn: Expr
    args: tuple[Expr, ...]
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Values:
    """`(values-list expr)`: the items of a list as multiple values (primary: the first)."""

    expr: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class MultipleValueList:
    """`(multiple-value-list expr)`: every value `expr` returns, as a list."""

    expr: Expr
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class UnwindProtect:
    """Run `body`, then `cleanup` however the body is left (value, return, failure)."""

    body: Expr
    cleanup: Expr
    span: Span = field(default=NO_SPAN, compare=False)


Expr = (
    Const
    | VarRef
    | SetVar
    | If
    | Seq
    | Let
    | Lambda
    | FunctionRef
    | Call
    | Block
    | ReturnFrom
    | Loop
    | Designator
    | Perform
    | Par
    | SeqPlan
    | Pursue
    | Monitored
    | TryInOrder
    | WithFailureHandling
    | Retry
    | Fail
    | Print
    | Apply
    | Values
    | MultipleValueList
    | UnwindProtect
)

NIL = Const(None)


@dataclass(frozen=True)
class FunctionDef:
    """A `defun` (or `def-cram-function`); its body is wrapped in `Block(name, ...)`."""

    name: str
    params: Params
    body: Expr
    doc: str | None = None
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class GlobalDef:
    """A `defparameter` / `defvar` (kind), initialised in program order."""

    name: str
    init: Expr
    kind: str = "defparameter"
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class Program:
    """An expanded plan file: functions by name and globals in order."""

    functions: dict[str, FunctionDef]
    globals: tuple[GlobalDef, ...] = ()
    #: functions and globals used but defined nowhere in the files read (see
    #: `seecer.cpl.load`): canonical name -> the name as the plan writes it
    externals: Mapping[str, str] = field(default_factory=dict)
    #: externals taken for macros of unread files, whose code arguments were assumed
    #: to run once: canonical name -> the assumption, located (a run that calls one
    #: cannot prove a plan Safe)
    assumed_macros: Mapping[str, str] = field(default_factory=dict)

    def function(self, name: str) -> FunctionDef:
        """The function called `name` (case-insensitive)."""
        return self.functions[name.upper()]
