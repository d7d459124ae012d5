"""Independent oracle for the DEC reasoner: brute-force model counts on tiny random domains.

Hypothesis draws a small domain (0-ary fluents and events, a short horizon, effect
axioms with conditions, releases, observations, a narrative, state constraints
with `time+1`). The oracle enumerates every interpretation of HoldsAt and
ReleasedAt (Happens is fixed by `completion Happens`) and keeps those that satisfy
the sentences, evaluated directly on the parsed, un-ground syntax tree, and the
DEC axioms DEC5-DEC11 written out here with Initiates/Terminates/Releases read
from the effect axioms (their completion). seecer's count must be the same.

An effect axiom may have a generic head (`[fluent,time] Releases(E0(),fluent,time)`,
a variable fluent argument): it applies to every fluent, and a fluent it releases
is not inertial there (no frame axiom may fix its value).
"""

from __future__ import annotations

import itertools

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seecer.dec import syntax as sx
from seecer.dec.domain import Domain
from seecer.dec.loader import FOUNDATIONS_DIR
from seecer.dec.parser import parse_file, parse_text
from seecer.dec.reasoner import run

EFFECTS = ("Initiates", "Terminates", "Releases")


@st.composite
def domains(draw):
    nf = draw(st.integers(1, 3))
    ne = draw(st.integers(1, 2))
    tmax = draw(st.integers(1, 2 if nf <= 2 else 1))
    fl = [f"F{i}" for i in range(nf)]
    ev = [f"E{i}" for i in range(ne)]
    lit = st.tuples(st.sampled_from(fl), st.booleans())
    lines = ["sort object", "object O"]
    lines += [f"fluent {f}()" for f in fl] + [f"event {e}()" for e in ev]
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(EFFECTS if draw(st.booleans()) else EFFECTS[:2]))
        e, f = draw(st.sampled_from(ev)), draw(st.sampled_from(fl))
        cond = draw(st.none() | lit)
        generic = draw(st.integers(0, 3)) == 0  # a variable fluent argument
        head = f"{kind}({e}(),{'fluent' if generic else f + '()'},time)"
        quant = "[fluent,time]" if generic else "[time]"
        if cond is None:
            lines.append(f"{quant} {head}.")
        else:
            g, pos = cond
            lines.append(f"{quant} {'' if pos else '!'}HoldsAt({g}(),time) -> {head}.")
    for _ in range(draw(st.integers(0, 3))):
        f, pos = draw(lit)
        t = draw(st.integers(0, tmax))
        lines.append(f"{'' if pos else '!'}HoldsAt({f}(),{t}).")
    # At least one occurrence, so that `completion Happens` has a definition (an
    # unlabelled completion of an undefined predicate is a no-op, as in the DEC reasoner).
    for _ in range(draw(st.integers(1, 3))):
        e, t = draw(st.sampled_from(ev)), draw(st.integers(0, tmax - 1))
        lines.append(f"Happens({e}(),{t}).")
    for _ in range(draw(st.integers(0, 2))):
        (f, p), (g, q) = draw(lit), draw(lit)
        later = "time+1" if draw(st.booleans()) else "time"
        a = f"{'' if p else '!'}HoldsAt({f}(),time)"
        b = f"{'' if q else '!'}HoldsAt({g}(),{later})"
        lines.append(f"[time] {a} | {b}.")
    lines += ["completion Happens", f"range time 0 {tmax}", "range offset 1 1"]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- direct evaluation


