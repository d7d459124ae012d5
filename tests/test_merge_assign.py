"""Merging branches that assign variables (issue 14, item 1), each against the
search that splits (`--no-merge`).

After `(if c (setf x a) (setf x b))` the path goes on once, x holding a guarded
value (a under c, b under !c). Exact: the same verdict and the same failing
properties as the split search, on small plans (one side assigning, nested ifs,
cond/case, a side that assigns and then fails), on every example plan, and
against the concrete-execution oracle from every initial state.
"""

from __future__ import annotations

import io
import json
from contextlib import redirect_stdout
from pathlib import Path

import pytest
from plan_oracle import oracle

import seecer
from seecer.cli import main
from seecer.cpl import core as c
from seecer.dec.reasoner import load_domain
from seecer.symex import merge
from seecer.symex.engine import merge_count
from seecer.verify.binding import Binding
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
VAC = EXAMPLES / "vacuum"
VAC_ENV = VAC / "vacuum_plan.e"


def _verify(*args: str) -> tuple[int, dict]:
    out = io.StringIO()
    with redirect_stdout(out):
        code = main(["verify", *args, "--json", "--merge-assignments"])
    text = out.getvalue()
    return code, json.loads(text) if text.strip() else {}


def _failing(data: dict) -> set[str]:
    return {v["property"] for cx in data.get("counterexamples", []) for v in cx["violations"]}


def _both(plan: Path, env: Path, *flags: str) -> tuple[dict, dict]:
    """The merged and the split answer; their codes, verdicts and failing properties
    must agree (asserted here)."""
    code_m, merged = _verify(str(plan), "--env", str(env), "--all", *flags)
    code_s, split = _verify(str(plan), "--env", str(env), "--all", "--no-merge", *flags)
    assert (code_m, merged["verdict"]) == (code_s, split["verdict"])
    assert _failing(merged) == _failing(split)
    return merged, split


def _merges(plan: Path, env: Path, merge_on: bool = True) -> int:
    """The branches merged in the search (`merge_count`)."""
    options = PlanOptions(merge=merge_on, all=True, merge_assignments=True)
    program, dom = load_plan(str(plan)), load_domain(str(env))
    verifier = PlanVerifier(program, dom, Binding.load(None), options)
    verifier.run()
    return merge_count(verifier._native_cache)


# ------------------------------------------------------------ static classification


def test_mergeable_forms(tmp_path: Path) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text(
        "(defparameter *g* 1)\n"
        "(defun bump (n) (setf *g* (+ *g* n)))\n"
        "(defun loops (n) (if (> n 0) (loops (- n 1)) 0))\n"
        "(defun main (a)\n"
        "  (let ((x 0) (f (lambda () 1)))\n"
        "    (list (if a (setf x 2) 3)\n"
        "          (if a (bump 2) 3)\n"
        "          (if a (dotimes (i 3) (setf x (+ x i))) 4)\n"
        "          (if a (exe:perform (desig:an action (type left))) 4)\n"
        "          (if a (loops 3) 5)\n"
        "          (if a (funcall f) 6)\n"
        "          (if a (print x) 7)\n"
        '          (if a (cpl:fail "no") 8)\n'
        "          (if a (let ((y 1)) (setq y 2) (+ y x)) :k))))\n"
    )
    program = load_plan(str(plan))
    body = program.functions["MAIN"].body
    ifs = [e for e in _walk(body) if isinstance(e, c.If) and isinstance(e.test, c.VarRef)]
    ifs = [e for e in ifs if e.test.name.startswith("A")]
    memo: dict[int, bool] = {}
    then_ok = [merge.mergeable(e.then, program, memo) for e in ifs]
    assert then_ok == [True, True, True, False, False, False, False, False, True]


def _walk(e):
    yield e
    for v in vars(e).values() if hasattr(e, "__dict__") else ():
        if isinstance(v, tuple):
            for x in v:
                if hasattr(x, "span"):
                    yield from _walk(x)
                elif isinstance(x, tuple):
                    for y in x:
                        if hasattr(y, "span"):
                            yield from _walk(y)
        elif hasattr(v, "span") and not isinstance(v, str):
            yield from _walk(v)


