"""What a special form may ask of the expander: the `ExpansionContext` protocol.

The special forms and macros (`specials.py`, `clforms.py`, `places.py`, `clos.py`,
`macros.py`, `loopmacro.py`, ...) lower a form by calling back into the expander that
found it. They see it through this protocol, not through `expand.Expander` (which
imports them to dispatch on a head), so the contract is written down in one place and
the special-form modules do not import `expand.py`. `expand.Expander` implements it;
`tests/test_layers.py` checks that the members listed here are exactly those the
special-form modules use.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:  # types only: these modules import this one at run time
    from seecer.cpl import core as c
    from seecer.cpl.forms import Form, Symbol
    from seecer.cpl.lambdalist import LambdaList
    from seecer.cpl.language import LangState
    from seecer.cpl.scope import Scope


@runtime_checkable
class ExpansionContext(Protocol):
    """The expander of one program, as the special forms use it."""

    #: the program's top-level functions and their parameters (arity checks)
    functions: dict[str, c.Params]
    #: the program's global (special) variables
    globals: set[str]
    #: what the Lisp layer knows: macros, classes, generics, local functions
    lang: LangState

    def fresh(self, base: str) -> str:
        """A variable name no source program can mention."""
        ...

    def bind(self, scope: Scope, form: Form) -> tuple[str, Scope]:
        """Bind the variable `form` lexically: its core name and the new scope."""
        ...

    def variable(self, form: Symbol, scope: Scope) -> str:
        """The core name of a variable reference, or an unbound-variable error."""
        ...

    def lambda_list(self, form: Form) -> LambdaList:
        """An ordinary lambda list."""
        ...

    def body(self, forms: Sequence[Form], scope: Scope, where: Form) -> c.Expr:
        """An implicit progn; leading `(declare ...)` forms are skipped."""
        ...

    def expr(self, form: Form, scope: Scope) -> c.Expr:
        """Expand one form in `scope`."""
        ...

    def exprs(self, forms: Sequence[Form], scope: Scope) -> tuple[c.Expr, ...]:
        """Expand each form in `scope`."""
        ...

    def call(self, head: Symbol, args: Sequence[Form], scope: Scope, form: Form) -> c.Expr:
        """A call of a named function, arity-checked."""
        ...

    def unknown_function(self, name: Symbol, form: Form) -> None:
        """`#'name` of a function defined nowhere."""
        ...

    def arity_problem(self, name: str, n: int) -> str | None:
        """Why the known function `name` does not take `n` arguments (None: it does)."""
        ...

    def check_arity(self, head: Symbol, n: int, form: Form) -> None:
        """Raise unless `head` names a known function that accepts `n` arguments."""
        ...
