"""`seecer verify` on the vacuum plans: exact verdicts, paths, counterexamples, and the
differential oracle (concrete runs from every initial state) agreeing."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from plan_oracle import oracle

from seecer.cli import main
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"
ENV = VAC / "vacuum_plan.e"

PLANS = {
    "vacuum.lisp": ("safe", 1, None),  # 4 split (the paper's count): merged, one
    "vacuum_mutant_blind.lisp": ("unsafe", None, "NoCleanWhenClean"),
    "vacuum_mutant_inverted.lisp": ("unsafe", None, None),
    "vacuum_mutant_no_second_clean.lisp": ("unsafe", None, "AllClean"),
}


def verify_json(capsys, *args: str) -> tuple[int, dict]:
    code = main(["verify", *args, "--json"])
    return code, json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_vacuum_plans(capsys, plan: str) -> None:
    verdict, paths, prop = PLANS[plan]
    code, data = verify_json(capsys, str(VAC / plan), "--env", str(ENV))
    assert data["verdict"] == verdict
    assert code == {"safe": 0, "unsafe": 1}[verdict]
    if paths is not None:
        assert data["paths"] == paths
    if verdict == "safe":
        assert data["counterexample"] is None
    else:
        cx = data["counterexample"]
        assert cx is not None
        names = {v["property"] for v in cx["violations"]}
        if prop is not None:
            assert prop in names


def test_blind_cleaning_counterexample_contents(capsys) -> None:
    code, data = verify_json(
        capsys,
        str(VAC / "vacuum_mutant_blind.lisp"),
        "--env",
        str(ENV),
        "--only",
        "NoCleanWhenClean",
    )
    assert code == 1
    cx = data["counterexample"]
    (v,) = cx["violations"]
    assert v["property"] == "NoCleanWhenClean" and v["time"] == 1 and v["instance"]["room"] == 1
    assert "Dirty(1)" not in cx["initial_state"]
    assert cx["actions"] == {"0": ["Left()"], "1": ["Clean()"]}


def test_all_collects_every_failing_path(capsys) -> None:
    code, data = verify_json(
        capsys, str(VAC / "vacuum_mutant_inverted.lisp"), "--env", str(ENV), "--all"
    )
    assert code == 1
    props = {v["property"] for cx in data["counterexamples"] for v in cx["violations"]}
    assert props == {"AllClean", "NoCleanWhenClean"}
    # Each path ends at its first violation: (dirty, dirty) leaves both rooms dirty;
    # (dirty, clean) and (clean, -) clean a clean room.
    assert len(data["counterexamples"]) == 3


def test_only_goal_on_the_safe_plan(capsys) -> None:
    code, data = verify_json(
        capsys, str(VAC / "vacuum.lisp"), "--env", str(ENV), "--only", "AllClean"
    )
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 1)
    # Without merging the branches that perform (`unless` dirty: clean): the
    # paper's four paths, one per initial dirt.
    code, data = verify_json(
        capsys,
        str(VAC / "vacuum.lisp"),
        "--env",
        str(ENV),
        "--only",
        "AllClean",
        "--no-merge-assignments",
    )
    assert (code, data["verdict"], data["paths"]) == (0, "safe", 4)


def test_limits_give_unknown_never_safe(capsys) -> None:
    code, data = verify_json(
        capsys,
        str(VAC / "vacuum.lisp"),
        "--env",
        str(ENV),
        "--max-paths",
        "2",
        "--no-merge-assignments",
    )
    assert (code, data["verdict"]) == (3, "unknown")
    assert any("path limit" in r for r in data["reasons"])
    code, data = verify_json(
        capsys, str(VAC / "vacuum.lisp"), "--env", str(ENV), "--max-depth", "3"
    )
    assert (code, data["verdict"]) == (3, "unknown")


@pytest.mark.parametrize("plan", sorted(PLANS))
def test_differential_oracle_agrees(capsys, plan: str) -> None:
    runs = oracle(VAC / plan, ENV)
    concrete_unsafe = any(r.verdict is Verdict.UNSAFE for r in runs)
    code, data = verify_json(capsys, str(VAC / plan), "--env", str(ENV))
    assert (data["verdict"] == "unsafe") == concrete_unsafe
    if concrete_unsafe:
        # The symbolic counterexample's initial state really fails concretely.
        cx = data["counterexample"]
        init = frozenset(cx["initial_state"])
        failing = [r for r in runs if r.initial == init]
        assert failing and failing[0].verdict is Verdict.UNSAFE
        assert {v["property"] for v in cx["violations"]} <= set(failing[0].failing)


def test_bad_inputs_are_located(tmp_path: Path, capsys) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text("(defun main ()\n  (exe:perform (desig:an action (type fly))))\n")
    assert main(["verify", str(plan), "--env", str(ENV)]) == 2
    err = capsys.readouterr().err
    assert "p.lisp:2:3" in err and "Fly" in err
    # a function defined nowhere is an external (a note); with --strict an error
    plan.write_text("(defun main ()\n  (frobnicate 1))\n")
    assert main(["verify", str(plan), "--env", str(ENV)]) == 1  # it cleans nothing
    assert "p.lisp:2:3: note: external function frobnicate" in capsys.readouterr().err
    assert main(["verify", str(plan), "--env", str(ENV), "--strict"]) == 2
    assert "p.lisp:2:3: external function FROBNICATE (--strict)" in capsys.readouterr().err
    plan.write_text("(defun main ()\n  (print x))\n")
    assert main(["verify", str(plan), "--env", str(ENV), "--strict"]) == 2
    assert "p.lisp:2:10" in capsys.readouterr().err
    plan.write_text("(defun main (\n")
    assert main(["verify", str(plan), "--env", str(ENV)]) == 2
    assert "p.lisp:1:" in capsys.readouterr().err


def test_inconsistent_environment_is_reported_never_safe(tmp_path: Path, capsys) -> None:
    env = tmp_path / "broken.e"
    env.write_text(
        f"load {ENV}\n"
        "[time] Happens(Clean,time) -> HoldsAt(Dirty(1),time+1) & !HoldsAt(Dirty(1),time+1).\n"
    )
    code = main(["verify", str(VAC / "vacuum_mutant_blind.lisp"), "--env", str(env)])
    err = capsys.readouterr().err
    assert code == 2
    assert "contradicts the plan's actions at timepoint 1" in err
    assert "broken.e:2:1" in err


# ---------------------------------------------------------------- several processes

SUPER = ROOT / "examples" / "supermarket"


def _run(plan: Path, env: Path, **opts):
    from seecer.dec.reasoner import load_domain
    from seecer.verify.binding import Binding
    from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan

    binding = env.parent / "binding.toml"
    verifier = PlanVerifier(
        load_plan(str(plan)),
        load_domain(str(env)),
        Binding.load(str(binding) if binding.exists() else None),
        PlanOptions(**opts),
        domain_path=str(env),
    )
    return verifier.run()


def _answer(result) -> tuple:
    """What --jobs must not change: verdict, paths and how each ended, and the path
    of each counterexample. (Its model may differ where the path leaves it open,
    and with it the events a symbolic perform took and the instances it breaks.)"""
    cxs = [[p.what for p in cx.path] for cx in result.counterexamples]
    ends = [r.end for r in result.exploration.records]
    return result.verdict, result.paths, ends, cxs, result.exploration.complete


@pytest.mark.parametrize("plan", sorted(PLANS))
@pytest.mark.parametrize("collect_all", [False, True])
def test_jobs_give_the_sequential_answer(plan: str, collect_all: bool) -> None:
    one = _run(VAC / plan, ENV, all=collect_all)
    for split_at in (0, 1, 2):
        two = _run(VAC / plan, ENV, all=collect_all, jobs=2, split_at=split_at)
        assert _answer(two) == _answer(one), split_at


def test_jobs_on_a_supermarket_mutant() -> None:
    plan, env = SUPER / "shelf_filling_mod2.lisp", SUPER / "shelf_filling.e"
    one = _run(plan, env)
    two = _run(plan, env, jobs=2, split_at=2)
    assert one.verdict is Verdict.UNSAFE
    assert _answer(two) == _answer(one)


def test_choice_values_the_environment_leaves_open(tmp_path: Path, capsys) -> None:
    """ReturnVal(place) unconstrained: models with no value (or several) must not
    hide a value that some model takes (here C, which breaks NeverC)."""
    env = tmp_path / "look.e"
    env.write_text(
        "load foundations/Root.e\nload foundations/EC.e\n"
        "sort place\nplace A, B, C\nevent Look\nevent Go(place)\n"
        "fluent ReturnVal(place)\nfluent At(place)\n"
        "[place,time] Initiates(Go(place),At(place),time).\n"
        "safety NeverC: [time] !HoldsAt(At(C),time).\n!HoldsAt(At(C),0).\n"
    )
    plan = tmp_path / "look.lisp"
    plan.write_text(
        "(defun main ()\n"
        "  (let ((?p (exe:perform (desig:a motion (type look)))))\n"
        "    (exe:perform (desig:an action (type go) (place ?p)))))\n"
    )
    code, data = verify_json(capsys, str(plan), "--env", str(env), "--all")
    assert code == 1
    assert [cx["actions"] for cx in data["counterexamples"]] == [{"0": ["Look()"], "1": ["Go(C)"]}]
    assert data["paths"] == 3  # Go(A), Go(B), Go(C)