# ------------------------------------------------------------ (if c (setf x a) (setf x b))

_VAC_WORLD = (VAC / "vacuum.e").read_text().split("; Properties.")[0]
_DETECT = VAC_ENV.read_text().split("load vacuum.e")[1]


def _vacuum_env(tmp_path: Path, properties: str) -> Path:
    env = tmp_path / "vac.e"
    env.write_text(_VAC_WORLD + _DETECT + properties)
    return env


ASSIGN_THEN_PERFORM = (
    "(defun main ()\n"
    "  (let ((?act nil))\n"
    "    (if (exe:perform (desig:a motion (type detect)))\n"
    "        (setf ?act '{dirty})\n"
    "        (setf ?act '{clean}))\n"
    "    (exe:perform (desig:an action (type ?act)))))\n"
)
NO_CLEAN_WHEN_CLEAN = (
    "safety NoCleanWhenClean: [room,time] Happens(Clean,time) & "
    "HoldsAt(RobotInRoom(room),time) -> HoldsAt(Dirty(room),time).\n"
)


@pytest.mark.parametrize(
    "dirty,clean,verdict",
    [("clean", "left", "safe"), ("left", "clean", "unsafe")],
    ids=["safe", "unsafe"],
)
def test_assign_in_both_sides_is_one_path(tmp_path: Path, dirty, clean, verdict) -> None:
    plan = tmp_path / "p.lisp"
    plan.write_text(ASSIGN_THEN_PERFORM.format(dirty=dirty, clean=clean))
    env = _vacuum_env(tmp_path, NO_CLEAN_WHEN_CLEAN)
    merged, split = _both(plan, env)
    assert merged["verdict"] == verdict
    assert (merged["paths"], split["paths"]) == (1, 2)
    assert _failing(merged) == ({"NoCleanWhenClean"} if verdict == "unsafe" else set())
    assert _merges(plan, env) == 1
    assert _merges(plan, env, merge_on=False) == 0


def test_an_unsafe_environment_is_still_unsafe(tmp_path: Path) -> None:
    """The same plan against a goal the merged value cannot meet on every input."""
    plan = tmp_path / "p.lisp"
    plan.write_text(ASSIGN_THEN_PERFORM.format(dirty="clean", clean="left"))
    all_clean = "goal AllClean: [room] !HoldsAt(Dirty(room),End).\n"
    env = _vacuum_env(tmp_path, NO_CLEAN_WHEN_CLEAN + all_clean)
    merged, split = _both(plan, env)
    assert (merged["verdict"], merged["paths"], split["paths"]) == ("unsafe", 1, 2)
    assert _failing(merged) == {"AllClean"}


# ------------------------------------------------------------ look: a symbolic place


def _look_env(tmp_path: Path, props: str) -> Path:
    env = tmp_path / "look.e"
    env.write_text(
        "load foundations/Root.e\nload foundations/EC.e\n"
        "sort place\nplace A, B, C\nevent Look\nevent Go(place)\n"
        "fluent ReturnVal(place)\nfluent At(place)\n"
        "[place,time] Initiates(Go(place),At(place),time).\n"
        "[time] {place} HoldsAt(ReturnVal(place),time).\n"
        "[place1,place2,time] HoldsAt(ReturnVal(place1),time) & "
        "HoldsAt(ReturnVal(place2),time) -> place1=place2.\n"
        "[place] !HoldsAt(At(place),0).\n" + props
    )
    return env


NEVER_A = "safety NeverA: [time] !HoldsAt(At(A),time).\n"


def _look_plan(tmp_path: Path, body: str, looks: int = 1) -> Path:
    plan = tmp_path / "look.lisp"
    names = ["?p", "?r"][:looks]
    lets = "".join(f"({n} (exe:perform (desig:a motion (type look))))\n" for n in names)
    plan.write_text(
        "(defun main ()\n"
        f"  (let* ({lets} (?q :b) (?n 0))\n"
        f"    {body}\n"
        "    (exe:perform (desig:an action (type go) (place ?q)))))\n"
    )
    return plan


