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
    # four cases per article, 4 * 4 paths (the paper's count). Merging those too
    # (the arm a guarded value, the side pose a padded timepoint): one path.
    assert verify("shopping_demo.lisp", "shopping.e", merge=False).paths == 132
    values_only = verify("shopping_demo.lisp", "shopping.e", merge_assignments=False)
    assert (values_only.verdict, values_only.paths) == (Verdict.SAFE, 16)
    merged = verify("shopping_demo.lisp", "shopping.e")
    assert (merged.verdict, merged.paths) == (Verdict.SAFE, 1)


def test_mutant_counterexample_shows_the_wrong_pose() -> None:
    result = verify("shopping_demo_mod1.lisp", "shopping.e")
    cx = result.counterexample
    assert cx is not None
    events = [e for evs in cx.actions.values() for e in evs]
    assert "Going(DetectionPose)" in events
    assert any(e.startswith("PickingUp(") for e in events)
    assert any(step.source for step in cx.path)  # decisions point at plan lines


def test_shelf_filling_with_four_objects_pinned(tmp_path: Path) -> None:
    """Regression: one initial state of the 4-object scaling variant. Milk must wait
    for Denkmit to leave TopLeft; the plan then places it there (the concrete run in
    tests/test_supermarket_plans.py style agrees). A concretized list of detected
    places that kept its symbolic elements once made this Unsafe."""
    scaling = SUPER / "scaling"
    env = tmp_path / "pinned.e"
    text = (scaling / "shelf_filling_4.e").read_text()
    text = text.replace("load ../supermarket.e", f"load {SUPER / 'supermarket.e'}")
    env.write_text(
        text + "HoldsAt(At(Denkmit,TopLeft),0).\nHoldsAt(At(Dove,TableB),0).\n"
        "HoldsAt(At(Heitmann,BottomFarLeft),0).\nHoldsAt(At(Milk,MiddleLeft),0).\n"
        "HoldsAt(RobotAt(DetectionPose),0).\nHoldsAt(Torso(High),0).\n"
    )
    for merge in (True, False):
        program = load_plan(str(scaling / "shelf_filling_4.lisp"))
        binding = Binding.load(str(scaling / "binding.toml"))
        result = PlanVerifier(
            program, load_domain(str(env)), binding, PlanOptions(merge=merge)
        ).run()
        assert result.verdict is Verdict.SAFE, (merge, result.reasons)
