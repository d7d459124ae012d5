"""The paper's evaluation: the six supermarket plans verified by `seecer verify`.

Verdicts come from the environment and the plans only (plain `verify_plan` runs);
the mutants' counterexamples must name the property the mutation breaks. The
Shelf Filling proofs take minutes: they are the slowest tests of the suite.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.dec.reasoner import load_domain
from seecer.verify.binding import Binding
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan
from seecer.verify.sequence import Verdict

SUPER = Path(__file__).resolve().parents[1] / "examples" / "supermarket"

CASES = [
    ("shopping_demo.lisp", "shopping.e", Verdict.SAFE, None),
    ("shopping_demo_mod1.lisp", "shopping.e", Verdict.UNSAFE, "NoError"),
    ("shopping_demo_mod2.lisp", "shopping.e", Verdict.UNSAFE, "NoError"),
    ("shelf_filling_mod2.lisp", "shelf_filling.e", Verdict.UNSAFE, "NoCollision"),
    ("shelf_filling_mod1.lisp", "shelf_filling.e", Verdict.UNSAFE, "AllInAssignedRow"),
    ("shelf_filling.lisp", "shelf_filling.e", Verdict.SAFE, None),
]


def verify(plan: str, env: str, **options):
    program = load_plan(str(SUPER / plan))
    dom = load_domain(str(SUPER / env))
    binding = Binding.load(str(SUPER / "binding.toml"))
    return PlanVerifier(program, dom, binding, PlanOptions(**options)).run()


@pytest.mark.parametrize("plan,env,verdict,prop", CASES, ids=[c[0] for c in CASES])
def test_supermarket_plan(plan: str, env: str, verdict: Verdict, prop: str | None) -> None:
    result = verify(plan, env)
    assert result.verdict is verdict, result.reasons
    if verdict is Verdict.SAFE:
        assert result.counterexamples == [] and result.exploration.complete
        assert result.paths > 0
    else:
        failing = {v.property for v in result.counterexample.counterexample.violations}
        assert prop in failing


def test_shopping_demo_paths_and_plan_trace() -> None:
    # Two articles on twelve shelf sections. Split at every symbolic branch and
    # perform, the plan's behaviour depends on the section of each (arm and pose
    # by y, torso by z): 12 * 11 distinct paths. Merged, only the branches that
    # assign or perform split it: the arm (`setf`) by the sign of y, and on that
    # side whether the article is far out (a `when` going to the side grasp pose):
    # four cases per article, 4 * 4 paths.
    assert verify("shopping_demo.lisp", "shopping.e", merge=False).paths == 132
    merged = verify("shopping_demo.lisp", "shopping.e")
    assert merged.verdict is Verdict.SAFE
    assert merged.paths == 16  # the paper's count


def test_mutant_counterexample_shows_the_wrong_pose() -> None:
    result = verify("shopping_demo_mod1.lisp", "shopping.e")
    cx = result.counterexample
    assert cx is not None
    events = [e for evs in cx.actions.values() for e in evs]
    assert "Going(DetectionPose)" in events
    assert any(e.startswith("PickingUp(") for e in events)
    assert any(step.source for step in cx.path)  # decisions point at plan lines
