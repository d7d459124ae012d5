"""Is an empty timepoint invisible to a DEC theory? A sound, conservative check.

The plan verifier merges the two sides of a branch where one side performs fewer
actions by padding the shorter side with empty timepoints (no event happens
there). That is exact only when inserting such a timepoint changes nothing the
theory or the properties can see; `empty_timepoint_visible` proves it or says
which sentence (or declaration) may see the pad. It reads the typed sentences
only (no grounding, no solving), so it takes a few milliseconds.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from seecer.dec import ir
from seecer.dec.domain import Domain, Sentence
from seecer.dec.errors import DecSemanticError
from seecer.dec.exclusion import exclusion_sentences
from seecer.dec.syntax import NO_SPAN, Span

STATE = ("HoldsAt", "ReleasedAt")
# Atoms that are about what happens at their timepoint (Initiates and Terminates
# outside an effect axiom are their effect axioms' conditions, which may say so).
EVENT = ("Happens", "Initiates", "Terminates")
EFFECT_HEADS = ("Initiates", "Terminates", "Releases", "Trajectory", "AntiTrajectory")
RELEASE = ("Releases", "Trajectory", "AntiTrajectory", "Clipped", "Declipped")
# More clauses than this in one sentence's CNF: refuse rather than spend the time.
MAX_CLAUSES = 512

Literal = tuple[ir.Formula, bool]


class Visible(Exception):
    """A reason why an empty timepoint may be visible (raised while checking)."""


def empty_timepoint_visible(dom: Domain, properties: Sequence[Sentence]) -> str | None:
    """None when an empty timepoint is provably invisible to `dom`'s theory and to
    `properties`; otherwise why not, naming the first sentence (or declaration) that
    may see it, with its file:line:column.

    Meaning. Let N be a narrative (Happens facts fixing exactly what happens at
    timepoints 0..H-1, as the verifier fixes them; `completion Happens` is set
    aside, as the verifier does) and N^k the narrative with an empty timepoint
    inserted at k (0 <= k <= H: every Happens at t >= k moved to t+1, horizon
    H+1). None means: (a) every model M of theory+N gives a model of theory+N^k by
    repeating M's state at k (HoldsAt, ReleasedAt and every other time-indexed atom
    at k+1 as at k, later ones shifted by one); (b) every model of theory+N^k has
    state k+1 equal to state k and arises that way from a model of theory+N; (c)
    each property (safety: at every timepoint; goal: at End) has the same truth
    value in M and in the padded model. So padded and unpadded runs have the same
    models up to the pad, and the same verdicts.

    Sufficient conditions checked (per sentence, effect axioms and the sentences of
    `mutex`/`xor` included, and per clause of each sentence's CNF, v its one time
    variable): time arguments are only v, v+1, the first timepoint and End, the
    constants only in state atoms; no event atom at v+1; a clause mentioning v+1
    or an event atom is true at an empty timepoint (a negative Happens literal, or
    complementary once v+1 reads as v); a state-only clause sits in a sentence
    whose last instance is not dropped at the horizon; no released fluent (no
    noninertial, manualrelease, Releases or trajectory); a time-indexed predicate
    is defined from the state at its own timepoint by a Happens-free `<->`.
    """
    checker = _Checker(dom)
    try:
        checker.declarations()
        for s in dom.sentences:
            checker.sentence(s, _describe(s, "sentence"))
        try:
            generated = exclusion_sentences(dom)
        except DecSemanticError as exc:
            return f"{exc}"
        for s in generated:
            checker.sentence(s, s.name or "mutex/xor")
        for p in properties:
            checker.sentence(p, _describe(p, p.kind))
    except Visible as why:
        return str(why)
    return None


def _describe(s: Sentence, kind: str) -> str:
    return f"{kind} {s.name}" if s.name else kind


def _at(span: Span, fallback: Span) -> Span:
    return fallback if span == NO_SPAN or span.line == 0 else span


@dataclass(frozen=True)
class _Time:
    """A time argument: offset from the time variable, or a constant ("0", "End")."""

    offset: int | None
    const: str | None


class _Checker:
    def __init__(self, dom: Domain) -> None:
        self.dom = dom
        self.low = dom.ranges["time"][0] if "time" in dom.ranges else 0
        self.trajectories = False
        self.defined: set[str] = set()

    # ------------------------------------------------------------ declarations

    def is_time(self, sort: str) -> bool:
        return sort in self.dom.sorts and self.dom.is_subsort(sort, "time")

    def time_positions(self, name: str) -> list[int]:
        sym = self.dom.symbols.get(name)
        if sym is None:
            return []
        return [i for i, s in enumerate(sym.arg_sorts) if self.is_time(s)]

    def declarations(self) -> None:
        """Released fluents, time as data, completions; and the state definitions."""
        dom = self.dom
        for name in sorted(dom.noninertial):
            sym = dom.symbols.get(name)
            if sym is not None:
                raise Visible(f"{sym.span}: fluent {name} is noninertial")
        if dom.option_on("manualrelease"):
            where = dom.files[0] if dom.files else "the domain"
            raise Visible(f"{where}: option manualrelease is on (fluents may start released)")
        for name in sorted(dom.manualrelease):
            sym = dom.symbols.get(name)
            if sym is not None:
                raise Visible(f"{sym.span}: fluent {name} is manualrelease")
        for sym in dom.symbols.values():
            if sym.kind in ("ctor", "function") and any(self.is_time(s) for s in sym.arg_sorts):
                what = "function" if sym.kind == "function" else sym.sort
                raise Visible(f"{sym.span}: {what} {sym.name} takes a time argument")
        self.trajectories = any(
            h.pred in ("Trajectory", "AntiTrajectory")
            for s in dom.sentences
            for h in _effect_heads(s.formula)
        )
        self.defined = self._state_definitions()
        for c in dom.completions:
            if c.pred == "Happens" or not self.time_positions(c.pred):
                continue
            if c.label is None and c.pred in self.defined:
                continue  # it adds nothing to the definition it reads
            raise Visible(f"{c.span}: completion of the time-indexed predicate {c.pred}")

    def _state_definitions(self) -> set[str]:
        """Time-indexed predicates defined from the state at their own timepoint:
        `[vars] P(vars) <-> F` with F time-local, Happens-free, over defined atoms."""
        candidates: list[tuple[str, ir.Formula, str]] = []
        for s in self.dom.sentences:
            found = self._definition(s.formula)
            if found is not None:
                candidates.append(found)
        defined: set[str] = set()
        changed = True
        while changed:
            changed = False
            for pred, body, v in candidates:
                if pred not in defined and self._state_body(body, v, defined):
                    defined.add(pred)
                    changed = True
        return defined

    def _definition(self, f: ir.Formula) -> tuple[str, ir.Formula, str] | None:
        variables, body = ir.strip_forall(f)
        if not isinstance(body, ir.FIff):
            return None
        for head, rest in ((body.left, body.right), (body.right, body.left)):
            if not isinstance(head, ir.FAtom) or head.pred in STATE + EVENT + RELEASE:
                continue
            sym = self.dom.symbols.get(head.pred)
            tpos = self.time_positions(head.pred)
            if sym is None or sym.kind != "predicate" or len(tpos) != 1:
                continue
            args = head.args
            if not all(isinstance(a, ir.TVar) for a in args):
                continue
            names = [a.name for a in args if isinstance(a, ir.TVar)]
            if len(set(names)) != len(names) or set(names) != {n for n, _ in variables}:
                continue
            sorts = dict(variables)
            if any(sorts[n] != srt for n, srt in zip(names, sym.arg_sorts, strict=True)):
                continue
            return head.pred, rest, names[tpos[0]]
        return None

    def _state_body(self, body: ir.Formula, v: str, defined: set[str]) -> bool:
        for g in ir.subformulas(body):
            if isinstance(g, ir.FQuant) and any(self.is_time(s) for _, s in g.variables):
                return False
            if isinstance(g, ir.FCmp) and self._timed_term(g.left, v) | self._timed_term(
                g.right, v
            ):
                return False
            if not isinstance(g, ir.FAtom):
                continue
            tpos = self.time_positions(g.pred)
            if not tpos:
                if any(v in ir.term_vars(a) for a in g.args):
                    return False
                continue
            if g.pred not in STATE and g.pred not in defined:
                return False
            for i, a in enumerate(g.args):
                if i in tpos:
                    t = self._time(a, v)
                    if t is None or t.offset not in (0, None):
                        return False
                elif v in ir.term_vars(a):
                    return False
        return True

    def _timed_term(self, t: ir.Term, v: str | None) -> bool:
        """Does a term mention the time variable, End, or a time-sorted variable?"""
        for u in ir.subterms(t):
            if isinstance(u, ir.TEnd):
                return True
            if isinstance(u, ir.TVar) and (u.name == v or self.is_time(u.sort)):
                return True
        return False

    def _time(self, t: ir.Term, v: str | None) -> _Time | None:
        """A time argument's shape, or None when it is none of v+c, the first timepoint, End."""
        if isinstance(t, ir.TEnd):
            return _Time(None, "End")
        if isinstance(t, ir.TConst) and isinstance(t.value, int):
            return _Time(None, "0") if t.value == self.low else None
        if v is None:
            return None
        off = ir.time_offset(t, v)
        return None if off is None else _Time(off, None)

    # ------------------------------------------------------------ sentences

    def sentence(self, s: Sentence, what: str) -> None:
        """Raise Visible when the sentence may see an empty timepoint."""
        if _foundation(s, "ECTraj.e") and not self.trajectories:
            return  # no Trajectory is ever true: these axioms are vacuous
        # Only an axiom is an effect axiom; a property is read as a formula.
        heads = _effect_heads(s.formula) if s.kind == "axiom" else []
        if heads:
            self._effect_axiom(s, heads)
            return
        for v, matrix in self._units(s.formula, s, what):
            self._shapes(matrix, v, s, what)
            if v is not None:
                self._clauses(matrix, v, s, what)

    def _effect_axiom(self, s: Sentence, heads: list[ir.FAtom]) -> None:
        variables, body = ir.strip_forall(s.formula)
        for h in heads:
            if h.pred == "Releases":
                raise Visible(f"{s.span}: a Releases axiom")
            if h.pred in ("Trajectory", "AntiTrajectory"):
                raise Visible(f"{s.span}: a trajectory axiom")
        tvars = [n for n, srt in variables if self.is_time(srt)]
        if len(tvars) > 1:
            raise Visible(f"{s.span}: effect axiom has two time variables")
        v = tvars[0] if tvars else None
        for h in heads:
            t = h.args[2]
            if v is None or ir.time_offset(t, v) != 0 or not isinstance(t, ir.TVar):
                raise Visible(f"{_at(h.span, s.span)}: effect axiom at a fixed timepoint")
        cond = body.left if isinstance(body, ir.FImp) else ir.FBool(True)
        self._shapes(cond, v, s, "effect axiom")
        for h in heads:
            if any(self._timed_term(a, v) for a in h.args[:2]):
                raise Visible(f"{_at(h.span, s.span)}: effect axiom uses a timepoint as data")

    def _units(
        self, f: ir.Formula, s: Sentence, what: str
    ) -> Iterator[tuple[str | None, ir.Formula]]:
        """The parts of a sentence, each with its own time variable (or None): through
        top-level conjunctions and universal quantifiers, so that `([t] A) & ([t] B)`
        gives two parts."""
        if isinstance(f, ir.FAnd):
            for p in f.parts:
                yield from self._units(p, s, what)
            return
        if isinstance(f, ir.FQuant) and f.kind == "forall":
            tvars = [n for n, srt in f.variables if self.is_time(srt)]
            if len(tvars) > 1:
                raise Visible(f"{s.span}: {what} has two time variables")
            if not tvars:
                yield from self._units(f.body, s, what)
                return
            yield tvars[0], f.body
            return
        yield None, f

    def _shapes(self, f: ir.Formula, v: str | None, s: Sentence, what: str) -> None:
        """R1, R2, R4, R5 on every atom, comparison and quantifier of f."""
        for g in ir.subformulas(f):
            where = _at(g.span, s.span)
            if isinstance(g, ir.FQuant) and any(self.is_time(srt) for _, srt in g.variables):
                if v is None:
                    raise Visible(f"{where}: {what} quantifies over time inside a formula")
                raise Visible(f"{where}: {what} has two time variables")
            if isinstance(g, ir.FCmp):
                if self._timed_term(g.left, v) or self._timed_term(g.right, v):
                    raise Visible(f"{where}: {what} compares timepoints")
                continue
            if isinstance(g, ir.FAtom):
                self._atom(g, v, where, what)

    def _atom(self, g: ir.FAtom, v: str | None, where: Span, what: str) -> None:
        tpos = self.time_positions(g.pred)
        for i, a in enumerate(g.args):
            if i not in tpos and self._timed_term(a, v):
                raise Visible(f"{where}: {what} uses a timepoint as data in {g.pred}")
        if not tpos:
            return
        if g.pred in RELEASE:
            kind = "a trajectory axiom" if "Trajectory" in g.pred else f"{g.pred}"
            raise Visible(f"{where}: {what} mentions {kind}")
        if len(tpos) > 1:
            raise Visible(f"{where}: {what} has two time variables (in {g.pred})")
        if g.pred not in STATE + EVENT and g.pred not in self.defined:
            raise Visible(
                f"{where}: {what} uses {g.pred}, a time-indexed predicate not defined "
                "from the state at its timepoint"
            )
        t = self._time(g.args[tpos[0]], v)
        if t is None:
            raise Visible(f"{where}: {what} names {_show_time(g.args[tpos[0]])} in {g.pred}")
        if g.pred in EVENT:
            if t.const is not None:
                raise Visible(f"{where}: {what} names timepoint {t.const} in {g.pred}")
            if t.offset != 0:
                raise Visible(f"{where}: {what} has {g.pred} at time+{t.offset}")
        elif t.offset not in (None, 0, 1):
            raise Visible(f"{where}: {what} names {_show_time(g.args[tpos[0]])} in {g.pred}")

    def _clauses(self, matrix: ir.Formula, v: str, s: Sentence, what: str) -> None:
        """R3 per clause: at an empty timepoint each clause is true, or it is the
        instance at k itself (no time+1, no event atom, and no instance dropped)."""
        clauses = _cnf(matrix, True)
        if clauses is None:
            raise Visible(f"{s.span}: {what} is too large to check ({MAX_CLAUSES}+ clauses)")
        shortened = any(self._sensitive(g, v) for c in clauses for g, _ in c)
        for clause in clauses:
            if any(_pad_value(g, v) == pol for g, pol in clause):
                continue  # vacuous at an empty timepoint
            collapsed = {(_collapse(g, v), pol) for g, pol in clause}
            if any((g, not pol) in collapsed for g, pol in collapsed):
                continue  # a tautology once time+1 reads as time
            sensitive = [(g, pol) for g, pol in clause if self._sensitive(g, v)]
            if not sensitive:
                if not shortened:
                    continue  # the instance at k itself
                raise Visible(
                    f"{s.span}: {what} constrains the state in a sentence that also "
                    "mentions time+1 or Happens (its instance at the horizon is dropped)"
                )
            events = [self._event(g) for g, pol in sensitive if pol and self._event(g)]
            if events:
                if what.startswith("xor "):
                    raise Visible(f"{s.span}: {what}: some event must happen at every timepoint")
                if events[0] == "Happens":
                    raise Visible(f"{s.span}: {what}: Happens in a conclusion (a trigger axiom)")
                raise Visible(f"{s.span}: {what}: {events[0]} in a conclusion")
            raise Visible(
                f"{s.span}: {what} relates time and time+1 without an event in its condition"
            )

    def _sensitive(self, f: ir.Formula, v: str) -> bool:
        """Does f mention an atom at v+1 or an event atom?"""
        for g in ir.subformulas(f):
            if isinstance(g, ir.FAtom):
                if g.pred in EVENT:
                    return True
                for i in self.time_positions(g.pred):
                    if ir.time_offset(g.args[i], v) == 1:
                        return True
        return False

    def _event(self, f: ir.Formula) -> str | None:
        """The first event predicate f mentions, if any."""
        for g in ir.subformulas(f):
            if isinstance(g, ir.FAtom) and g.pred in EVENT:
                return g.pred
        return None


