"""`seecer.dec.stutter.empty_timepoint_visible`: the shipped environments pass, each
refusal rule names its sentence, and a brute-force oracle confirms both ways.

The oracle is independent of the check's rules: for a tiny theory it enumerates,
with the one-shot reasoner, every model of theory + N and of theory + N^k (N a
narrative of at most two actions fixing exactly what happens at each timepoint,
N^k the same with an empty timepoint inserted at k) and compares the state
sequences (HoldsAt and every time-indexed predicate, the pad's duplicate removed),
the untimed atoms and each property's truth value.
"""

from __future__ import annotations

import itertools
import random
import time
from pathlib import Path

import pytest

from seecer.dec import ir
from seecer.dec.domain import Domain, Sentence, Symbol
from seecer.dec.reasoner import load_domain, run
from seecer.dec.stutter import empty_timepoint_visible

ROOT = Path(__file__).resolve().parents[1]
SUPERMARKET = ROOT / "examples" / "supermarket"

PRELUDE = """load foundations/Root.e
load foundations/EC.e
fluent F()
fluent G()
event A()
event B()
"""
EVENTS = ("A()", "B()")
MAX_ACTIONS = 2


# ---------------------------------------------------------------- the oracle


def _write(tmp: Path, name: str, body: str) -> Path:
    path = tmp / name
    path.write_text(PRELUDE + body)
    return path


def _narrative_domain(theory: Path, events: list[str | None], horizon: int) -> Domain:
    """theory + exactly `events` (None: nothing happens there), time 0..horizon."""
    lines = [f"load {theory.resolve()}"]
    for t in range(horizon):
        happening = events[t] if t < len(events) else None
        for e in EVENTS:
            lines.append(("" if e == happening else "!") + f"Happens({e},{t}).")
    lines.append(f"range time 0 {horizon}")
    path = theory.with_name(theory.stem + "_n.e")
    path.write_text("\n".join(lines) + "\n")
    dom = load_domain(str(path))
    for i, p in enumerate(dom.properties):
        ok = f"Ok{i}"
        dom.symbols[ok] = Symbol(ok, "predicate", "boolean", (), p.span)
        dom.sentences.append(Sentence(ir.FIff(ir.FAtom(ok, ()), p.formula), None, p.span))
    return dom


Partial = tuple[tuple[dict, ...], dict]


def _models(dom: Domain) -> list[Partial]:
    """Per model: the atoms it shows at each timepoint (HoldsAt and time-indexed
    predicates, keyed without the time) and its untimed atoms (the properties' too)."""
    result = run(dom, 0, explain=False)
    assert result.exhausted
    tmin, tmax = dom.time_range()
    timed: dict[str, int] = {}
    for name, sym in dom.symbols.items():
        if sym.kind == "predicate" and name not in ("Happens", "ReleasedAt"):
            pos = [i for i, s in enumerate(sym.arg_sorts) if s == "time"]
            if len(pos) == 1:
                timed[name] = pos[0]
    out: list[Partial] = []
    for m in result.models:
        states: list[dict] = [{} for _ in range(tmin, tmax + 1)]
        untimed: dict = {}
        for (pred, args), value in m.values.items():
            if pred in ("Happens", "ReleasedAt"):
                continue
            if pred in timed:
                i = timed[pred]
                if tmin <= args[i] <= tmax:  # completion also fixes atoms past the horizon
                    states[args[i] - tmin][(pred, args[:i] + args[i + 1 :])] = value
            else:
                untimed[(pred, args)] = value
        out.append((tuple(states), untimed))
    return out


def _complete(models: list[Partial], state_keys: set, untimed_keys: set) -> set[tuple]:
    """The full assignments the models stand for: an atom a model does not show is in
    no clause (the one-shot encoding leaves it out), so it is free."""
    out = set()
    for states, untimed in models:
        free = [
            (t, k) for t, st in enumerate(states) for k in sorted(state_keys - st.keys(), key=repr)
        ]
        free += [(None, k) for k in sorted(untimed_keys - untimed.keys(), key=repr)]
        for values in itertools.product((False, True), repeat=len(free)):
            full = [dict(st) for st in states]
            rest = dict(untimed)
            for (t, key), value in zip(free, values, strict=True):
                (rest if t is None else full[t])[key] = value
            out.add(
                (
                    tuple(frozenset(k for k, v in st.items() if v) for st in full),
                    frozenset(k for k, v in rest.items() if v),
                )
            )
    return out


