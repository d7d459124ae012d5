"""Safety violations ground one timepoint at a time, so a deep path costs O(1) per step.

The violation of a safety property at horizon h is the disjunction of its failing
instances over the timepoints 0..h. Grounding it again at every horizon costs
O(h), so a path of n timepoints cost O(n^2) (a loop of 400 performs took 31 s).
Instead a property is split into pieces (the conjuncts of its formula), and a
piece `[t, x...] body` whose time variable t occurs only as `t + c` (c an
integer) is ground per value t0 of t: a *slice*. The slice of t0 at horizon h
no longer changes once t0 + k <= h (k the largest offset c: every atom it
mentions exists, counting one more for `Happens`), so it is ground once for
good; only the last few slices are ground again at each new horizon. Pieces
of another shape (a time constant, a second time variable, `End`, a session
that re-grounds at every horizon) are ground whole at every horizon, as before.

The disjunction of all slices and whole pieces is the property's violation
(tests/test_deep_paths.py compares both groundings on the shipped examples).
"""

from __future__ import annotations

from dataclasses import dataclass

from seecer.dec import ir
from seecer.dec.cnf import GF, Node
from seecer.dec.domain import Sentence
from seecer.dec.session import Session


@dataclass(frozen=True)
class _Piece:
    """A conjunct of a safety property: ground per value of `tvar` (when set, with
    `window` the largest offset of tvar) or whole."""

    formula: ir.Formula
    tvar: str | None = None
    window: int = 0


class SafetySlices:
    """The instances of the safety properties' violations at each horizon."""

    def __init__(self, session: Session, props: list[Sentence]) -> None:
        self.session = session
        self.pieces: list[_Piece] = []
        for p in props:
            for f in _conjuncts(p.formula):
                piece = None if session.rebuild else _sliced(f)
                self.pieces.append(piece or _Piece(f))
        self._slices: dict[tuple, list[GF]] = {}  # (piece, t0, horizon or None if final)
        self._whole: dict[tuple, list[GF]] = {}  # (piece, horizon)

    def _slice(self, i: int, t0: int, h: int) -> list[GF]:
        piece = self.pieces[i]
        final = t0 + piece.window <= h
        key = (i, t0, None if final else h)
        got = self._slices.get(key)
        if got is None:
            assert piece.tvar is not None
            got = self._slices[key] = _disjuncts(
                self.session.ground(piece.formula, False, {piece.tvar: t0})
            )
        return got

    def _whole_piece(self, i: int, h: int) -> list[GF]:
        key = (i, h)
        got = self._whole.get(key)
        if got is None:
            got = self._whole[key] = _disjuncts(self.session.ground(self.pieces[i].formula, False))
        return got

    def instances(self) -> list[GF]:
        """Every instance of a violation at the session's horizon (O(h))."""
        s = self.session
        h = s.horizon
        out: list[GF] = []
        for i, piece in enumerate(self.pieces):
            if piece.tvar is None:
                out.extend(self._whole_piece(i, h))
            else:
                for t0 in range(s.tmin, h + 1):
                    out.extend(self._slice(i, t0, h))
        return out

    def new_instances(self) -> list[GF]:
        """The instances at the session's horizon h that were not instances at h-1
        (a superset of them; O(1) per sliced piece). The caller has checked the
        instances at h-1 on this path, and every clause active at h-1 is active
        at h (`Session.grows_from`)."""
        s = self.session
        h = s.horizon
        out: list[GF] = []
        for i, piece in enumerate(self.pieces):
            if piece.tvar is None:
                before = set(self._whole_piece_at(i, h - 1))
                out.extend(g for g in self._whole_piece(i, h) if g not in before)
                continue
            lo = max(s.tmin, h - piece.window - 1)
            before = set()
            for t0 in range(lo, h):
                before.update(self._slice_at(i, t0, h - 1))
            for t0 in range(lo, h + 1):
                out.extend(g for g in self._slice(i, t0, h) if g not in before)
        return out

    def _whole_piece_at(self, i: int, h: int) -> list[GF]:
        got = self._whole.get((i, h))
        if got is None:
            raise KeyError((i, h))
        return got

    def _slice_at(self, i: int, t0: int, h: int) -> list[GF]:
        """A slice as it was ground at an earlier horizon h."""
        piece = self.pieces[i]
        key = (i, t0, None if t0 + piece.window <= h else h)
        got = self._slices.get(key)
        if got is None:
            raise KeyError(key)
        return got


def _conjuncts(f: ir.Formula) -> list[ir.Formula]:
    """The conjuncts of a formula (its violation is the disjunction of theirs)."""
    if isinstance(f, ir.FAnd):
        return [g for part in f.parts for g in _conjuncts(part)]
    return [f]


def _sliced(f: ir.Formula) -> _Piece | None:
    """`[t, x...] body` as a piece ground per value of its time variable t, when t
    is a universal variable of the prefix and every time term in body is t + c."""
    variables, body = ir.strip_forall(f)
    times = [n for n, sort in variables if sort == "time"]
    if len(times) != 1:
        return None
    tvar = times[0]
    window = 0
    for term in ir.terms_of(body):
        offset = ir.time_offset(term, tvar)
        if offset is None:
            if _is_time(term):
                return None  # a time constant, another time variable, End, ...
            continue
        window = max(window, offset)
    # +1: an atom may exist one timepoint later than its time argument says
    # (Happens(e, t) needs t < h), so a slice is final one horizon later.
    window += 1
    rest = tuple((n, s) for n, s in variables if n != tvar)
    formula = ir.FQuant("forall", rest, body) if rest else body
    return _Piece(formula, tvar, window)


def _is_time(term: ir.Term) -> bool:
    if isinstance(term, ir.TVar | ir.TConst | ir.TEnd):
        return term.sort == "time"
    if isinstance(term, ir.TArith):
        return _is_time(term.left) or _is_time(term.right)
    return False


def _disjuncts(g: GF) -> list[GF]:
    """The instances of a ground violation (its top-level disjuncts)."""
    if g is False:
        return []
    if isinstance(g, Node) and g.op == "or":
        return list(g.kids)
    return [g]