def _show_time(t: ir.Term) -> str:
    if isinstance(t, ir.TConst):
        return f"timepoint {t.value}"
    if isinstance(t, ir.TVar):
        return f"the time variable {t.name}"
    if isinstance(t, ir.TArith) and isinstance(t.left, ir.TVar) and isinstance(t.right, ir.TConst):
        return f"{t.left.name}{t.op}{t.right.value}"
    return "a computed timepoint"


def _foundation(s: Sentence, name: str) -> bool:
    parts = s.span.file.replace("\\", "/").split("/")
    return len(parts) >= 2 and parts[-2] == "foundations" and parts[-1] == name


def _effect_heads(f: ir.Formula) -> list[ir.FAtom]:
    """The effect atoms of `[vars] cond -> H1 & ...` (or a bare `H`), as the encoder
    reads an effect axiom; empty when the sentence is not one."""
    _, body = ir.strip_forall(f)
    head = body.right if isinstance(body, ir.FImp) else body
    heads = list(head.parts) if isinstance(head, ir.FAnd) else [head]
    atoms = [h for h in heads if isinstance(h, ir.FAtom)]
    if len(atoms) != len(heads):
        return []
    return [h for h in atoms if h.pred in EFFECT_HEADS]


# ---------------------------------------------------------------- clauses


