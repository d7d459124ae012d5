"""Independent oracle for the DEC reasoner: brute-force model counts on tiny random domains.

Hypothesis draws a small domain as data (`Spec`): 0-ary fluents (some
noninertial under `option encoding 3`) and events, a short horizon, effect
axioms with conditions, releases, observations, a narrative of `Happens` facts
(unit clauses), triggers `cond -> Happens(E,t) [& Happens(D,t)]`, an `xor` of
events, state constraints with `time+1`, and unparenthesised chains of `->` and
`<->`. `render` writes it as a `.e` file for seecer; the oracle never reads that
text back. It grounds the sentences itself, puts every instance in CNF, and
completes Happens exactly as the DEC reasoner's `EEncodeCompletion` does (per
ground clause with the atom positive: the negation of the other literals, no
body for a unit clause, false when no clause has the atom). Then it enumerates
every interpretation of HoldsAt, ReleasedAt (inertial fluents) and Happens
(before the last timepoint) and keeps those satisfying the sentences, the
completion, `!ReleasedAt(f,0)` (inertial) and the DEC axioms DEC5-DEC11 written
out here. Every atom enumerated is one the DEC reasoner counts: the state of
inertial fluents (and, under encoding 3, of every fluent) at every timepoint,
and every Happens atom. A chain `a -> b <-> c` is evaluated as `(a -> b) <-> c`,
the DEC reasoner's grammar.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seecer.dec.check import build_domain
from seecer.dec.loader import FOUNDATIONS_DIR
from seecer.dec.parser import parse_file, parse_text
from seecer.dec.reasoner import run

# A ground-able formula: ("H", fluent, positive, offset) is [!]HoldsAt(fluent, time+offset);
# ("E", event, positive, offset) is [!]Happens(event, time+offset); ("and"|"or"|"imp"|"iff", a, b).
Form = tuple


@dataclass
class Spec:
    fluents: list[str]
    events: list[str]
    tmax: int
    encoding3: bool = False
    noninertial: list[str] = field(default_factory=list)
    effects: list[tuple[str, str, str, tuple | None]] = field(default_factory=list)
    observations: list[tuple[str, bool, int]] = field(default_factory=list)
    facts: list[tuple[str, int]] = field(default_factory=list)
    # [time] sentences (the grounder drops instances out of range)
    sentences: list[Form] = field(default_factory=list)
    xor: tuple[str, ...] = ()


def lit_text(f: Form) -> str:
    kind, name, pos, off = f
    t = "time" if off == 0 else f"time+{off}"
    atom = f"HoldsAt({name}(),{t})" if kind == "H" else f"Happens({name}(),{t})"
    return atom if pos else "!" + atom


def form_text(f: Form) -> str:
    """Render a formula; chains of imp/iff are rendered left-nested and unparenthesised."""
    if f[0] in ("H", "E"):
        return lit_text(f)
    op, a, b = f
    sym = {"and": "&", "or": "|", "imp": "->", "iff": "<->"}[op]
    if op in ("imp", "iff"):
        left = form_text(a) if a[0] in ("H", "E", "imp", "iff") else f"({form_text(a)})"
        right = form_text(b) if b[0] in ("H", "E") else f"({form_text(b)})"
        return f"{left} {sym} {right}"
    return f"({form_text(a)}) {sym} ({form_text(b)})"


def render(spec: Spec) -> str:
    lines = []
    if spec.encoding3:
        lines.append("option encoding 3")
    lines += [f"fluent {f}()" for f in spec.fluents] + [f"event {e}()" for e in spec.events]
    if spec.noninertial:
        lines.append("noninertial " + ", ".join(spec.noninertial))
    for kind, e, f, cond in spec.effects:
        head = f"{kind}({e}(),{f}(),time)"
        lines.append(f"[time] {head}." if cond is None else f"[time] {lit_text(cond)} -> {head}.")
    for f, pos, t in spec.observations:
        lines.append(f"{'' if pos else '!'}HoldsAt({f}(),{t}).")
    for e, t in spec.facts:
        lines.append(f"Happens({e}(),{t}).")
    for s in spec.sentences:
        lines.append(f"[time] {form_text(s)}.")
    if spec.xor:
        lines.append("xor " + ", ".join(spec.xor))
    lines += ["completion Happens", f"range time 0 {spec.tmax}", "range offset 1 1"]
    return "\n".join(lines) + "\n"


EFFECTS = ("Initiates", "Terminates", "Releases")


@st.composite
def specs(draw):
    encoding3 = draw(st.booleans())
    nf = draw(st.integers(1, 2))
    ne = draw(st.integers(1, 2))
    tmax = draw(st.integers(1, 2 if nf + ne <= 3 else 1))
    fl = [f"F{i}" for i in range(nf)]
    ev = [f"E{i}" for i in range(ne)]
    spec = Spec(fl, ev, tmax, encoding3)
    if encoding3 and draw(st.booleans()):
        spec.noninertial = [fl[-1]]
    inertial = [f for f in fl if f not in spec.noninertial]

    def hlit(offsets=(0,)):
        return ("H", draw(st.sampled_from(fl)), draw(st.booleans()), draw(st.sampled_from(offsets)))

    for _ in range(draw(st.integers(0, 3)) if inertial else 0):
        kind = draw(st.sampled_from(EFFECTS if draw(st.booleans()) else EFFECTS[:2]))
        cond = hlit() if draw(st.booleans()) else None
        spec.effects.append(
            (kind, draw(st.sampled_from(ev)), draw(st.sampled_from(inertial)), cond)
        )
    for _ in range(draw(st.integers(0, 2))):
        spec.observations.append(
            (draw(st.sampled_from(fl)), draw(st.booleans()), draw(st.integers(0, tmax)))
        )
    for _ in range(draw(st.integers(0, 2))):
        spec.facts.append((draw(st.sampled_from(ev)), draw(st.integers(0, tmax - 1))))
    for _ in range(draw(st.integers(0, 2))):  # triggers, one or two events in the head
        heads = draw(st.lists(st.sampled_from(ev), min_size=1, max_size=2, unique=True))
        head: Form = ("E", heads[0], True, 0)
        if len(heads) == 2:
            head = ("and", head, ("E", heads[1], True, 0))
        spec.sentences.append(("imp", hlit((0, 1)), head))
    for _ in range(draw(st.integers(0, 1))):
        spec.sentences.append(("or", hlit(), hlit((0, 1))))
    for _ in range(draw(st.integers(0, 2))):  # chains: (a op1 b) op2 c
        a, b, c = hlit(), hlit((0, 1)), hlit()
        op1, op2 = draw(st.sampled_from(("imp", "iff"))), draw(st.sampled_from(("imp", "iff")))
        spec.sentences.append((op2, (op1, a, b), c))
    if ne == 2 and draw(st.booleans()):
        spec.xor = tuple(ev)
    return spec


# ---------------------------------------------------------------- grounding and CNF


class OutOfRange(Exception):
    pass


def ground(f: Form, t: int, tmax: int) -> Form:
    """The instance at time t; atoms are ("H"|"E", name, time); out of range raises."""
    if f[0] in ("H", "E"):
        kind, name, pos, off = f
        when = t + off
        if when > tmax or (kind == "E" and when >= tmax):
            raise OutOfRange
        return ("lit", (kind, name, when), pos)
    return (f[0], ground(f[1], t, tmax), ground(f[2], t, tmax))


def cnf(f: Form, pol: bool = True) -> list[frozenset]:
    """Clauses (frozensets of (atom, polarity)) of a ground formula at polarity pol."""
    if f[0] == "lit":
        return [frozenset({(f[1], f[2] == pol)})]
    if f[0] == "not":
        return cnf(f[1], not pol)
    op, a, b = f
    if op == "imp":
        return cnf(("or", ("not", a), b), pol)
    if op == "iff":
        return cnf(("and", ("imp", a, b), ("imp", b, a)), pol)
    if (op == "and") == pol:
        return cnf(a, pol) + cnf(b, pol)
    return [x | y for x in cnf(a, pol) for y in cnf(b, pol)]


def evaluate(f: Form, val: dict) -> bool:
    if f[0] == "lit":
        return val[f[1]] == f[2]
    op, a, b = f
    x, y = evaluate(a, val), evaluate(b, val)
    return {"and": x and y, "or": x or y, "imp": (not x) or y, "iff": x == y}[op]


def clauses_of(spec: Spec) -> tuple[list[Form], list[frozenset]]:
    """The ground instances of the sentences (for evaluation) and all their clauses."""
    tmax = spec.tmax
    instances: list[Form] = []
    for s in spec.sentences:
        for t in range(tmax + 1):
            try:
                instances.append(ground(s, t, tmax))
            except OutOfRange:
                continue
    clauses = [c for inst in instances for c in cnf(inst)]
    for e, t in spec.facts:
        clauses.append(frozenset({(("E", e, t), True)}))
    if spec.xor:
        for t in range(tmax):
            clauses.append(frozenset({(("E", e, t), True) for e in spec.xor}))
            for a, b in itertools.combinations(spec.xor, 2):
                clauses.append(frozenset({(("E", a, t), False), (("E", b, t), False)}))
    return instances, clauses


def completion(spec: Spec, clauses: list[frozenset]) -> list[tuple[tuple, list[list]]]:
    """EEncodeCompletion for Happens: per atom, None (no constraint) or the bodies
    (lists of literals to hold); an empty body list means the atom is false."""
    out = []
    for e in spec.events:
        for t in range(spec.tmax + 1):
            p = ("E", e, t)
            found = False
            bodies: list[list] = []
            for c in clauses:
                if (p, True) not in c:
                    continue
                found = True
                rest = [(a, not pol) for a, pol in c if (a, pol) != (p, True)]
                if rest:
                    bodies.append(rest)
            if not found:
                out.append((p, []))
            elif bodies:
                out.append((p, bodies))
    return out


# ---------------------------------------------------------------- brute force


def brute_force_count(spec: Spec) -> int:
    tmax = spec.tmax
    inertial = [f for f in spec.fluents if f not in spec.noninertial]
    instances, clauses = clauses_of(spec)
    comp = completion(spec, clauses)
    holds_keys = [("H", f, t) for f in spec.fluents for t in range(tmax + 1)]
    rel_keys = [(f, t) for f in inertial for t in range(tmax + 1)]
    happ_keys = [("E", e, t) for e in spec.events for t in range(tmax)]
    free = holds_keys + happ_keys
    count = 0
    for bits in itertools.product((False, True), repeat=len(free)):
        val = dict(zip(free, bits, strict=True))
        for e in spec.events:
            val[("E", e, tmax)] = False
        if not all(val[("H", f, t)] == pos for f, pos, t in spec.observations):
            continue
        if not all(any(val[a] == pol for a, pol in c) for c in clauses):
            continue
        if not _complete(comp, val):
            continue
        if not all(evaluate(i, val) for i in instances):
            continue
        for rbits in itertools.product((False, True), repeat=len(rel_keys)):
            released = dict(zip(rel_keys, rbits, strict=True))
            for f in spec.noninertial:
                for t in range(tmax + 1):
                    released[(f, t)] = True
            if all(not released[(f, 0)] for f in inertial) and _dec_axioms(spec, val, released):
                count += 1
    return count


def _complete(comp, val: dict) -> bool:
    for p, bodies in comp:
        if val[p] and not any(all(val[a] == pol for a, pol in b) for b in bodies):
            return False
    return True


def _effect(spec: Spec, kind: str, e: str, f: str, t: int, val: dict) -> bool:
    for k, ee, ff, cond in spec.effects:
        if (k, ee, ff) != (kind, e, f):
            continue
        if cond is None or val[("H", cond[1], t)] == cond[2]:
            return True
    return False


def _dec_axioms(spec: Spec, val: dict, released: dict) -> bool:
    def some(kind, f, t):
        return any(val[("E", e, t)] and _effect(spec, kind, e, f, t, val) for e in spec.events)

    for f in spec.fluents:
        for t in range(spec.tmax):
            h0, h1 = val[("H", f, t)], val[("H", f, t + 1)]
            r0, r1 = released[(f, t)], released[(f, t + 1)]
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
    dom = build_domain(statements, ["random.e"])
    return run(dom, 0, explain=False).count


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(specs())
def test_model_count_equals_brute_force(spec: Spec) -> None:
    text = render(spec)
    assert seecer_count(text) == brute_force_count(spec), text


def test_oracle_sees_inertia() -> None:
    spec = Spec(["F0"], ["E0"], 1, observations=[("F0", False, 0)], facts=[("E0", 0)])
    spec.effects.append(("Initiates", "E0", "F0", None))
    # F0 false at 0, E0 initiates it: true at 1; nothing is released.
    assert brute_force_count(spec) == seecer_count(render(spec)) == 1


def test_oracle_unit_fact_and_trigger() -> None:
    # The fact is a unit clause (no body); the trigger gives Happens(E0,0) -> F0(0).
    spec = Spec(["F0"], ["E0"], 1, facts=[("E0", 0)])
    spec.sentences.append(("imp", ("H", "F0", True, 0), ("E", "E0", True, 0)))
    assert brute_force_count(spec) == seecer_count(render(spec)) == 1


def test_oracle_reads_chains_left_to_right() -> None:
    spec = Spec(["F0", "F1"], ["E0"], 1)
    a, b = ("H", "F0", True, 0), ("H", "F1", True, 0)
    spec.sentences.append(("imp", ("imp", a, b), a))  # (F0 -> F1) -> F0: F0 must hold
    assert "HoldsAt(F0(),time) -> HoldsAt(F1(),time) -> HoldsAt(F0(),time)" in render(spec)
    assert brute_force_count(spec) == seecer_count(render(spec)) == 2


def test_oracle_counts_noninertial_state_under_encoding3() -> None:
    spec = Spec(["F0"], ["E0"], 1, encoding3=True, noninertial=["F0"])
    assert brute_force_count(spec) == seecer_count(render(spec)) == 4


def test_a_generic_release_frees_every_fluent() -> None:
    """`Releases(E0(),fluent,time)` with a variable fluent: after E0 at 0 both
    fluents are released at 1, so each may take either value there (4 models); a
    frame axiom kept for them would leave none (DEC11 against a fixed ReleasedAt)."""
    text = "sort object\nobject O\nfluent F0()\nfluent F1()\nevent E0()\n"
    text += "HoldsAt(F0(),0).\n!HoldsAt(F1(),0).\n[fluent,time] Releases(E0(),fluent,time).\n"
    text += "Happens(E0(),0).\ncompletion Happens\nrange time 0 1\nrange offset 1 1\n"
    assert seecer_count(text) == 4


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
