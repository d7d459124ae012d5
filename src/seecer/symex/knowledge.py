"""What a path already implies about atoms, to decide forced branches without a solver.

Every condition a path assumes is in the solver; the literals it plainly implies
(an assumed atom, the parts of an assumed conjunction, the negated parts of a
refuted disjunction) are also recorded here. A later branch whose condition is
already true (or false) under these literals has one feasible side only, so it
needs no solver call: the opposite side contradicts constraints the path has
asserted. This is an under-approximation of what the solver knows (three-valued
evaluation, no search), so it never decides a branch the solver would not.
"""

from __future__ import annotations

from seecer.symex.values import Expr


class Knowledge:
    """Literals implied by the conditions assumed on the current path."""

    def __init__(self) -> None:
        self.atoms: dict[Expr, bool] = {}
        self.decided: dict[Expr, bool] = {}
        self.open: dict[Expr, int] = {}  # undecided, as of this many literals

    def _set(self, atom: Expr, value: bool) -> None:
        # A second, opposite value would mean the path contradicts itself; the
        # first is kept and the solver finds the contradiction at the path's end.
        self.atoms.setdefault(atom, value)

    def learn(self, expr: Expr, value: bool = True) -> None:
        """Record the literals that `expr == value` implies."""
        kind = expr.kind
        if kind == "atom":
            self._set(expr, value)
        elif kind == "not":
            self.learn(expr.arg, not value)
        elif (kind == "and" and value) or (kind == "or" and not value):
            for part in expr.arg:
                self.learn(part, value)
        elif kind in ("and", "or"):
            # A clause: learn its last open part once all others are settled.
            open_parts = []
            for part in expr.arg:
                v = self.value(part)
                if v is None:
                    open_parts.append(part)
                elif v == value:
                    return  # already satisfied
            if len(open_parts) == 1:
                self.learn(open_parts[0], value)

    def value(self, expr: Expr) -> bool | None:
        """True/False when the recorded literals decide `expr`, else None.

        Literals are only ever added on a path, so a decided value stays decided
        (kept in `decided`); an open one is re-evaluated only after new literals.
        """
        kind = expr.kind
        if kind == "atom":
            return self.atoms.get(expr)
        if kind == "const":
            return bool(expr.arg)
        v = self.decided.get(expr)
        if v is not None:
            return v
        if self.open.get(expr) == len(self.atoms):
            return None
        if kind == "not":
            v = self.value(expr.arg)
            result = None if v is None else not v
        else:
            decisive = kind == "or"  # the part value that decides the junction
            result = not decisive
            for part in expr.arg:
                v = self.value(part)
                if v is decisive:
                    result = decisive
                    break
                if v is None:
                    result = None
        if result is None:
            self.open[expr] = len(self.atoms)
        else:
            self.decided[expr] = result
        return result