def _cnf(f: ir.Formula, pol: bool) -> list[list[Literal]] | None:
    """The CNF of f at polarity pol, nested quantifiers as literals; None when too big."""
    if isinstance(f, ir.FNot):
        return _cnf(f.operand, not pol)
    if isinstance(f, ir.FBool):
        return [] if f.value == pol else [[]]
    if isinstance(f, (ir.FAnd, ir.FOr)):
        parts = [_cnf(p, pol) for p in f.parts]
        return _join(parts, conj=isinstance(f, ir.FAnd) == pol)
    if isinstance(f, ir.FImp):
        parts = [_cnf(f.left, not pol), _cnf(f.right, pol)]
        return _join(parts, conj=not pol)
    if isinstance(f, ir.FIff):
        a, b = f.left, f.right
        if pol:
            return _join(
                [
                    _join([_cnf(a, False), _cnf(b, True)], conj=False),
                    _join([_cnf(a, True), _cnf(b, False)], conj=False),
                ],
                conj=True,
            )
        return _join(
            [
                _join([_cnf(a, True), _cnf(b, True)], conj=False),
                _join([_cnf(a, False), _cnf(b, False)], conj=False),
            ],
            conj=True,
        )
    return [[(f, pol)]]


def _join(parts: list[list[list[Literal]] | None], conj: bool) -> list[list[Literal]] | None:
    if any(p is None for p in parts):
        return None
    if conj:
        out = [c for p in parts if p is not None for c in p]
        return out if len(out) <= MAX_CLAUSES else None
    acc: list[list[Literal]] = [[]]
    for p in parts:
        assert p is not None
        acc = [a + b for a in acc for b in p]
        if len(acc) > MAX_CLAUSES:
            return None
    return acc