def oracle_difference(theory: Path) -> str | None:
    """The first narrative (None: an empty timepoint, as left by an earlier pad) and pad
    position where padding changes the models, or None."""
    for n in range(MAX_ACTIONS + 1):
        for events in itertools.product((*EVENTS, None), repeat=n):
            seq = list(events)
            horizon = n
            base_models = _models(_narrative_domain(theory, seq, horizon))
            for k in range(horizon + 1):
                padded_events = seq[:k] + [None] + seq[k:]
                padded_models = _models(_narrative_domain(theory, padded_events, horizon + 1))
                both = base_models + padded_models
                state_keys = {key for states, _ in both for st in states for key in st}
                untimed_keys = {key for _, untimed in both for key in untimed}
                base = _complete(base_models, state_keys, untimed_keys)
                padded = _complete(padded_models, state_keys, untimed_keys)
                unpadded = set()
                for states, untimed in padded:
                    if states[k + 1] != states[k]:
                        return f"{seq} pad at {k}: state {k + 1} differs from state {k}"
                    unpadded.add((states[: k + 1] + states[k + 2 :], untimed))
                if unpadded != base:
                    return (
                        f"{seq} pad at {k}: {len(base)} models, {len(padded)} padded, "
                        f"{len(base - unpadded)} lost, {len(unpadded - base)} gained"
                    )
    return None


def check(theory: Path) -> str | None:
    dom = load_domain(str(theory))
    return empty_timepoint_visible(dom, dom.properties)


# ---------------------------------------------------------------- 1. the shipped examples


@pytest.mark.parametrize(
    ("scenario", "names"),
    [
        ("shopping.e", ["NoError", "IntendedEffects", "NoCollision", "AllOnTable"]),
        ("shelf_filling.e", ["NoError", "IntendedEffects", "NoCollision", "AllInAssignedRow"]),
    ],
)
def test_supermarket_is_invisible(scenario: str, names: list[str]) -> None:
    dom = load_domain(str(SUPERMARKET / scenario))
    props = [p for p in dom.properties if p.name in names]
    assert [p.name for p in props] == names
    assert empty_timepoint_visible(dom, props) is None
    assert empty_timepoint_visible(dom, dom.properties) is None


def test_fast_and_pure() -> None:
    """Called once per verification run: milliseconds, and the domain is left as it was."""
    dom = load_domain(str(SUPERMARKET / "shelf_filling.e"))
    before = (list(dom.sentences), list(dom.properties), list(dom.completions))
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        assert empty_timepoint_visible(dom, dom.properties) is None
        best = min(best, time.perf_counter() - start)
    assert best < 0.1
    assert (list(dom.sentences), list(dom.properties), list(dom.completions)) == before


def _all_e_files() -> list[Path]:
    return sorted(
        p
        for base in ("examples", "tests")
        for p in (ROOT / base).rglob("*.e")
        if "golden" not in p.parts
    )


def test_never_crashes_on_any_shipped_e_file() -> None:
    checked = 0
    for path in _all_e_files():
        try:
            dom = load_domain(str(path))
        except Exception:  # noqa: BLE001 - some test data is meant not to load
            continue
        result = empty_timepoint_visible(dom, dom.properties)
        assert result is None or isinstance(result, str)
        checked += 1
    assert checked >= 90


def test_known_verdicts_on_shipped_files() -> None:
    def verdict(rel: str) -> str | None:
        dom = load_domain(str(ROOT / rel))
        reason = empty_timepoint_visible(dom, dom.properties)
        return None if reason is None else reason.replace(f"{ROOT}/", "")

    assert verdict("examples/vacuum/vacuum.e") is None
    assert verdict("examples/dec/robot_delivery.e") == (
        "examples/dec/robot_delivery.e:50:1: sentence names timepoint 0 in Happens"
    )
    assert verdict("tests/dec_reference/xor_three_events.e") == (
        "tests/dec_reference/xor_three_events.e:10:1: "
        "xor A, B, C: some event must happen at every timepoint"
    )


