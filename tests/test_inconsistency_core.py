"""An inconsistent plan path is explained from the session's own clauses: the
first impossible timepoint and an unsatisfiable core of the environment's
sentences and the path's scopes, checked against `seecer sequence`'s
explanation of the same actions (an independent encoding)."""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.dec.reasoner import load_domain
from seecer.verify.binding import Binding
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan
from seecer.verify.sequence import InconsistentSequence, verify_sequence

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"

BROKEN = "[time] Happens(Clean,time) -> HoldsAt(Dirty(1),time+1) & !HoldsAt(Dirty(1),time+1).\n"


def _broken_env(tmp_path: Path) -> Path:
    env = tmp_path / "broken.e"
    env.write_text(f"load {VAC / 'vacuum_plan.e'}\n{BROKEN}")
    return env


def _inconsistency(plan: Path, env: Path) -> dict:
    verifier = PlanVerifier(load_plan(str(plan)), load_domain(str(env)), Binding(), PlanOptions())
    result = verifier.run()  # no domain path given: nothing is read again from disk
    assert result.inconsistency is not None
    return result.inconsistency


def test_the_core_names_the_clashing_sentence_and_the_action(tmp_path: Path) -> None:
    env = _broken_env(tmp_path)
    bad = _inconsistency(VAC / "vacuum_mutant_blind.lisp", env)
    assert bad["time"] == 1
    assert bad["core"] == [
        f"{env}:2:1: [time] Happens(Clean,time) -> HoldsAt(Dirty(1),(time+1)) & "
        "!HoldsAt(Dirty(1),(time+1))",
        "the plan's actions at timepoint 1: Clean() (and no other event)",
    ]


def test_the_plan_core_agrees_with_the_sequence_core(tmp_path: Path) -> None:
    """The sentences of the plan's core are those of `seecer sequence`'s core on the
    path's actions up to the first impossible one, and at the same timepoint."""
    env = _broken_env(tmp_path)
    bad = _inconsistency(VAC / "vacuum_mutant_blind.lisp", env)
    actions = [bad["actions"][str(t)][0] for t in range(bad["time"] + 1)]
    with pytest.raises(InconsistentSequence) as exc:
        verify_sequence(load_domain(str(env)), actions)
    assert exc.value.time == bad["time"]
    sentences = [c for c in exc.value.core if c.startswith(str(env))]
    assert [c for c in bad["core"] if c.startswith(str(env))] == sentences


def test_an_environment_contradicting_a_later_action_names_that_timepoint(tmp_path: Path) -> None:
    """The clash needs two cleans: the first is possible, the second is not."""
    env = tmp_path / "twice.e"
    env.write_text(
        f"load {VAC / 'vacuum_plan.e'}\n"
        "fluent CleanedOnce()\n"
        "[time] Initiates(Clean,CleanedOnce(),time).\n"
        "!HoldsAt(CleanedOnce(),0).\n"
        "[time] HoldsAt(CleanedOnce(),time) -> !Happens(Clean,time).\n"
    )
    bad = _inconsistency(VAC / "vacuum_mutant_blind.lisp", env)
    assert bad["time"] == 3
    assert "the plan's actions at timepoint 3: Clean() (and no other event)" in bad["core"]
    assert any(line.startswith(f"{env}:5:1:") for line in bad["core"])