def _pad_value(f: ir.Formula, v: str) -> bool | None:
    """f's value at an empty timepoint when it is decided there (Happens at v is
    false), else None."""
    if isinstance(f, ir.FAtom):
        if f.pred == "Happens" and ir.time_offset(f.args[1], v) == 0:
            return False
        return None
    if isinstance(f, ir.FBool):
        return f.value
    if isinstance(f, ir.FNot):
        x = _pad_value(f.operand, v)
        return None if x is None else not x
    if isinstance(f, (ir.FAnd, ir.FOr)):
        vals = [_pad_value(p, v) for p in f.parts]
        absorbing = isinstance(f, ir.FOr)
        if absorbing in vals:
            return absorbing
        return None if None in vals else not absorbing
    if isinstance(f, ir.FImp):
        return _pad_value(ir.FOr((ir.FNot(f.left), f.right)), v)
    if isinstance(f, ir.FIff):
        a, b = _pad_value(f.left, v), _pad_value(f.right, v)
        return None if a is None or b is None else a == b
    if isinstance(f, ir.FQuant):
        x = _pad_value(f.body, v)
        # Over an empty sort a forall is true and an exists false: only these are safe.
        if f.kind == "forall" and x is True:
            return True
        if f.kind == "exists" and x is False:
            return False
    return None


