"""Encode a domain as SAT: sentences, DEC axioms, completions, mutex/xor.

The encoding follows Mueller's: effect axioms (heads Initiates, Terminates,
Releases, Trajectory, AntiTrajectory) are never ground into atoms; they are
circumscribed by completion and substituted wherever those predicates occur,
in particular into the DEC frame axioms, which are instantiated per fluent and
timepoint. Every `completion [Label] P` statement completes P per ground clause,
as the DEC reasoner does (`seecer.dec.completion`). Atoms whose value the
completion already decides (`Happens` of an event no clause can produce, an atom
a unit clause asserts; `ReleasedAt` of an inertial fluent nothing releases) are
fixed while grounding and never become SAT variables. `mutex` and `xor` are the
sentences of `seecer.dec.exclusion`.
"""

from __future__ import annotations

import itertools
import time as _time
from dataclasses import dataclass, field
from pathlib import Path

from seecer.dec import ir
from seecer.dec.cnf import GF, CnfBuilder, mk_and, mk_or, neg
from seecer.dec.completion import ClauseDef, Status, clause_defs, normalize_head, status
from seecer.dec.domain import Domain, Sentence
from seecer.dec.errors import DecSemanticError
from seecer.dec.exclusion import exclusion_sentences
from seecer.dec.ground import (
    EFFECT_PREDICATES,
    AtomPool,
    Definition,
    Grounder,
    _head_key,
    _value_key,
)

DEC_ORIGIN = -2
BUILTIN_ORIGIN = -3


@dataclass
class Encoding:
    """The CNF of a domain with the maps needed to read models back."""

    domain: Domain
    pool: AtomPool
    grounder: Grounder
    cnf: CnfBuilder
    origins_text: list[Sentence] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def clauses(self) -> list[list[int]]:
        return self.cnf.clauses

    @property
    def num_vars(self) -> int:
        return self.pool.top

    def shown_vars(self) -> list[int]:
        """The model projection: atoms occurring in some clause, and the whole state.

        The state atoms (`state_keys`) are part of a model even when no clause
        mentions them (they are then free), as in the DEC reasoner.
        """
        used: set[int] = set()
        for c in self.cnf.clauses:
            for lit in c:
                used.add(abs(lit))
        if "HoldsAt" in self.domain.symbols and "Happens" in self.domain.symbols:
            g = self.grounder
            for key in state_keys(self.domain, g.fixed, g.tmin, g.tmax):
                used.add(self.pool.var(key))
        keys = self.pool.keys
        return sorted(v for v in used if keys[v] is not None)

    def origin_of(self, clause_index: int) -> Sentence | None:
        o = self.cnf.origins[clause_index]
        return self.origins_text[o] if o >= 0 else None


def encoding3(dom: Domain) -> bool:
    """Does the domain ask for the DEC reasoner's encoding 3 (`option encoding 3`)?"""
    return dom.options.get("encoding", "2").strip() == "3"


def state_keys(dom: Domain, fixed: dict, tmin: int, tmax: int):
    """The HoldsAt/ReleasedAt atoms counted in every model, whether or not a clause
    mentions them.

    Encoding 2 (the default): HoldsAt and ReleasedAt of every inertial fluent at
    every timepoint (the frame axioms mention them all); a noninertial fluent's
    HoldsAt only where a clause mentions it. Encoding 3 (DEC.e's axioms, which
    mention every fluent at every timepoint): also HoldsAt of every noninertial
    fluent at every timepoint. Atoms fixed while grounding are left out (their
    value is known).
    """
    every = encoding3(dom)
    for f in dom.domain("fluent"):
        inertial = f[0] not in dom.noninertial
        if not (inertial or every):
            continue
        for t in range(tmin, tmax + 1):
            for pred in ("HoldsAt", "ReleasedAt") if inertial else ("HoldsAt",):
                key = (pred, (f, t))
                if key not in fixed:
                    yield key


def _definitional(f: ir.Formula) -> tuple[list[tuple[str, str]], ir.Formula, list[ir.FAtom]]:
    """Split `[vars] body -> H1 & H2...` (or a bare `H`) into vars, body and head atoms."""
    variables, body = ir.strip_forall(f)
    if isinstance(body, ir.FImp):
        cond, head = body.left, body.right
    else:
        cond, head = ir.FBool(True), body
    heads = list(head.parts) if isinstance(head, ir.FAnd) else [head]
    if all(isinstance(h, ir.FAtom) for h in heads):
        return variables, cond, heads  # type: ignore[return-value]
    return variables, cond, []