COND = "(cond ((eq ?p :a) (setf ?q :b)) ((eq ?p :b) (setf ?q :c)) (t (setf ?q {last})))"


@pytest.mark.parametrize(
    "body,verdict,merged_paths,split_paths",
    [
        # one side assigns, the other does not
        ("(when (eq ?p :a) (setf ?q :c))", "safe", 1, 2),
        ("(when (eq ?p :c) (setf ?q :a))", "unsafe", 1, 2),
        ("(unless (eq ?p :b) (setf ?n 1) (setf ?q ?p))", "unsafe", 1, 3),
        # cond and case with several clauses, each assigning
        (COND.format(last=":b"), "safe", 1, 3),
        (COND.format(last=":a"), "unsafe", 1, 3),
        ("(case ?p (:a (setf ?q :c)) (:b (setf ?q :b)) (otherwise (setf ?q :a)))", "unsafe", 1, 3),
        # several variables, and a value read back inside the side
        (
            "(if (eq ?p :a) (progn (setf ?n 1) (setf ?q (if (= ?n 1) :c :a))) (setf ?n 2))",
            "safe",
            1,
            2,
        ),
        # a let inside a side, and a loop with a concrete bound
        (
            "(if (eq ?p :a) (let ((x :c)) (setf ?q x)) (dotimes (i 2) (setf ?n (+ ?n i))))",
            "safe",
            1,
            2,
        ),
    ],
)
def test_small_plans_merge_exactly(tmp_path, body, verdict, merged_paths, split_paths) -> None:
    plan = _look_plan(tmp_path, body)
    merged, split = _both(plan, _look_env(tmp_path, NEVER_A))
    assert (merged["verdict"], merged["paths"], split["paths"]) == (
        verdict,
        merged_paths,
        split_paths,
    )


def test_nested_ifs_on_two_values(tmp_path: Path) -> None:
    body = (
        "(if (eq ?p :a)\n"
        "        (if (eq ?r :a) (setf ?q :a) (setf ?q :c))\n"
        "        (if (eq ?r :b) (setf ?q :b) (setf ?n 3)))"
    )
    plan = _look_plan(tmp_path, body, looks=2)
    env = _look_env(tmp_path, NEVER_A)
    merged, split = _both(plan, env)
    # ReturnVal is inertial: both looks see the same place, so p = A forces r = A
    assert (merged["verdict"], merged["paths"], split["paths"]) == ("unsafe", 1, 3)
    assert _merges(plan, env) == 3  # the two inner branches and the outer one
    # the counterexample is the one input that reaches At(A): the looks saw A
    (cx,) = merged["counterexamples"]
    assert {v["property"] for v in cx["violations"]} == {"NeverA"}
    assert cx["initial_state"] == ["ReturnVal(A)"]


def test_a_closure_made_in_a_side_sees_its_own_side(tmp_path: Path) -> None:
    body = (
        "(let ((f nil))\n"
        "      (if (eq ?p :a) (progn (setf ?q :a) (setf f (lambda () ?q))) (setf ?q :c))\n"
        "      (when f (setf ?q (funcall f))))"
    )
    merged, split = _both(_look_plan(tmp_path, body), _look_env(tmp_path, NEVER_A))
    assert (merged["verdict"], _failing(merged)) == ("unsafe", {"NeverA"})


def test_a_side_that_loops_forever_splits(tmp_path: Path) -> None:
    """The step limit met while speculating is not the path's: the branch splits,
    the looping side is cut, the other side goes on (Unknown, as when split)."""
    body = "(if (eq ?p :a) (loop (setf ?n (+ ?n 1))) (setf ?q :c))"
    merged, split = _both(
        _look_plan(tmp_path, body), _look_env(tmp_path, NEVER_A), "--max-steps", "5000"
    )
    assert (merged["verdict"], merged["paths"], split["paths"]) == ("unknown", 2, 2)