def _collapse(f: ir.Formula, v: str) -> ir.Formula:
    """f with every v+1 read as v (the state after an empty timepoint is the state)."""
    if isinstance(f, ir.FAtom):
        return ir.FAtom(f.pred, tuple(_collapse_term(a, v) for a in f.args))
    if isinstance(f, ir.FCmp):
        return ir.FCmp(f.op, _collapse_term(f.left, v), _collapse_term(f.right, v))
    if isinstance(f, ir.FNot):
        return ir.FNot(_collapse(f.operand, v))
    if isinstance(f, ir.FAnd):
        return ir.FAnd(tuple(_collapse(p, v) for p in f.parts))
    if isinstance(f, ir.FOr):
        return ir.FOr(tuple(_collapse(p, v) for p in f.parts))
    if isinstance(f, ir.FImp):
        return ir.FImp(_collapse(f.left, v), _collapse(f.right, v))
    if isinstance(f, ir.FIff):
        return ir.FIff(_collapse(f.left, v), _collapse(f.right, v))
    if isinstance(f, ir.FQuant):
        return ir.FQuant(f.kind, f.variables, _collapse(f.body, v))
    return f


def _collapse_term(t: ir.Term, v: str) -> ir.Term:
    if ir.time_offset(t, v) == 1 and isinstance(t, ir.TArith):
        assert isinstance(t.left, ir.TVar)
        return ir.TVar(v, t.left.sort)
    if isinstance(t, ir.TCtor):
        return ir.TCtor(t.name, tuple(_collapse_term(a, v) for a in t.args), t.sort)
    if isinstance(t, ir.TFunc):
        return ir.TFunc(t.name, tuple(_collapse_term(a, v) for a in t.args), t.sort)
    return t