def _ec_axiom(s: Sentence) -> bool:
    """A sentence of foundations/DEC.e or foundations/ECCausal.e: an EC axiom, which
    no completion reads (the DEC reasoner encodes these after the completions)."""
    path = Path(s.span.file)
    return path.parent.name == "foundations" and path.name in ("DEC.e", "ECCausal.e")


def _mentions(f: ir.Formula, preds: set[str]) -> bool:
    return any(isinstance(g, ir.FAtom) and g.pred in preds for g in ir.subformulas(f))


class Encoder:
    """Builds the `Encoding` of a domain: in one pass (`encode`), or layer by layer.

    A layer L holds what mentions timepoint L and nothing later (an occurrence
    Happens(e,t) counts as mentioning t+1, since it needs a successor state): the
    DEC axioms from L-1 to L, the completion of Happens at L-1, the sentence
    instances whose latest timepoint is L. `seecer.dec.session.Session` builds
    layers one at a time; `encode` builds everything at once.
    """

    def __init__(self, dom: Domain) -> None:
        self.dom = dom
        self.pool = AtomPool()
        self.g = Grounder(dom, self.pool)
        self.cnf = CnfBuilder(self.pool.new_aux)
        self.sentences: list[Sentence] = []
        self.has_ec = "HoldsAt" in dom.symbols and "Happens" in dom.symbols
        self.constraints: list[Sentence] = []
        self._released: set[str | None] | None = None
        self._groups: dict[str, list[dict[str | None, list[ClauseDef]]]] = {}

    def encode(self, extra: list[Sentence] | None = None) -> Encoding:
        start = _time.perf_counter()
        self.classify()
        g = self.g
        layers = range(g.tmin, g.tmax + 2)
        for layer in layers:
            self.complete_layer(layer)
        for t in range(g.tmin, g.tmax + 1):
            self.fix_releases_at(t)
        if self.has_ec:
            self.releases_at_start()
        for s in self.constraints + list(extra or []):
            self._ground_sentence(s)
        for layer in range(g.tmin + 1, g.tmax + 1):
            self.dec_axioms_layer(layer)
        return self.encoding(_time.perf_counter() - start)

    def encoding(self, seconds: float = 0.0) -> Encoding:
        enc = Encoding(self.dom, self.pool, self.g, self.cnf, self.sentences)
        enc.seconds = seconds
        return enc

    # ------------------------------------------------------------ sentences

    def classify(self) -> list[Sentence]:
        """Register effect axioms and completion clauses; keep the constraints.

        Every sentence except an effect axiom is a constraint, and takes part in
        the completions that read it (see `seecer.dec.completion`); so do the
        sentences generated for `mutex` and `xor`.
        """
        completions: dict[str, set[str | None]] = {}
        for c in self.dom.completions:
            if c.pred not in self.dom.symbols or self.dom.symbols[c.pred].kind != "predicate":
                raise DecSemanticError(f"completion of undeclared predicate '{c.pred}'", c.span)
            completions.setdefault(c.pred, set()).add(c.label)
        self.g.completed = set(completions)
        self.completion_labels = completions
        self.clause_defs = {pred: [] for pred in completions}
        constraints: list[Sentence] = []
        index = 0
        for s in list(self.dom.sentences) + exclusion_sentences(self.dom):
            variables, cond, heads = _definitional(s.formula)
            effect_heads = [h for h in heads if h.pred in EFFECT_PREDICATES]
            if effect_heads:
                if len(effect_heads) != len(heads):
                    raise DecSemanticError(
                        "an effect axiom's consequent may contain only effect atoms", s.span
                    )
                for h in effect_heads:
                    args, conds, fresh = normalize_head(h.args)
                    body = ir.FAnd((cond, *conds)) if conds else cond
                    self.g.add_definition(
                        Definition(h.pred, args, body, tuple(variables) + fresh, index)
                    )
                    index += 1
                continue
            if _mentions_positively_effect(s.formula):
                raise DecSemanticError(
                    "effect predicates (Initiates, Terminates, Releases, Trajectory, "
                    "AntiTrajectory) may only appear as the consequent of an effect axiom "
                    "or negatively",
                    s.span,
                )
            for pred in completions if not _ec_axiom(s) else ():
                found = clause_defs(s.formula, pred, s.label, index, s.span)
                self.clause_defs[pred].extend(found)
                index += len(found)
            constraints.append(s)
        self.constraints = constraints
        for pred in self.g.completed:
            self.g.completed_candidates[pred] = []
        return constraints

    def register(self, s: Sentence) -> int:
        """Give a sentence an origin index (for cores) and make it current."""
        self.cnf.origin = len(self.sentences)
        self.sentences.append(s)
        return self.cnf.origin

    def _ground_sentence(self, s: Sentence) -> None:
        self.register(s)
        self.g.ground_sentence(s.formula, self.cnf.add)
        self.cnf.origin = BUILTIN_ORIGIN

    # ------------------------------------------------------------ completion

    def atoms_at_layer(self, pred: str, layer: int):
        """The ground atoms of pred whose latest timepoint is `layer` (Happens: t+1)."""
        dom = self.dom
        sym = dom.symbols[pred]
        tpos = [i for i, s in enumerate(sym.arg_sorts) if s == "time"]
        domains = [dom.domain(s) for s in sym.arg_sorts]
        shift = 1 if pred == "Happens" else 0
        if not tpos:
            if layer == self.g.tmin:
                yield from itertools.product(*domains)
            return
        if len(tpos) == 1:
            t = layer - shift
            if not (self.g.tmin <= t):
                return
            domains[tpos[0]] = (t,)
            yield from itertools.product(*domains)
            return
        for args in itertools.product(*domains):
            if max(args[i] for i in tpos) + shift == layer:
                yield args

    def complete_layer(self, layer: int, deferred: list[tuple] | None = None) -> None:
        """The completion of every completed predicate, for the atoms of one layer.

        Per atom p and completion statement: p false when no clause read by the
        statement has p positive, else p -> OR(bodies) when some clause is not
        the unit clause [p] (see `seecer.dec.completion`). An atom that a unit
        clause asserts is fixed true; one whose completion is false is fixed
        false. An atom fixed after its variable was made gets a unit clause.

        `deferred` (incremental grounding): an atom whose completion met a part
        past the current horizon is not final; it is appended there, never
        fixed, and its completion is left to the caller (`complete_atom`).
        """
        g = self.g
        self.cnf.origin = BUILTIN_ORIGIN
        for pred in sorted(g.completed):
            candidates = g.completed_candidates[pred]
            for args in self.atoms_at_layer(pred, layer):
                key = (pred, args)
                if pred == "Happens" and args[1] >= g.tmax:
                    # Happens at the last timepoint is ruled out (listed as false).
                    self._fix(key, False)
                    continue
                unit, body, truncated = self.complete_atom(key)
                if truncated and deferred is not None:
                    candidates.append(args)
                    deferred.append(key)
                    continue
                if body is False:
                    self._fix(key, False)
                    continue
                candidates.append(args)
                if unit:
                    self._fix(key, True)
                    if body is not True:
                        self.cnf.add(body)
                    continue
                self.constrain(key, False, body)

    def complete_atom(self, key: tuple) -> tuple[bool, GF, bool]:
        """(a unit clause asserts the atom, the conjunction of its completions' bodies,
        whether a part past the horizon was dropped while computing them)."""
        g = self.g
        outer = g.truncated
        g.truncated = False
        pred, args = key
        unit, body = self._complete_atom(pred, self._completion_groups(pred), args)
        truncated = g.truncated
        g.truncated = outer or truncated
        return unit, body, truncated

    def constrain(self, key: tuple, unit: bool, body: GF) -> None:
        """The clauses of an atom's completion, over its variable (never fixed)."""
        v = self.pool.var(key)
        if unit:
            self.cnf.add(v)
        if body is not True:
            self.cnf.add(mk_or([-v, body]))

    def _completion_groups(self, pred: str) -> list[dict[str | None, list[ClauseDef]]]:
        """The clauses each completion statement of pred reads (one group per label),
        indexed by the key of the head's first argument (None: any)."""
        cached = self._groups.get(pred)
        if cached is not None:
            return cached
        defs = self.clause_defs[pred]
        out = []
        for label in sorted(self.completion_labels[pred], key=lambda x: (x is not None, x or "")):
            index: dict[str | None, list[ClauseDef]] = {}
            for d in defs:
                if label is None or d.label == label:
                    index.setdefault(_head_key(d.head[0]) if d.head else None, []).append(d)
            out.append(index)
        self._groups[pred] = out
        return out

    def _complete_atom(
        self, pred: str, groups: list[dict[str | None, list[ClauseDef]]], args: tuple
    ) -> tuple[bool, GF]:
        """(a unit clause asserts the atom, the conjunction of its completions' bodies)."""
        unit = False
        bodies: list[GF] = []
        k = _value_key(args[0]) if args else None
        for number, index in enumerate(groups):
            defs = index.get(k, []) + index.get(None, []) if k is not None else index.get(None, [])
            st = self._status(pred, number, defs, args)
            unit = unit or st.unit
            if not st.unit and not st.nonunit:
                return unit, False
            if st.nonunit:
                bodies.append(st.body)
        return unit, mk_and(bodies)

    def _status(self, pred: str, group: int, defs: list[ClauseDef], args: tuple) -> Status:
        """The Status of one atom under one statement's clauses (cached per atom)."""
        if not defs:
            return Status()
        key = ("completion", pred, group, args)
        return self.g._tracked(self.g._def_cache, key, lambda: status(self.g, defs, args))

    def _fix(self, key: tuple, value: bool) -> None:
        """Fix an atom's value; if it already has a variable, assert it too."""
        self.g.fixed[key] = value
        v = self.pool.ids.get(key)
        if v is not None:
            self.cnf.add(v if value else -v)

    # ------------------------------------------------------------ DEC axioms

    def _fluents(self) -> tuple:
        return self.dom.domain("fluent")

    def _inertial(self, fluent: tuple) -> bool:
        return fluent[0] not in self.dom.noninertial

    def _manual(self, fluent: tuple) -> bool:
        return self.dom.option_on("manualrelease") or fluent[0] in self.dom.manualrelease

    def fix_releases_at(self, t: int) -> None:
        """Fix ReleasedAt at t where DEC7/DEC11 and the start condition decide it."""
        if not self.has_ec:
            return
        if self._released is None:
            self._released = self._released_ctors()
        released_ctors = self._released
        fixed = self.g.fixed
        for f in self._fluents():
            if not self._inertial(f):
                fixed[("ReleasedAt", (f, t))] = True
            elif not self._manual(f) and f[0] not in released_ctors and None not in released_ctors:
                fixed[("ReleasedAt", (f, t))] = False

    def _released_ctors(self) -> set[str | None]:
        out: set[str | None] = set()
        for group in self.g.definitions.get("Releases", {}).values():
            for d in group:
                head = d.head[1]
                out.add(head.name if isinstance(head, ir.TCtor) else None)
        return out

    def releases_at_start(self) -> None:
        g = self.g
        self.cnf.origin = BUILTIN_ORIGIN
        for f in self._fluents():
            if self._inertial(f) and not self._manual(f):
                self.cnf.add(neg(self._lit("ReleasedAt", f, g.tmin)))

    def _lit(self, pred: str, f: ir.Value, t: int) -> GF:
        key = (pred, (f, t))
        known = self.g.fixed.get(key)
        if known is not None:
            return known
        return self.pool.var(key)

    def dec_axioms_layer(self, layer: int) -> None:
        """DEC5-DEC11 from timepoint layer-1 to layer, for every fluent."""
        g = self.g
        add = self.cnf.add
        self.cnf.origin = DEC_ORIGIN
        t = layer - 1
        for f in self._fluents():
            h0 = self._lit("HoldsAt", f, t)
            h1 = self._lit("HoldsAt", f, t + 1)
            r0 = self._lit("ReleasedAt", f, t)
            r1 = self._lit("ReleasedAt", f, t + 1)
            ini = g.causes("Initiates", f, t)
            ter = g.causes("Terminates", f, t)
            rel = g.causes("Releases", f, t)
            add(mk_or([neg(h0), r1, ter, h1]))  # DEC5
            add(mk_or([h0, r1, ini, neg(h1)]))  # DEC6
            add(mk_or([r0, rel, neg(r1)]))  # DEC7
            add(mk_or([neg(r0), ini, ter, r1]))  # DEC8
            self._implies(ini, mk_and([h1, neg(r1)]))  # DEC9
            self._implies(ter, mk_and([neg(h1), neg(r1)]))  # DEC10
            self._implies(rel, r1)  # DEC11
        self.cnf.origin = BUILTIN_ORIGIN

    def _implies(self, ante: GF, cons: GF) -> None:
        """ante -> cons, one clause group per disjunct of ante."""
        if ante is False or cons is True:
            return
        parts = ante.kids if (not isinstance(ante, (bool, int)) and ante.op == "or") else (ante,)
        for p in parts:
            self.cnf.add(mk_or([neg(p), cons]))


def _mentions_positively_effect(f: ir.Formula, pol: bool = True) -> bool:
    preds = set(EFFECT_PREDICATES)
    if isinstance(f, ir.FAtom):
        return pol and f.pred in preds
    if isinstance(f, ir.FNot):
        return _mentions_positively_effect(f.operand, not pol)
    if isinstance(f, (ir.FAnd, ir.FOr)):
        return any(_mentions_positively_effect(p, pol) for p in f.parts)
    if isinstance(f, ir.FImp):
        return _mentions_positively_effect(f.left, not pol) or _mentions_positively_effect(
            f.right, pol
        )
    if isinstance(f, ir.FQuant):
        return _mentions_positively_effect(f.body, pol)
    return False


def encode(dom: Domain, extra: list[Sentence] | None = None) -> Encoding:
    """Ground and encode a domain (plus optional extra sentences) to CNF."""
    return Encoder(dom).encode(extra)