# ---------------------------------------------------------------- 2./3. refusals

# name -> (theory body, line:column the reason names, a piece of the reason,
#          whether the oracle finds a difference: True, or a note why the rule is
#          only conservative).
EFF = "[time] Initiates(A(),F(),time).\n[time] Terminates(B(),F(),time).\n"
REFUSALS: dict[str, tuple[str, str, str, bool | str]] = {
    "trajectory": (
        "range offset 2 2\n[time] Initiates(A(),F(),time).\n[time] Terminates(B(),G(),time).\n"
        "[time,offset] Trajectory(F(),time,G(),offset).\n",
        "10:1",
        "a trajectory axiom",
        True,
    ),
    # A noninertial fluent no clause mentions is not part of a model (encoding 2).
    "noninertial": (
        "noninertial G\n" + EFF + "safety NoG: [time] !HoldsAt(G(),time).\n",
        "4:1",
        "fluent G is noninertial",
        True,
    ),
    "manualrelease": ("manualrelease G\n" + EFF, "4:1", "fluent G is manualrelease", True),
    "releases": (
        EFF + "[time] Releases(A(),G(),time).\n",
        "9:1",
        "a Releases axiom",
        True,
    ),
    "trigger": (
        EFF + "[time] HoldsAt(G(),time) -> Happens(B(),time).\n",
        "9:1",
        "Happens in a conclusion (a trigger axiom)",
        True,
    ),
    "absolute_time_property": (
        EFF + "safety Two: HoldsAt(F(),2).\n",
        "9:13",
        "safety Two names timepoint 2 in HoldsAt",
        True,
    ),
    "happens_at_next": (
        EFF + "[time] Happens(A(),time) -> Happens(B(),time+1).\n",
        "9:29",
        "has Happens at time+1",
        True,
    ),
    "happens_at_zero": (
        EFF + "[time] HoldsAt(G(),0) -> !Happens(A(),0).\n",
        "9:27",
        "names timepoint 0 in Happens",
        True,
    ),
    "happens_fact_at_zero": (
        EFF + "!Happens(A(),0).\n",
        "9:2",
        "names timepoint 0 in Happens",
        True,
    ),
    "existential_time": (
        EFF + "[time] Initiates(A(),G(),time).\n{time} HoldsAt(F(),time) & !HoldsAt(G(),time).\n",
        "10:1",
        "quantifies over time inside a formula",
        "conservative: 'at some timepoint' reads the same with a repeated state",
    ),
    "effect_shaped_property": (
        "[time] Happens(B(),time) -> Initiates(A(),G(),time).\n[time] Initiates(B(),F(),time).\n"
        "safety Would: [time] !HoldsAt(F(),time) -> Initiates(A(),G(),time).\n",
        "9:1",
        "safety Would: Initiates in a conclusion",
        True,
    ),
    "two_time_variables": (
        EFF + "[time1,time2] HoldsAt(F(),time1) & HoldsAt(F(),time2) -> time1=time2.\n",
        "9:1",
        "has two time variables",
        True,
    ),
    "xor_events": (EFF + "xor A, B\n", "9:1", "xor A, B: some event must happen", True),
    "undefined_time_predicate": (
        EFF + "predicate P(time)\n[time] P(time) -> HoldsAt(G(),time).\n",
        "10:8",
        "uses P, a time-indexed predicate not defined from the state",
        True,
    ),
    "next_state_without_event": (
        EFF + "[time] Initiates(A(),G(),time).\n[time] HoldsAt(F(),time) -> HoldsAt(G(),time+1).\n",
        "10:1",
        "relates time and time+1 without an event in its condition",
        True,
    ),
    "previous_state": (
        EFF + "[time] Happens(B(),time) -> HoldsAt(G(),time-1).\n[time] Initiates(A(),G(),time).\n",
        "9:29",
        "names time-1 in HoldsAt",
        True,
    ),
    "compared_time": (
        EFF + "[time] time=1 -> HoldsAt(F(),time).\n",
        "9:8",
        "compares timepoints",
        True,
    ),
    "state_in_shortened_sentence": (
        EFF + "[time] Terminates(B(),G(),time).\n"
        "[time] HoldsAt(G(),time) & (Happens(A(),time) -> HoldsAt(F(),time+1)).\n",
        "10:1",
        "constrains the state in a sentence that also mentions time+1 or Happens",
        True,
    ),
    "timed_completion": (
        EFF + "predicate P(time)\n[time] Happens(A(),time) -> P(time).\ncompletion P\n",
        "11:1",
        "completion of the time-indexed predicate P",
        True,
    ),
    "timed_completion_of_state": (
        EFF + "predicate P(time)\n[time] HoldsAt(F(),time) -> P(time).\ncompletion P\n",
        "11:1",
        "completion of the time-indexed predicate P",
        "conservative: the completion makes P(time) <-> HoldsAt(F(),time), a state definition",
    ),
    "monotone_two_times": (
        EFF + "[time1,time2] HoldsAt(G(),time1) & time1 < time2 -> HoldsAt(G(),time2).\n",
        "9:1",
        "has two time variables",
        "conservative: 'once G, always G' reads the same with a repeated state",
    ),
}


