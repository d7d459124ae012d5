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


def _strip_forall(f: ir.Formula) -> tuple[list[tuple[str, str]], ir.Formula]:
    variables: list[tuple[str, str]] = []
    while isinstance(f, ir.FQuant) and f.kind == "forall":
        variables.extend(f.variables)
        f = f.body
    return variables, f


def _definitional(f: ir.Formula) -> tuple[list[tuple[str, str]], ir.Formula, list[ir.FAtom]]:
    """Split `[vars] body -> H1 & H2...` (or a bare `H`) into vars, body and head atoms."""
    variables, body = _strip_forall(f)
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

    variables, body = _strip_forall(f)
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
    if isinstance(f, ir.FAtom):
        return f.pred in preds
    if isinstance(f, ir.FNot):
        return _mentions(f.operand, preds)
    if isinstance(f, (ir.FAnd, ir.FOr)):
        return any(_mentions(p, preds) for p in f.parts)
    if isinstance(f, (ir.FImp, ir.FIff)):
        return _mentions(f.left, preds) or _mentions(f.right, preds)
    if isinstance(f, ir.FQuant):
        return _mentions(f.body, preds)
    return False


class Encoder:
    """Builds the `Encoding` of a domain in one pass."""

    def __init__(self, dom: Domain) -> None:
        self.dom = dom
        self.pool = AtomPool()
        self.g = Grounder(dom, self.pool)
        self.cnf = CnfBuilder(self.pool.new_aux)
        self.sentences: list[Sentence] = []
        self.has_ec = "HoldsAt" in dom.symbols and "Happens" in dom.symbols

    def encode(self, extra: list[Sentence] | None = None) -> Encoding:
        start = _time.perf_counter()
        constraints = self._classify()
        self._complete()
        self._fix_releases()
        if self.has_ec:
            self._releases_at_start()
        for s in constraints + list(extra or []):
            self._ground_sentence(s)
        if self.has_ec:
            self._dec_axioms()
        self._mutex_xor()
        enc = Encoding(self.dom, self.pool, self.g, self.cnf, self.sentences)
        enc.seconds = _time.perf_counter() - start
        return enc

    # ------------------------------------------------------------ sentences

    def _classify(self) -> list[Sentence]:
        """Register effect axioms and completion definitions; return the constraints."""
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
        return constraints

    def _ground_sentence(self, s: Sentence) -> None:
        self.cnf.origin = len(self.sentences)
        self.sentences.append(s)
        self.g.ground_sentence(s.formula, self.cnf.add)
        self.cnf.origin = BUILTIN_ORIGIN

    # ------------------------------------------------------------ completion

    def _atoms_of(self, pred: str):
        sym = self.dom.symbols[pred]
        domains = [self.dom.domain(s) for s in sym.arg_sorts]
        yield from itertools.product(*domains)

    def _complete(self) -> None:
        """P(x) -> OR(definitions of P matching x), for every completed predicate P."""
        g = self.g
        for pred in sorted(g.completed):
            if not g.definitions.get(pred) and self._unlabelled_only(pred):
                # Like the DEC reasoner: an unlabelled `completion P` when no sentence
                # defines P is a no-op (a labelled one makes P false everywhere).
                continue
            candidates: list[tuple] = []
            for args in self._atoms_of(pred):
                if pred == "Happens" and args[1] == g.tmax:
                    g.fixed[(pred, args)] = False
                    continue
                body = g.defined_value(pred, args)
                key = (pred, args)
                if body is False:
                    g.fixed[key] = False
                    continue
                candidates.append(args)
                if body is True:
                    g.fixed[key] = True
                    continue
                self.cnf.add(mk_or([-self.pool.var(key), body]))
            g.completed_candidates[pred] = candidates

    def _unlabelled_only(self, pred: str) -> bool:
        return all(c.label is None for c in self.dom.completions if c.pred == pred)

    # ------------------------------------------------------------ DEC axioms

    def _fluents(self) -> tuple:
        return self.dom.domain("fluent")

    def _inertial(self, fluent: tuple) -> bool:
        return fluent[0] not in self.dom.noninertial

    def _manual(self, fluent: tuple) -> bool:
        return self.dom.option_on("manualrelease") or fluent[0] in self.dom.manualrelease

    def _fix_releases(self) -> None:
        """Fix ReleasedAt where DEC7/DEC11 and the start condition decide it."""
        if not self.has_ec:
            return
        released_ctors = self._released_ctors()
        g = self.g
        for f in self._fluents():
            if not self._inertial(f):
                for t in range(g.tmin, g.tmax + 1):
                    g.fixed[("ReleasedAt", (f, t))] = True
            elif not self._manual(f) and f[0] not in released_ctors and None not in released_ctors:
                for t in range(g.tmin, g.tmax + 1):
                    g.fixed[("ReleasedAt", (f, t))] = False

    def _released_ctors(self) -> set[str | None]:
        out: set[str | None] = set()
        for group in self.g.definitions.get("Releases", {}).values():
            for d in group:
                head = d.head[1]
                out.add(head.name if isinstance(head, ir.TCtor) else None)
        return out

    def _releases_at_start(self) -> None:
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

    def _dec_axioms(self) -> None:
        g = self.g
        add = self.cnf.add
        self.cnf.origin = DEC_ORIGIN
        for f in self._fluents():
            for t in range(g.tmin, g.tmax):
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

    def _mutex_xor(self) -> None:
        dom = self.dom
        g = self.g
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
            last = g.tmax if pred == "HoldsAt" else g.tmax - 1
            domains = [dom.domain(s) for s in syms[0].arg_sorts]
            for args in itertools.product(*domains):
                for t in range(g.tmin, last + 1):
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
