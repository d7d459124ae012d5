"""What the search asks of the environment about the current path.

The symbolic executor decides branches on conditions over the environment's
ground atoms (`Expr`), but knows nothing of how the environment is encoded.
`ConstraintStore` is the whole contract: `seecer.verify` implements it over an
incremental DEC `Session` (and owns replaying the path's scopes there), a test
can implement it by brute force over a few atoms.

A store raises `PathStop` (seecer.symex.path) when the path cannot go on: with
`PathEnd.UNKNOWN` when the solver gives no answer, `PathEnd.INCONSISTENT` when
the path itself has no model.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from typing import Protocol, TypeVar

from seecer.symex.values import Expr

K = TypeVar("K", bound=Hashable)


class ConstraintStore(Protocol):
    def assume(self, cond: Expr) -> None:
        """Add `cond` to the constraints of the current path."""
        ...

    def satisfiable(self, cond: Expr) -> bool | None:
        """Has the current path a model in which `cond` holds? (None: no answer.)"""
        ...

    def with_models(self, conds: Mapping[K, Expr], candidates: Sequence[K]) -> list[K]:
        """The candidates whose condition holds in some model of the current path."""
        ...

    def ensure_consistent(self) -> None:
        """Return if the current path has a model; raise `PathStop` otherwise."""
        ...