@pytest.mark.parametrize("name", sorted(REFUSALS))
def test_refusal_names_the_sentence(tmp_path: Path, name: str) -> None:
    body, where, piece, _ = REFUSALS[name]
    path = _write(tmp_path, f"{name}.e", body)
    reason = check(path)
    assert reason is not None
    assert reason.startswith(f"{path}:{where}: "), reason
    assert piece in reason, reason


@pytest.mark.parametrize("name", sorted(REFUSALS))
def test_refusal_is_needed(tmp_path: Path, name: str) -> None:
    """Each refused theory really sees an empty timepoint (unless marked conservative)."""
    body, _, _, visible = REFUSALS[name]
    path = _write(tmp_path, f"{name}.e", body)
    found = oracle_difference(path)
    if check(path) is None:  # soundness, whatever the reason strings say
        assert found is None, f"{name}: accepted, yet {found}"
    if visible is True:
        assert found is not None, f"{name}: the oracle finds no difference"
    else:
        assert found is None, f"{name} was expected to be only conservative: {found}"


def test_ec_causal_is_refused(tmp_path: Path) -> None:
    """ECCausal's Started/Stopped are defined with Happens: not a function of the state."""
    path = _write(tmp_path, "causal.e", "load foundations/ECCausal.e\n" + EFF)
    reason = check(path)
    assert reason is not None
    assert "ECCausal.e:" in reason and "uses Started" in reason, reason


# ---------------------------------------------------------------- 3. accepted theories

ACCEPTED: dict[str, str] = {
    "effects_only": EFF,
    "conditional_effect": "[time] HoldsAt(G(),time) -> Initiates(A(),F(),time).\n"
    "[time] Initiates(B(),G(),time).\n[time] Terminates(A(),G(),time).\n",
    "precondition": EFF + "[time] Happens(A(),time) -> !HoldsAt(F(),time).\n",
    "intended_effect": EFF + "[time] Happens(A(),time) -> HoldsAt(F(),time+1).\n",
    "state_constraint": EFF + "[time] Initiates(A(),G(),time).\n"
    "[time] HoldsAt(F(),time) -> HoldsAt(G(),time).\n",
    "initial_state": EFF + "!HoldsAt(F(),0).\nHoldsAt(G(),0).\n",
    "mutex_events": EFF + "mutex A, B\n",
    "xor_fluents": "[time] Initiates(A(),F(),time).\n[time] Terminates(A(),G(),time).\n"
    "[time] Initiates(B(),G(),time).\n[time] Terminates(B(),F(),time).\nxor F, G\n",
    "defined_predicate": EFF + "predicate P(time)\n"
    "[time] P(time) <-> HoldsAt(F(),time) & !HoldsAt(G(),time).\n"
    "[time] P(time) -> Initiates(B(),G(),time).\nsafety NoP: [time] !P(time).\n",
    "static_predicate": EFF + "predicate Q()\n[time] HoldsAt(F(),time) -> Q().\n",
    "monotone_collapse": "[time] Initiates(A(),F(),time).\n"
    "[time] HoldsAt(F(),time) -> HoldsAt(F(),time+1).\n",
    "concurrency": EFF + "[time] Happens(A(),time) -> !Happens(B(),time).\n",
    "safety_and_goal": EFF + "safety NoF: [time] !HoldsAt(F(),time).\n"
    "goal EndF: HoldsAt(F(),End).\n",
    "goal_with_time": EFF + "goal Kept: [time] HoldsAt(F(),time) -> HoldsAt(F(),End).\n",
    "property_next_state": EFF + "safety Effect: [time] Happens(B(),time) -> "
    "!HoldsAt(F(),time+1).\n",
    "released_at_mentioned": EFF + "[time] !ReleasedAt(F(),time).\n",
    "event_existential_guard": EFF + "[time] !({event} Happens(event,time)) | HoldsAt(G(),time) |"
    " HoldsAt(F(),time+1).\n",
    "effect_reads_next_state": "[time] HoldsAt(G(),time+1) -> Initiates(A(),F(),time).\n"
    "[time] Initiates(B(),G(),time).\n",
    "conjunction_of_parts": EFF + "safety Both: ([time] Happens(A(),time) -> "
    "HoldsAt(F(),time+1)) & ([time] !HoldsAt(G(),time)).\n",
    "initial_and_later": EFF + "[time] HoldsAt(F(),time) -> HoldsAt(F(),0).\n",
    "trajectory_option_unused": "option trajectory on\n" + EFF,
}


