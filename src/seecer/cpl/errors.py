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


class NotModelled(StepLimit):
    """A run reached something seecer does not model (a whenever that never returns,
    a write into a list that may be shared): the path is cut (verdict Unknown), and the
    verifier's reason names it and where (`locate`)."""

    def locate(self, span: object) -> None:
        """Place the cut at the call that raised it."""
        if self.span is None:
            self.span = span  # type: ignore[assignment]
        self.cut = (f"at {self.span}: {self.message}", "")