class Interp:
    def __init__(self, holds, released, happens, tmax, effects):
        self.holds, self.released, self.happens = holds, released, happens
        self.tmax = tmax
        self.effects = effects  # list of (pred, FormulaStmt)

    def term(self, t, env):
        if isinstance(t, sx.Var):
            return env[t.name]
        if isinstance(t, sx.Int):
            return t.value
        if isinstance(t, sx.Name):
            return t.name
        if isinstance(t, sx.App):
            return (t.name, *[self.term(a, env) for a in t.args])
        if isinstance(t, sx.Arith):
            a, b = self.term(t.left, env), self.term(t.right, env)
            return a + b if t.op == "+" else a - b
        raise AssertionError(t)

    def atom(self, pred, args):
        if pred in EFFECTS:
            return self.effect(pred, args)
        t = args[-1]
        if not 0 <= t <= self.tmax or (pred == "Happens" and t == self.tmax):
            raise OutOfRange
        name = args[0][0]
        return {"HoldsAt": self.holds, "ReleasedAt": self.released, "Happens": self.happens}[pred][
            (name, t)
        ]

    def effect(self, pred, args):
        """The completion: some effect axiom of this predicate has a matching true instance."""
        for kind, stmt in self.effects:
            if kind != pred:
                continue
            f = stmt.formula
            assert isinstance(f, sx.Quant)
            for t in range(self.tmax + 1):
                env = {"time": t}
                body = f.body
                head = body.right if isinstance(body, sx.Binary) else body
                # A variable argument other than time (a generic head) matches any value.
                for a, want in zip(head.args, args, strict=True):
                    if isinstance(a, sx.Var) and a.name not in env:
                        env[a.name] = want
                if tuple(self.term(a, env) for a in head.args) != args:
                    continue
                if not isinstance(body, sx.Binary) or self.formula(body.left, env):
                    return True
        return False

    def formula(self, f, env):
        if isinstance(f, sx.Atom):
            return self.atom(f.pred, tuple(self.term(a, env) for a in f.args))
        if isinstance(f, sx.Not):
            return not self.formula(f.operand, env)
        if isinstance(f, sx.Binary):
            a = self.formula(f.left, env)
            if f.op == "&":
                return a and self.formula(f.right, env)
            if f.op == "|":
                return a or self.formula(f.right, env)
            if f.op == "->":
                return (not a) or self.formula(f.right, env)
            return a == self.formula(f.right, env)
        raise AssertionError(f)

    def sentence(self, f):
        """A closed sentence; instances mentioning a timepoint out of range drop out."""
        if isinstance(f, sx.Quant):
            assert f.kind == "forall"
            for t in range(self.tmax + 1):
                try:
                    if not self.formula(f.body, {f.variables[0].name: t}):
                        return False
                except OutOfRange:
                    continue
            return True
        try:
            return self.formula(f, {})
        except OutOfRange:
            return True


class OutOfRange(Exception):
    pass


def brute_force_count(text: str) -> int:
    stmts = parse_text(text, "random.e").statements
    formulas = [s for s in stmts if isinstance(s, sx.FormulaStmt)]
    tmax = next(s.high for s in stmts if isinstance(s, sx.RangeDecl) and s.sort == "time")
    fluents = [s.name for s in stmts if isinstance(s, sx.SymbolDecl) and s.kind == "fluent"]
    events = [s.name for s in stmts if isinstance(s, sx.SymbolDecl) and s.kind == "event"]

    def head_pred(s):
        body = s.formula.body if isinstance(s.formula, sx.Quant) else s.formula
        head = body.right if isinstance(body, sx.Binary) and body.op == "->" else body
        return head.pred if isinstance(head, sx.Atom) else None

    effects = [(head_pred(s), s) for s in formulas if head_pred(s) in EFFECTS]
    narrative = {
        (s.formula.args[0].name, s.formula.args[1].value)
        for s in formulas
        if isinstance(s.formula, sx.Atom) and s.formula.pred == "Happens"
    }
    others = [s for s in formulas if head_pred(s) not in EFFECTS]
    happens = {(e, t): (e, t) in narrative for e in events for t in range(tmax)}
    keys = [(f, t) for f in fluents for t in range(tmax + 1)]
    count = 0
    for hbits in itertools.product((False, True), repeat=len(keys)):
        holds = dict(zip(keys, hbits, strict=True))
        for rbits in itertools.product((False, True), repeat=len(keys)):
            released = dict(zip(keys, rbits, strict=True))
            m = Interp(holds, released, happens, tmax, effects)
            if (
                all(not released[(f, 0)] for f in fluents)
                and _dec_axioms(m, fluents, events, tmax)
                and all(m.sentence(s.formula) for s in others)
            ):
                count += 1
    return count


