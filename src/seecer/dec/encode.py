"""Encode a domain as SAT: sentences, DEC axioms, completions, mutex/xor.

The encoding follows Mueller's: effect axioms (heads Initiates, Terminates,
Releases, Trajectory, AntiTrajectory) are never ground into atoms; they are
circumscribed by completion and substituted wherever those predicates occur,
in particular into the DEC frame axioms, which are instantiated per fluent and
timepoint. Every `completion [Label] P` statement adds P(x) -> OR(bodies) for
each ground atom of P. Atoms whose value the completion already decides
(`Happens` of an event no axiom can produce; `ReleasedAt` of an inertial fluent
nothing releases) are fixed while grounding and never become SAT variables.
"""

from __future__ import annotations

import itertools
import time as _time
from dataclasses import dataclass, field

from seecer.dec import ir
from seecer.dec.cnf import GF, CnfBuilder, mk_and, mk_or, neg
from seecer.dec.domain import Domain, Sentence
from seecer.dec.ground import EFFECT_PREDICATES, AtomPool, Definition, Grounder
from seecer.errors import DecSemanticError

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

        Every HoldsAt and ReleasedAt of every inertial fluent at every timepoint is
        part of a model even when no clause mentions it (it is then free), as in the
        DEC reasoner; a noninertial fluent or an event occurrence that no clause
        mentions is not (the DEC reasoner lists it as false).
        """
        used: set[int] = set()
        for c in self.cnf.clauses:
            for lit in c:
                used.add(abs(lit))
        if "HoldsAt" in self.domain.symbols and "Happens" in self.domain.symbols:
            g = self.grounder
            fixed = g.fixed
            var = self.pool.var
            for f in self.domain.domain("fluent"):
                if f[0] in self.domain.noninertial:
                    continue
                for t in range(g.tmin, g.tmax + 1):
                    for pred in ("HoldsAt", "ReleasedAt"):
                        key = (pred, (f, t))
                        if key not in fixed:
                            used.add(var(key))
        keys = self.pool.keys
        return sorted(v for v in used if keys[v] is not None)

    def origin_of(self, clause_index: int) -> Sentence | None:
        o = self.cnf.origins[clause_index]
        return self.origins_text[o] if o >= 0 else None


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


def _clausal_heads(f: ir.Formula, pred: str) -> list[tuple[list, ir.FAtom, ir.Formula]]:
    """Definitions of `pred` read off a clause-like sentence.

    The sentence (under its universal quantifiers) is split into disjuncts; each
    positive `pred` atom among them is a head whose body is the conjunction of
    the negations of the other disjuncts: `A -> P(x)` defines P(x) by A, and
    `A -> P(x) | P(y)` defines P(x) by `A & !P(y)` (and symmetrically), as the
    DEC reasoner's completion does. As the DEC reasoner does too, a universally
    quantified atom with no condition (`[t] P(C,t).`) is a constraint only.
    """
    from seecer.dec.ground import _disjuncts

    variables, body = ir.strip_forall(f)
    if isinstance(body, ir.FAtom) and variables:
        return []
    parts = _disjuncts(body, True)
    out = []
    for i, (g, pol) in enumerate(parts):
        if pol and isinstance(g, ir.FAtom) and g.pred == pred:
            rest = [ir.FNot(h) if p else h for j, (h, p) in enumerate(parts) if j != i]
            cond: ir.Formula = (
                ir.FAnd(tuple(rest)) if len(rest) > 1 else (rest[0] if rest else ir.FBool(True))
            )
            out.append((variables, g, cond))
    return out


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
        for layer in range(g.tmin, g.tmax + 1):
            self.mutex_xor_layer(layer)
        return self.encoding(_time.perf_counter() - start)

    def encoding(self, seconds: float = 0.0) -> Encoding:
        enc = Encoding(self.dom, self.pool, self.g, self.cnf, self.sentences)
        enc.seconds = seconds
        return enc

    # ------------------------------------------------------------ sentences

    def classify(self) -> list[Sentence]:
        """Register effect axioms and completion definitions; keep the constraints."""
        completions: dict[str, set[str | None]] = {}
        for c in self.dom.completions:
            if c.pred not in self.dom.symbols or self.dom.symbols[c.pred].kind != "predicate":
                raise DecSemanticError(f"completion of undeclared predicate '{c.pred}'", c.span)
            completions.setdefault(c.pred, set()).add(c.label)
        self.g.completed = set(completions)
        constraints: list[Sentence] = []
        index = 0
        for s in self.dom.sentences:
            variables, cond, heads = _definitional(s.formula)
            effect_heads = [h for h in heads if h.pred in EFFECT_PREDICATES]
            if effect_heads:
                if len(effect_heads) != len(heads):
                    raise DecSemanticError(
                        "an effect axiom's consequent may contain only effect atoms", s.span
                    )
                for h in effect_heads:
                    self.g.add_definition(Definition(h.pred, h.args, cond, tuple(variables), index))
                    index += 1
                continue
            if _mentions_positively_effect(s.formula):
                raise DecSemanticError(
                    "effect predicates (Initiates, Terminates, Releases, Trajectory, "
                    "AntiTrajectory) may only appear as the consequent of an effect axiom "
                    "or negatively",
                    s.span,
                )
            for pred, labels in completions.items():
                if None not in labels and s.label not in labels:
                    continue
                for hvars, h, hcond in _clausal_heads(s.formula, pred):
                    self.g.add_definition(Definition(pred, h.args, hcond, tuple(hvars), index))
                    index += 1
            constraints.append(s)
        self.constraints = constraints
        for pred in self.g.completed:
            if self._completion_applies(pred):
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

    def _completion_applies(self, pred: str) -> bool:
        # Like the DEC reasoner: an unlabelled `completion P` when no sentence defines
        # P is a no-op (a labelled one makes P false everywhere).
        return bool(self.g.definitions.get(pred)) or not self._unlabelled_only(pred)

    def _unlabelled_only(self, pred: str) -> bool:
        return all(c.label is None for c in self.dom.completions if c.pred == pred)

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

    def complete_layer(self, layer: int) -> None:
        """P(x) -> OR(definitions of P matching x), for the atoms of one layer."""
        g = self.g
        self.cnf.origin = BUILTIN_ORIGIN
        for pred in sorted(g.completed):
            if pred not in g.completed_candidates:
                continue
            candidates = g.completed_candidates[pred]
            for args in self.atoms_at_layer(pred, layer):
                key = (pred, args)
                if pred == "Happens" and args[1] >= g.tmax:
                    # Happens at the last timepoint is ruled out (listed as false).
                    g.fixed[key] = False
                    continue
                body = g.defined_value(pred, args)
                if body is False:
                    g.fixed[key] = False
                    continue
                candidates.append(args)
                if body is True:
                    g.fixed[key] = True
                    continue
                self.cnf.add(mk_or([-self.pool.var(key), body]))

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

    # ------------------------------------------------------------ mutex / xor

    def mutex_xor_layer(self, layer: int) -> None:
        """mutex/xor of fluents at `layer` and of events at `layer-1`."""
        dom = self.dom
        g = self.g
        self.cnf.origin = BUILTIN_ORIGIN
        for decl, exactly_one in [(d, False) for d in dom.mutex] + [(d, True) for d in dom.xor]:
            syms = []
            for name in decl.symbols:
                sym = dom.symbols.get(name)
                if sym is None or sym.kind != "ctor" or sym.sort not in ("fluent", "event"):
                    raise DecSemanticError(f"'{name}' is not a fluent or event", decl.span)
                syms.append(sym)
            sorts = {s.arg_sorts for s in syms}
            if len(sorts) != 1:
                raise DecSemanticError(
                    f"{decl.kind} symbols must take the same argument sorts", decl.span
                )
            pred = "HoldsAt" if syms[0].sort == "fluent" else "Happens"
            t = layer if pred == "HoldsAt" else layer - 1
            if t < g.tmin:
                continue
            domains = [dom.domain(s) for s in syms[0].arg_sorts]
            for args in itertools.product(*domains):
                lits = [self._atom_lit(pred, ((s.name, *args), t)) for s in syms]
                for a, b in itertools.combinations(lits, 2):
                    self.cnf.add(mk_or([neg(a), neg(b)]))
                if exactly_one:
                    self.cnf.add(mk_or(lits))

    def _atom_lit(self, pred: str, args: tuple) -> GF:
        key = (pred, args)
        known = self.g.fixed.get(key)
        if known is not None:
            return known
        return self.pool.var(key)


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
