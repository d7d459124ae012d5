"""The merge heuristic (`seecer.symex.hot`): a branch whose sides write a variable
the plan decides on later is not merged. It changes no verdict (a branch that is
not merged splits, as without merging): the merged-vs-split tests run both with
it (the default) and without it (`--merge-assignments`)."""

from __future__ import annotations

from pathlib import Path

from seecer.dec.reasoner import load_domain
from seecer.symex.engine import merge_count
from seecer.symex.hot import hot_names
from seecer.verify.binding import Binding
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan

ROOT = Path(__file__).resolve().parents[1]
SUPER = ROOT / "examples" / "supermarket"


def _hot(tmp_path: Path, text: str) -> frozenset[str]:
    plan = tmp_path / "p.lisp"
    plan.write_text(text)
    return hot_names(load_plan(str(plan)))


def test_flows_into_a_test(tmp_path: Path) -> None:
    hot = _hot(
        tmp_path,
        "(defun pick (x) (if x 1 2))\n"
        "(defun first-of (l) (car l))\n"
        "(defun main (a b c d e)\n"
        "  (let ((via-let a) (via-setf nil) (only-value b))\n"
        "    (setf via-setf c)\n"
        "    (when via-let (print 1))\n"
        "    (loop while via-setf do (setf via-setf nil))\n"
        "    (pick d)\n"  # an argument whose parameter is tested
        "    (if (first-of (list e)) 1 2)\n"  # through what a function returns
        "    (exe:perform (desig:an action (type go) (place only-value)))))\n",
    )
    assert {"A", "VIA-LET", "C", "VIA-SETF", "D", "X", "E", "L"} <= hot
    assert "B" not in hot and "ONLY-VALUE" not in hot


def test_the_supermarket_plans(tmp_path: Path) -> None:
    shopping = hot_names(load_plan(str(SUPER / "shopping_demo.lisp")))
    assert "DETECTED" in shopping  # a dolist walks it
    assert "?GRASPING-ARM" not in shopping  # it only reaches designators
    shelf = hot_names(load_plan(str(SUPER / "shelf_filling.lisp")))
    assert {"TODO", "OCCUPIED"} <= shelf  # `while todo`, free-section's tests


def _run(plan: str, env: str, **options) -> tuple:
    verifier = PlanVerifier(
        load_plan(str(SUPER / plan)),
        load_domain(str(SUPER / env)),
        Binding.load(str(SUPER / "binding.toml")),
        PlanOptions(**options),
    )
    r = verifier.run()
    failing = {v.property for cx in r.counterexamples for v in cx.counterexample.violations}
    return r.verdict, failing, r.paths, merge_count(verifier._native_cache)


def test_the_heuristic_keeps_the_answer() -> None:
    """Modified Shelf Filling 2: without the heuristic the branches that write
    `todo` are merged too (a different search tree); the verdict and the failing
    properties are the same either way, and the verdict is the split one."""
    env = "shelf_filling.e"
    with_h = _run("shelf_filling_mod2.lisp", env)
    without = _run("shelf_filling_mod2.lisp", env, merge_all=True)
    split = _run("shelf_filling_mod2.lisp", env, first=True, merge=False)
    assert with_h[:2] == without[:2]
    assert with_h[1] == {"NoCollision", "NoError"}
    assert with_h[0] == split[0]
    assert (with_h[2], with_h[3]) != (without[2], without[3])