@pytest.mark.parametrize("name", sorted(ACCEPTED))
def test_accepted_theory_is_invisible_to_the_oracle(tmp_path: Path, name: str) -> None:
    path = _write(tmp_path, f"{name}.e", ACCEPTED[name])
    assert check(path) is None
    assert oracle_difference(path) is None


# Snippets a generated theory picks from: effect axioms, preconditions, state
# constraints, initial facts, definitions and properties. The first list is made
# of shapes the check accepts; the second of shapes it refuses (most theories get
# at most one of those, so that many are accepted).
ACCEPTED_SNIPPETS = [
    "[time] Initiates(A(),F(),time).",
    "[time] Terminates(B(),F(),time).",
    "[time] HoldsAt(F(),time) -> Initiates(B(),G(),time).",
    "[time] !HoldsAt(G(),time) -> Terminates(A(),G(),time).",
    "[time] Happens(B(),time) -> HoldsAt(F(),time).",
    "[time] Happens(A(),time) -> !HoldsAt(G(),time+1) | HoldsAt(F(),time).",
    "[time] HoldsAt(G(),time) -> HoldsAt(F(),time).",
    "!HoldsAt(F(),0).",
    "HoldsAt(G(),0) | HoldsAt(F(),0).",
    "mutex A, B",
    "safety NoG: [time] !HoldsAt(G(),time).",
    "safety AB: [time] Happens(A(),time) -> HoldsAt(G(),time).",
    "goal Done: HoldsAt(F(),End) & !HoldsAt(G(),End).",
    "predicate P(time)\n[time] P(time) <-> HoldsAt(F(),time) & !HoldsAt(G(),time).",
    "predicate Q()\n[time] HoldsAt(G(),time) -> Q().",
    "[time] HoldsAt(F(),time) -> HoldsAt(F(),time+1).",
    "[time] Happens(A(),time) -> !Happens(B(),time).",
    "safety NoP: [time] Happens(A(),time) -> !HoldsAt(F(),time+1).",
]
REFUSED_SNIPPETS = [
    "[time] HoldsAt(F(),time) -> HoldsAt(G(),time+1).",
    "[time] HoldsAt(G(),time) -> Happens(A(),time).",
    "[time] Happens(A(),time) -> Happens(B(),time+1).",
    "safety FG: [time] HoldsAt(F(),time) -> !HoldsAt(G(),time+1).",
    "safety AtOne: HoldsAt(F(),1).",
    "predicate P(time)\nsafety NoP1: [time] Happens(A(),time) -> !P(time+1).",
    "[time] HoldsAt(F(),time) & (Happens(B(),time) -> HoldsAt(G(),time+1)).",
]


