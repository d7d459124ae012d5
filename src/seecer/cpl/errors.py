"""Errors of the plan-language front end."""

from __future__ import annotations

from seecer.errors import SeecerError


class CplError(SeecerError):
    """A located error in a CPL plan: bad syntax, unsupported form, unbound name, arity."""


class StepLimit(CplError):
    """The concrete interpreter ran more steps than allowed (e.g. an unbounded retry).

    `cut`, when set, says which limit stopped the run and the flag that raises it, as
    the plan verifier's reasons name it ("at depth 1000", "--max-depth")."""

    cut: tuple[str, str] | None = None
