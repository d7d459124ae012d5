"""A counterexample names the branches and performs its path merged, with the side
that holds in its model (the HTML report shows them; issue 15)."""

from __future__ import annotations

from pathlib import Path

from test_merge import _look

from seecer.dec.reasoner import load_domain
from seecer.verify.binding import Binding
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan


def _counterexample(plan: Path, env: Path):
    v = PlanVerifier(load_plan(str(plan)), load_domain(str(env)), Binding(), PlanOptions())
    result = v.run()
    assert result.verdict.label == "unsafe"
    return result, result.counterexamples[0]


def test_merged_branch_and_perform_name_the_side_the_model_took(tmp_path: Path) -> None:
    plan, env = _look(tmp_path, "safety NeverB: [time] !HoldsAt(At(B),time).\n")
    result, cx = _counterexample(plan, env)
    assert result.paths == 1  # one merged path stands for three
    assert [(m.kind, m.line, m.column) for m in cx.merged] == [("branch", 1, 19), ("perform", 4, 5)]
    branch, perform = cx.merged
    assert cx.actions[1] == ["Go(B)"]
    assert "PLACE :B" in perform.taken.upper() and perform.time == 1
    # the look returned A (then: target gives B) or B (else: B itself): the model says which
    looked = cx.counterexample.model.values
    returned_a = looked.get(("HoldsAt", (("ReturnVal", "A"), 1))) is True
    assert branch.taken == ("then" if returned_a else "else")


def test_the_html_report_shows_the_merged_steps(tmp_path: Path) -> None:
    import re

    import seecer

    plan, env = _look(tmp_path, "safety NeverB: [time] !HoldsAt(At(B),time).\n")
    page = seecer.verify_plan(plan, env).to_html()
    items = re.findall(
        r'<li class="merged-(\w+)">merged \w+ at <a [^>]*><code>([^<]*)</code>', page
    )
    assert items == [("branch", f"{plan}:1:19"), ("perform", f"{plan}:4:5")]