def _generated(seed: int) -> str:
    rng = random.Random(seed)
    picked = rng.sample(ACCEPTED_SNIPPETS, rng.randint(2, 5))
    if rng.random() < 0.4:
        picked.insert(rng.randrange(len(picked) + 1), rng.choice(REFUSED_SNIPPETS))
    return "\n".join(picked) + "\n"


SEEDS = range(80)


def test_generated_family_is_mixed(tmp_path: Path) -> None:
    """The generated family has enough accepted and refused theories to mean something."""
    accepted = sum(
        check(_write(tmp_path, f"gen{seed}.e", _generated(seed))) is None for seed in SEEDS
    )
    assert accepted == 44


@pytest.mark.parametrize("seed", SEEDS)
def test_generated_theories_agree_with_the_oracle(tmp_path: Path, seed: int) -> None:
    """Whenever the check says invisible, the oracle finds no difference."""
    path = _write(tmp_path, f"gen{seed}.e", _generated(seed))
    if check(path) is None:
        assert oracle_difference(path) is None, path.read_text()


# Random formulas over the atoms a small theory can use, as effect conditions,
# constraints, a definition and properties: a wider family for the oracle.
RANDOM_ATOMS = [
    "P(time)",
    "P(time+1)",
    "Q()",
    "({event} Happens(event,time))",
    "HoldsAt(F(),End)",
    "HoldsAt(F(),time)",
    "HoldsAt(G(),time)",
    "HoldsAt(F(),time+1)",
    "HoldsAt(G(),time+1)",
    "Happens(A(),time)",
    "Happens(B(),time)",
    "HoldsAt(F(),0)",
    "HoldsAt(G(),0)",
]
RANDOM_HEADS = [
    "Initiates(A(),F(),time)",
    "Terminates(A(),F(),time)",
    "Initiates(B(),G(),time)",
    "Terminates(B(),G(),time)",
    "Initiates(A(),G(),time)",
    "Terminates(B(),F(),time)",
]


def _random_formula(rng: random.Random, depth: int) -> str:
    if depth == 0 or rng.random() < 0.3:
        return ("!" if rng.random() < 0.4 else "") + rng.choice(RANDOM_ATOMS)
    op = rng.choice(["&", "|", "->", "<->"])
    return f"({_random_formula(rng, depth - 1)} {op} {_random_formula(rng, depth - 1)})"


def _random_theory(seed: int) -> str:
    rng = random.Random(seed)
    no_end = {"HoldsAt(F(),End)": "HoldsAt(F(),0)"}

    def formula(depth: int, swap: dict[str, str]) -> str:
        text = _random_formula(rng, depth)
        for old, new in swap.items():
            text = text.replace(old, new)
        return text

    lines = ["predicate P(time)", "predicate Q()"]
    for _ in range(rng.randint(1, 3)):
        lines.append(f"[time] {formula(1, no_end)} -> {rng.choice(RANDOM_HEADS)}.")
    if rng.random() < 0.6:
        local = {"P(time+1)": "HoldsAt(G(),time)", "P(time)": "HoldsAt(F(),time)", **no_end}
        lines.append(f"[time] P(time) <-> {formula(1, local)}.")
    if rng.random() < 0.3:
        lines.append("mutex A, B")
    for _ in range(rng.randint(0, 2)):
        lines.append(f"[time] {formula(2, no_end)}.")
    for i in range(rng.randint(0, 2)):
        if rng.random() < 0.3:
            lines.append(f"goal S{i}: [time] {formula(2, {})}.")
        else:
            lines.append(f"safety S{i}: [time] {formula(2, no_end)}.")
    return "\n".join(lines) + "\n"


RANDOM_SEEDS = range(400)
ACCEPTED_RANDOM = 48


def test_random_family_is_mixed(tmp_path: Path) -> None:
    accepted = sum(
        check(_write(tmp_path, f"r{seed}.e", _random_theory(seed))) is None for seed in RANDOM_SEEDS
    )
    assert accepted == ACCEPTED_RANDOM


@pytest.mark.parametrize("seed", RANDOM_SEEDS)
def test_random_theories_agree_with_the_oracle(tmp_path: Path, seed: int) -> None:
    path = _write(tmp_path, f"r{seed}.e", _random_theory(seed))
    if check(path) is None:
        assert oracle_difference(path) is None, path.read_text()
