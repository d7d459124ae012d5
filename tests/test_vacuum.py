"""The bundled vacuum world as a plain DEC domain: its initial states and its dynamics."""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.dec.reasoner import load_domain, run
from seecer.verify.sequence import prepare_domain

ROOT = Path(__file__).resolve().parents[1]
FILES = {2: ROOT / "examples/vacuum/vacuum.e", 3: ROOT / "examples/vacuum/vacuum3.e"}


@pytest.mark.parametrize("n", [2, 3])
def test_rooms_and_properties(n):
    dom = load_domain(str(FILES[n]))
    assert dom.ranges["room"] == (1, n)
    assert "time" not in dom.ranges  # verification files leave the horizon to the sequence
    assert [(p.name, p.kind) for p in dom.properties] == [
        ("AllClean", "goal"),
        ("NoCleanWhenClean", "safety"),
    ]


@pytest.mark.parametrize("n", [2, 3])
def test_initial_states_are_open(n):
    # Horizon 0, no events: the robot in any of n rooms, any subset of rooms dirty.
    dom, _ = prepare_domain(load_domain(str(FILES[n])), 0)
    result = run(dom, 0)
    assert result.count == n * 2**n
    for m in result.models:
        assert sum(1 for f in m.true_fluents(0) if f[0] == "RobotInRoom") == 1


def test_without_a_narrative_events_are_free():
    # Horizon 1 with no sequence: any subset of {Left, Right, Clean} may happen at 0,
    # and every model keeps the robot in exactly one room.
    dom, _ = prepare_domain(load_domain(str(FILES[2])), 1)
    result = run(dom, 0)
    assert result.count == 2 * 4 * 8
    for m in result.models:
        for t in (0, 1):
            assert sum(1 for f in m.true_fluents(t) if f[0] == "RobotInRoom") == 1