def _dec_axioms(m: Interp, fluents, events, tmax) -> bool:
    def some(pred, f, t):
        return any(m.happens[(e, t)] and m.effect(pred, ((e,), (f,), t)) for e in events)

    for f in fluents:
        for t in range(tmax):
            h0, h1 = m.holds[(f, t)], m.holds[(f, t + 1)]
            r0, r1 = m.released[(f, t)], m.released[(f, t + 1)]
            ini, ter, rel = (
                some("Initiates", f, t),
                some("Terminates", f, t),
                some("Releases", f, t),
            )
            if h0 and not r1 and not ter and not h1:  # DEC5
                return False
            if not h0 and not r1 and not ini and h1:  # DEC6
                return False
            if not r0 and not rel and r1:  # DEC7
                return False
            if r0 and not ini and not ter and not r1:  # DEC8
                return False
            if ini and not (h1 and not r1):  # DEC9
                return False
            if ter and not (not h1 and not r1):  # DEC10
                return False
            if rel and not r1:  # DEC11
                return False
    return True


def seecer_count(text: str) -> int:
    statements = list(parse_file(FOUNDATIONS_DIR / "Root.e").statements)
    statements += list(parse_file(FOUNDATIONS_DIR / "EC.e").statements)
    statements += list(parse_text(text, "random.e").statements)
    dom = Domain.from_statements(statements, ["random.e"])
    return run(dom, 0, explain=False).count


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(domains())
def test_model_count_equals_brute_force(text: str) -> None:
    assert seecer_count(text) == brute_force_count(text), text


def test_oracle_sees_inertia() -> None:
    text = "sort object\nobject O\nfluent F0()\nevent E0()\n!HoldsAt(F0(),0).\n"
    text += "[time] Initiates(E0(),F0(),time).\nHappens(E0(),0).\n"
    text += "completion Happens\nrange time 0 1\nrange offset 1 1\n"
    # F0 false at 0, E0 initiates it: true at 1; nothing is released.
    assert brute_force_count(text) == seecer_count(text) == 1


def test_a_generic_release_frees_every_fluent() -> None:
    """`Releases(E0(),fluent,time)` with a variable fluent: after E0 at 0 both
    fluents are released at 1, so each may take either value there (4 models); a
    frame axiom kept for them would leave none (DEC11 against a fixed ReleasedAt)."""
    text = "sort object\nobject O\nfluent F0()\nfluent F1()\nevent E0()\n"
    text += "HoldsAt(F0(),0).\n!HoldsAt(F1(),0).\n[fluent,time] Releases(E0(),fluent,time).\n"
    text += "Happens(E0(),0).\ncompletion Happens\nrange time 0 1\nrange offset 1 1\n"
    assert brute_force_count(text) == seecer_count(text) == 4


def test_a_conditional_generic_release() -> None:
    """A generic release whose condition holds at 1 only: E0 at 0 releases nothing
    (both fluents stay true at 1 by inertia), E0 at 1 releases both, so they are
    free at 2 only: 4 models (16 if they were also free at 1)."""
    text = "sort object\nobject O\nfluent F0()\nfluent F1()\nevent E0()\n"
    text += "HoldsAt(F0(),0).\nHoldsAt(F1(),0).\n"
    text += "[fluent,time] HoldsAt(F1(),time) & time = 1 -> Releases(E0(),fluent,time).\n"
    text += "Happens(E0(),0).\nHappens(E0(),1).\ncompletion Happens\nrange time 0 2\n"
    text += "range offset 1 1\n"
    assert seecer_count(text) == 4
