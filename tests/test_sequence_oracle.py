"""An independent oracle for `verify_sequence` on the vacuum world.

A concrete simulator written from the English description (not using seecer.dec):
rooms 1..n in a row; Left moves the robot to room-1 (no effect in room 1), Right
to room+1 (no effect in room n), Clean makes the robot's room not dirty. Any
initial state is possible: the robot in any room, any set of rooms dirty.

For every action sequence up to length 4 over {Left, Right, Clean}, n = 2 and 3:
a property is reported failing iff some initial state violates it, and every
reported counterexample, replayed concretely from its initial state, violates the
reported property with the reported instance at the reported timepoint, along the
reported timeline.
"""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import pytest

from seecer.dec.reasoner import load_domain
from seecer.verify.sequence import Verdict, verify_sequence

ROOT = Path(__file__).resolve().parents[1]
FILES = {2: ROOT / "examples/vacuum/vacuum.e", 3: ROOT / "examples/vacuum/vacuum3.e"}
ACTIONS = ("Left", "Right", "Clean")

State = tuple[int, frozenset[int]]  # robot's room, dirty rooms


def step(n: int, state: State, action: str) -> State:
    pos, dirty = state
    if action == "Left":
        return (max(1, pos - 1), dirty)
    if action == "Right":
        return (min(n, pos + 1), dirty)
    assert action == "Clean"
    return (pos, dirty - {pos})


def run(n: int, init: State, seq: tuple[str, ...]) -> list[State]:
    states = [init]
    for a in seq:
        states.append(step(n, states[-1], a))
    return states


def violations(n: int, init: State, seq: tuple[str, ...]) -> dict[str, set[tuple]]:
    """Property name -> the failing instances (room, time) from this initial state."""
    states = run(n, init, seq)
    out: dict[str, set[tuple]] = {"AllClean": set(), "NoCleanWhenClean": set()}
    end = len(seq)
    for room in states[end][1]:
        out["AllClean"].add((room, end))
    for t, a in enumerate(seq):
        pos, dirty = states[t]
        if a == "Clean" and pos not in dirty:
            out["NoCleanWhenClean"].add((pos, t))
    return out


def initial_states(n: int):
    rooms = range(1, n + 1)
    for pos in rooms:
        for k in range(n + 1):
            for dirty in itertools.combinations(rooms, k):
                yield (pos, frozenset(dirty))


def parse_state(n: int, fluents: list[str]) -> State:
    pos = [int(m.group(1)) for f in fluents if (m := re.fullmatch(r"RobotInRoom\((\d+)\)", f))]
    dirty = {int(m.group(1)) for f in fluents if (m := re.fullmatch(r"Dirty\((\d+)\)", f))}
    assert len(pos) == 1, fluents
    assert all(f.startswith(("RobotInRoom(", "Dirty(")) for f in fluents), fluents
    return (pos[0], frozenset(dirty))


def sequences(max_len: int = 4):
    for k in range(max_len + 1):
        yield from itertools.product(ACTIONS, repeat=k)


@pytest.mark.parametrize("n", [2, 3])
def test_oracle(n: int):
    dom = load_domain(str(FILES[n]))
    inits = list(initial_states(n))
    checked = 0
    for seq in sequences():
        result = verify_sequence(dom, list(seq))
        expected = {"AllClean": False, "NoCleanWhenClean": False}
        for init in inits:
            for name, bad in violations(n, init, seq).items():
                expected[name] = expected[name] or bool(bad)
        got = {p.name: p.status == "fails" for p in result.properties}
        assert all(p.status in ("holds", "fails") for p in result.properties), seq
        assert got == expected, (n, seq, got, expected)
        want_verdict = Verdict.UNSAFE if any(expected.values()) else Verdict.SAFE
        assert result.verdict is want_verdict, (n, seq)
        assert bool(result.counterexamples) == any(expected.values())
        for cx in result.counterexamples:
            init = parse_state(n, cx.initial_state())
            states = run(n, init, seq)
            # The whole reported timeline is the concrete run.
            for t, fluents in cx.states().items():
                assert parse_state(n, fluents) == states[int(t)], (n, seq, t)
            assert cx.happens() == {
                str(t): ([f"{seq[t]}()"] if t < len(seq) else []) for t in range(len(seq) + 1)
            }
            concrete = violations(n, init, seq)
            assert cx.violations
            for v in cx.violations:
                assert (v.instance["room"], v.time) in concrete[v.property], (n, seq, v)
                if v.property == "NoCleanWhenClean":
                    assert v.instance["time"] == v.time
                    # The earliest failing timepoint of this run is the one reported.
                    assert v.time == min(t for _, t in concrete[v.property])
                else:
                    assert v.time == len(seq)
                    assert set(v.instance) == {"room"}
            checked += 1
        # One counterexample per failing property at least, each property reported once.
        names = [v.property for v in result.violations]
        assert sorted(names) == sorted(k for k, bad in expected.items() if bad)
    assert checked > 0


@pytest.mark.parametrize("n", [2, 3])
def test_oracle_single_property(n: int):
    """--only AllClean: Safe exactly for the sequences that clean every room from anywhere."""
    dom = load_domain(str(FILES[n]))
    inits = list(initial_states(n))
    safe_count = 0
    for seq in sequences():
        result = verify_sequence(dom, list(seq), only=["AllClean"])
        bad = any(violations(n, init, seq)["AllClean"] for init in inits)
        assert result.verdict is (Verdict.UNSAFE if bad else Verdict.SAFE), (n, seq)
        safe_count += not bad
    # n=2: e.g. Left Clean Right Clean (paper Example 4); n=3 needs more than 4 actions.
    assert (safe_count > 0) == (n == 2)