def test_a_fluent_set_in_a_side_is_not_merged(tmp_path: Path) -> None:
    """`(setf (cpl:value fl) ...)` changes the fluent object in place: no undo log
    can take it back, so the branch splits (merged, the other side would see it and
    the plan would wrongly be Safe)."""
    body = (
        "(let ((fl (cpl:make-fluent :name :f :value :a)))\n"
        "      (if (eq ?p :a) (setf (cpl:value fl) :c) nil)\n"
        "      (setf ?q (cpl:value fl)))"
    )
    merged, split = _both(_look_plan(tmp_path, body), _look_env(tmp_path, NEVER_A))
    assert (merged["verdict"], _failing(merged)) == ("unsafe", {"NeverA"})


# ------------------------------------------------------------ a side that assigns, then fails


def test_a_side_that_fails_reports_the_error_where_it_happens(tmp_path: Path) -> None:
    """`(+ ?v 1)` fails exactly when the look saw B (?v is then the symbol B): the
    error is noted in the side and settled where the branch ends."""
    body = (
        "(let ((?v (if (eq ?p :a) 1 ?p)))\n"
        "      (if (eq ?p :c) (setf ?n 5) (progn (setf ?n (+ ?v 1)) (setf ?q :c))))"
    )
    plan = _look_plan(tmp_path, body)
    env = _look_env(tmp_path, NEVER_A)
    merged, split = _both(plan, env)
    assert merged["verdict"] == "unsafe"
    assert _failing(merged) == {"NoRuntimeError"}
    assert (merged["paths"], split["paths"]) == (2, 3)
    (cx,) = merged["counterexamples"]
    (violation,) = cx["violations"]
    assert violation["property"] == "NoRuntimeError"
    assert "+: not a number: :B" in violation["detail"]
    # the error's input: the look returned B, nothing else
    text = json.dumps(cx)
    assert "ReturnVal(B)" in text and "ReturnVal(A)" not in text and "ReturnVal(C)" not in text


def test_the_first_error_of_a_side_is_the_one_reported(tmp_path: Path) -> None:
    """Two failures in one side whose inputs overlap (look = C fails both `+` and
    `car`): where both could happen, only the first is raised, as the split run
    raises it; the later one is noted only where the first does not happen."""
    body = (
        "(let ((?v (if (eq ?p :a) 1 ?p)) (?w (if (eq ?p :c) 5 '(1))) (?m 0))\n"
        "      (if (eq ?p :a) (setf ?n 5) (progn (setf ?n (+ ?v 1)) (setf ?m (car ?w)))))"
    )
    merged, split = _both(_look_plan(tmp_path, body), _look_env(tmp_path, NEVER_A))

    def errors(data: dict) -> set[tuple]:
        return {
            (tuple(cx["initial_state"]), v["detail"])
            for cx in data["counterexamples"]
            for v in cx["violations"]
        }

    assert errors(merged) == errors(split)
    assert len(errors(merged)) == 2  # + on B and + on C; never CAR
    assert not any("CAR" in d for _, d in errors(merged))
    assert (merged["paths"], split["paths"]) == (3, 3)


# ------------------------------------------------------------ every example plan


def _env_for(plan: Path) -> Path:
    """The environment of an example plan (as tests/test_search_strategies.py pairs them)."""
    d, name = plan.parent, plan.stem
    if d.name == "vacuum":
        return d / "vacuum_plan.e"
    kind = "shopping" if name.startswith("shopping") else "shelf_filling"
    if d.name == "scaling":
        return d / f"{kind}_{name.rsplit('_', 1)[1]}.e"
    return d / f"{kind}.e"


# Slower than ~20 s merged and split together (measured on 2 loaded cores): skipped.
SLOW = {
    "supermarket/shelf_filling.lisp": "about 30 s per run",
    "supermarket/shelf_filling_mod1.lisp": "about 25 s per run",
    "supermarket/scaling/shelf_filling_3.lisp": "about 22 s per run",
    "supermarket/scaling/shelf_filling_4.lisp": "over 60 s per run",
    "supermarket/scaling/shelf_filling_5.lisp": "over 60 s per run",
    "supermarket/scaling/shopping_demo_3.lisp": "about 23 s split",
    "supermarket/scaling/shopping_demo_4.lisp": "over 60 s split",
    "supermarket/scaling/shopping_demo_5.lisp": "over 60 s split",
    "supermarket/scaling/shopping_demo_6.lisp": "over 60 s split",
    # larger than the above (generated by scaling/make.py): not run here
    **{f"supermarket/scaling/shopping_demo_{n}.lisp": "over 60 s split" for n in range(7, 11)},
    "supermarket/scaling/shelf_filling_6.lisp": "over 60 s per run",
}
PLANS = sorted(str(p.relative_to(EXAMPLES)) for p in EXAMPLES.rglob("*.lisp"))


@pytest.mark.parametrize("plan", PLANS)
def test_every_example_plan_merged_equals_split(plan: str) -> None:
    if plan in SLOW:
        pytest.skip(f"{plan}: {SLOW[plan]} (over ~20 s)")
    path = EXAMPLES / plan
    out = {}
    for merge_on in (True, False):
        r = seecer.verify_plan(path, _env_for(path), merge=merge_on, merge_assignments=True).result
        failing = {v.property for cx in r.counterexamples for v in cx.counterexample.violations}
        out[merge_on] = (r.verdict, failing, r.paths)
    assert out[True][:2] == out[False][:2], out
    assert out[True][2] <= out[False][2], out


# ------------------------------------------------------------ the concrete oracle

ORACLE_PLAN = (
    "(defun main ()\n"
    "  (let ((?act nil) (?then nil))\n"
    "    (exe:perform (desig:an action (type left)))\n"
    "    (if (exe:perform (desig:a motion (type detect)))\n"
    "        (setf ?act 'clean ?then 'right)\n"
    "        (setf ?act 'right))\n"
    "    (exe:perform (desig:an action (type ?act)))\n"
    "    (cond ((eq ?then 'right) (exe:perform (desig:an action (type right)))))\n"
    "    (if (exe:perform (desig:a motion (type detect)))\n"
    "        (setf ?act 'clean)\n"
    "        (setf ?act 'detect))\n"
    "    (exe:perform (desig:an action (type ?act)))))\n"
)


@pytest.mark.parametrize("prop,verdict", [("NoCleanWhenClean", "safe"), ("AllClean", "safe")])
def test_the_concrete_oracle_agrees(tmp_path: Path, prop: str, verdict: str) -> None:
    plan = tmp_path / "o.lisp"
    plan.write_text(ORACLE_PLAN)
    runs = oracle(plan, VAC_ENV, only=[prop])
    concrete_unsafe = any(r.verdict is Verdict.UNSAFE for r in runs)
    merged, split = _both(plan, VAC_ENV, "--only", prop)
    assert merged["verdict"] == verdict
    assert (merged["verdict"] == "unsafe") == concrete_unsafe
    assert merged["paths"] < split["paths"]


def test_the_concrete_oracle_agrees_on_an_unsafe_plan(tmp_path: Path) -> None:
    plan = tmp_path / "o.lisp"
    plan.write_text(ORACLE_PLAN.replace("(setf ?act 'right))", "(setf ?act 'clean))", 1))
    runs = oracle(plan, VAC_ENV)
    code, data = _verify(str(plan), "--env", str(VAC_ENV))
    assert data["verdict"] == "unsafe"
    assert any(r.verdict is Verdict.UNSAFE for r in runs)
    cx = data["counterexample"]
    init = frozenset(cx["initial_state"])
    failing = [r for r in runs if r.initial == init]
    assert failing and failing[0].verdict is Verdict.UNSAFE
    assert {v["property"] for v in cx["violations"]} <= set(failing[0].failing)
    merged, _ = _both(plan, VAC_ENV)
    assert _failing(merged) == {"NoCleanWhenClean"}
