"""CRAM constructs the real plan files use, on plans written here (no CRAM code).

Each test pins exact results: `seecer check` exit codes and messages, and for the
symbolic ones `seecer verify` verdicts against the vacuum world, with the concrete
oracle (`plan_oracle`) run on every value the external could take where it decides.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

from plan_oracle import oracle

from seecer.cli import main
from seecer.cpl.forms import Keyword
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parent.parent
ENV = ROOT / "examples" / "vacuum" / "vacuum_plan.e"

HELPERS = """
(defun clean-if-dirty ()
  (when (exe:perform (desig:a motion (type detect)))
    (exe:perform (desig:an action (type clean)))))
(defun go-left () (exe:perform (desig:an action (type left))))
(defun go-right () (exe:perform (desig:an action (type right))))
(defun clean () (exe:perform (desig:an action (type clean))))
"""


def _plan(body: str, values: list[str], extra: str = "") -> str:
    parts = body.split("@")
    text = parts[0]
    for value, rest in zip(values, parts[1:], strict=True):
        text += value + rest
    return HELPERS + extra + f"(defun main () {text})\n"


def verify(tmp_path: Path, capsys, text: str, name: str = "p") -> tuple[int, dict]:
    plan = tmp_path / f"{name}.lisp"
    plan.write_text(text, encoding="utf-8")
    code = main(["verify", str(plan), "--env", str(ENV), "--json", "--all"])
    return code, json.loads(capsys.readouterr().out)


def oracle_unsafe(tmp_path: Path, body: str, values: tuple[str, ...], extra: str = "") -> bool:
    """Whether some way of putting one of `values` at each "@" is Unsafe, run concretely."""
    runs = []
    for i, combo in enumerate(itertools.product(values, repeat=body.count("@"))):
        plan = tmp_path / f"variant-{i}.lisp"
        plan.write_text(_plan(body, list(combo), extra), encoding="utf-8")
        runs.extend(oracle(plan, ENV))
    return any(r.verdict is Verdict.UNSAFE for r in runs)


def check(tmp_path: Path, capsys, text: str, *flags: str) -> tuple[int, str]:
    plan = tmp_path / "c.lisp"
    plan.write_text(text, encoding="utf-8")
    code = main(["check", str(plan), *flags])
    captured = capsys.readouterr()
    return code, captured.out + captured.err


# ------------------------------------------------------------ arithmetic on externals

ARITH = "(go-left) (when (> (+ @ 1) 5) (clean-if-dirty)) (go-right) (clean-if-dirty)"


def test_arithmetic_on_an_external_gives_an_external_both_sides_explored(tmp_path, capsys) -> None:
    code, data = verify(tmp_path, capsys, _plan(ARITH, ["(btr:simulate)"]))
    # the oracle: 10 cleans the left room, 0 skips it (a dirty room is left)
    assert oracle_unsafe(tmp_path, ARITH, ("10",)) is False
    assert oracle_unsafe(tmp_path, ARITH, ("0",)) is True
    assert (code, data["verdict"]) == (1, "unsafe")
    steps = [str(s) for cx in data["counterexamples"] for s in cx["path"]]
    assert any("external btr:simulate via >" in s for s in steps), steps


def test_an_unsafe_action_behind_arithmetic_on_an_external_is_never_safe(tmp_path, capsys) -> None:
    # the only unsafe run is where (* x 2) is below 3: cleaning is skipped then
    body = (
        "(go-left) (let ((n (* @ 2))) (unless (< n 3) (clean-if-dirty)))"
        " (go-right) (clean-if-dirty)"
    )
    assert oracle_unsafe(tmp_path, body, ("1",)) is True
    assert oracle_unsafe(tmp_path, body, ("5",)) is False
    code, data = verify(tmp_path, capsys, _plan(body, ["(cram-tf:some-number)"]))
    assert (code, data["verdict"]) == (1, "unsafe")


def test_arithmetic_on_an_external_rests_on_its_type_so_never_safe(tmp_path, capsys) -> None:
    """`(1+ ext)` is a run-time error if the external returns no number: seecer does
    not explore that, so the plan is Unknown with that assumption as the reason, not
    Safe; bound to a value in `[externals]`, the external is seen and the plan Safe."""
    body = "(let ((n (1+ @))) (go-left) (clean-if-dirty) (go-right) (clean-if-dirty) (list n))"
    assert oracle_unsafe(tmp_path, body, ("0",)) is False
    code, data = verify(tmp_path, capsys, _plan(body, ["(btr:simulate)"]))
    assert (code, data["verdict"]) == (3, "unknown")
    assert any(
        "the value of external btr:simulate is assumed to suit 1+ (a value it rejects would"
        " be a run-time error there)" in r
        for r in data["reasons"]
    ), data["reasons"]
    binding = tmp_path / "binding.toml"
    binding.write_text('[externals]\n"btr:simulate" = "0"\n')
    plan = tmp_path / "bound.lisp"
    plan.write_text(_plan(body, ["(btr:simulate)"]), encoding="utf-8")
    code = main(["verify", str(plan), "--env", str(ENV), "--binding", str(binding), "--json"])
    assert (code, json.loads(capsys.readouterr().out)["verdict"]) == (0, "safe")
    # a predicate takes any value: no assumption
    body = "(let ((n (numberp @))) (go-left) (clean-if-dirty) (go-right) (clean-if-dirty) n)"
    code, data = verify(tmp_path, capsys, _plan(body, ["(btr:simulate)"]), "pred")
    assert (code, data["verdict"]) == (0, "safe")


# ------------------------------------------------------------ CPL fluents


def test_fluent_networks_are_read_when_their_value_is() -> None:
    from test_cpl_lang import concrete

    text = """
    (defun main ()
      (let* ((f (cpl:make-fluent :value 1))
             (sum (cpl:fl-funcall #'+ f 10))
             (small (< f 3))
             (both (cpl:fl-and small (cpl:pulsed f))))
        (let ((before (list (cpl:value sum) (cpl:value small) (cpl:value both))))
          (setf (cpl:value f) 5)
          (list before (cpl:value sum) (cpl:value small) (cpl:value both)
                (cpl:value (cpl:fl-apply #'list f '(7)))))))
    """
    assert concrete(text) == ((11, True, True), 15, None, None, (5, 7))


def test_a_wait_for_child_ends_the_pursue_where_its_fluent_is_true() -> None:
    from test_cpl_lang import concrete

    text = """
    (defun main ()
      (let ((f (cpl:make-fluent :value nil)) (log nil))
        (cpl:pursue
          (cpl:wait-for f)
          (progn (push :a log) (setf (cpl:value f) t) (push :b log)))
        (let ((g (cpl:make-fluent :value nil)) (n 0))
          (cpl:pursue
            (cpl:whenever ((cpl:fl-funcall #'null g)) (incf n) (setf (cpl:value g) 3))
            (push :c log))
          (list (reverse log) n))))
    """
    # no perform inside: the wait-for is read where the body starts (false) and where
    # it ends; the whenever fires at the start while g is NIL: once (its body sets g)
    assert concrete(text) == ((Keyword("A"), Keyword("B"), Keyword("C")), 1)


WHENEVER_UNSAFE = """
(defun main ()
  (go-left) (clean-if-dirty)
  (cpl:pursue
    (cpl:whenever ((cpl:fl-funcall #'btr:bumped cram-tf:*bumper*))
      (return-from main nil))
    (go-right))
  (clean-if-dirty))
"""
#: the same, one plan per point where the whenever may fire (or never): the oracle
WHENEVER_UNSAFE_ORDERS = [
    "(go-left) (clean-if-dirty) (return-from main nil)",
    "(go-left) (clean-if-dirty) (go-right) (return-from main nil)",
    "(go-left) (clean-if-dirty) (go-right) (clean-if-dirty)",
]
WHENEVER_SAFE = WHENEVER_UNSAFE.replace(
    "(return-from main nil))", "(go-right) (clean-if-dirty) (return-from main nil))"
)
WHENEVER_SAFE_ORDERS = [
    "(go-left) (clean-if-dirty) (go-right) (clean-if-dirty) (return-from main nil)",
    "(go-left) (clean-if-dirty) (go-right) (go-right) (clean-if-dirty) (return-from main nil)",
    "(go-left) (clean-if-dirty) (go-right) (clean-if-dirty)",
]


def _oracle_orders(tmp_path: Path, orders: list[str]) -> bool:
    runs = []
    for i, body in enumerate(orders):
        plan = tmp_path / f"order-{i}.lisp"
        plan.write_text(HELPERS + f"(defun main () {body})\n", encoding="utf-8")
        runs.extend(oracle(plan, ENV))
    return any(r.verdict is Verdict.UNSAFE for r in runs)


def test_a_whenever_over_an_external_fluent_fires_at_every_point(tmp_path, capsys) -> None:
    assert _oracle_orders(tmp_path, WHENEVER_UNSAFE_ORDERS) is True
    assert _oracle_orders(tmp_path, WHENEVER_SAFE_ORDERS) is False
    code, data = verify(tmp_path, capsys, HELPERS + WHENEVER_UNSAFE, "unsafe")
    assert (code, data["verdict"]) == (1, "unsafe")
    # it fires before go-right, or after it and before the pursue ends
    ends = {
        tuple(a for step in cx["actions"].values() for a in step)[-1]
        for cx in data["counterexamples"]
    }
    assert ends == {"Clean()", "Detect()", "Right()"}
    code, data = verify(tmp_path, capsys, HELPERS + WHENEVER_SAFE, "safe")
    assert (code, data["verdict"]) == (0, "safe")


WAIT_FOR = """
(defun main ()
  (go-left)
  (cpl:pursue
    (cpl:wait-for (cpl:fl-funcall #'btr:battery-low cram-tf:*battery*))
    (progn (clean-if-dirty) (go-right) (clean-if-dirty)))
  %s)
"""


def test_a_wait_for_on_an_external_fluent_may_end_the_pursue_anywhere(tmp_path, capsys) -> None:
    assert _oracle_orders(tmp_path, ["(go-left)", "(go-left) (clean-if-dirty)"]) is True
    code, data = verify(tmp_path, capsys, HELPERS + WAIT_FOR % "", "early")
    assert (code, data["verdict"]) == (1, "unsafe")
    # the rest of the plan cleans both rooms wherever the pursue ended: Safe
    rest = "(go-left) (clean-if-dirty) (go-right) (clean-if-dirty)"
    assert _oracle_orders(tmp_path, [f"(go-left) {rest}", f"(go-left) (go-right) {rest}"]) is False
    code, data = verify(tmp_path, capsys, HELPERS + WAIT_FOR % rest, "rest")
    assert (code, data["verdict"]) == (0, "safe")


def test_check_accepts_the_fluent_constructs_and_names_the_rest(tmp_path, capsys) -> None:
    text = (
        HELPERS
        + WHENEVER_UNSAFE
        + """
(defun watch (f)
  (let ((near (< (cpl:fl-funcall #'abs (cpl:fl-funcall #'- f 1)) 0.1)))
    (cpl:par (cpl:whenever ((cpl:pulsed near)) (return)) (clean))
    (cpl:wait-for (cpl:fl-or near (cpl:fl-not near)))))
"""
    )
    code, out = check(tmp_path, capsys, text)
    assert code == 0, out
    assert out.splitlines()[-1].startswith("supported: 6 of 6 functions expand, 0 errors")
    code, out = check(tmp_path, capsys, "(defun main (f) (cpl:fl-value-changed f))\n")
    assert code == 2
    assert (
        "c.lisp:1:17: FL-VALUE-CHANGED is not supported: it needs fluents that change"
        " while the plan runs, and seecer runs a plan sequentially"
    ) in out


# ------------------------------------------------------------ CRAM macros of unread packages

ALL_CLEAN = "(go-left) (clean-if-dirty) (go-right) (clean-if-dirty)"

RETRY = """
(defun main ()
  %s
  (handler-case
      (let ((?loc (btr:some-location)))
        (cpl:with-retry-counters ((tries 1))
          (cpl:with-failure-handling
              ((cpl:simple-plan-failure (e)
                 (common-fail:retry-with-loc-designator-solutions ?loc tries
                     (:error-object-or-string e :warning-namespace (demo nav)
                      :reset-designators (list ?loc) %s)
                   %s)))
            (cpl:fail "unreachable"))))
    (common-fail:environment-unreachable () %s)
    (cpl:plan-failure () nil)))
"""


def _retry(body: str, rethrow: str = "", handler: str = "nil") -> str:
    return HELPERS + RETRY % (ALL_CLEAN, rethrow, body, handler)


def test_a_retry_macro_runs_its_body_zero_or_more_times(tmp_path, capsys) -> None:
    # the oracle: the body once (one retry counter), or never
    assert _oracle_orders(tmp_path, [ALL_CLEAN, f"{ALL_CLEAN} (clean)"]) is True
    assert _oracle_orders(tmp_path, [ALL_CLEAN, f"{ALL_CLEAN} (clean-if-dirty)"]) is False
    code, data = verify(tmp_path, capsys, _retry("(clean)"), "unsafe")
    assert (code, data["verdict"]) == (1, "unsafe")
    cleans = {
        sum(a == "Clean()" for step in cx["actions"].values() for a in step)
        for cx in data["counterexamples"]
        if [v["property"] for v in cx["violations"]] == ["NoCleanWhenClean"]
    }
    assert cleans == {1, 2, 3}  # the retry body's clean after 0, 1 or 2 of its own
    code, data = verify(tmp_path, capsys, _retry("(clean-if-dirty)"), "safe")
    assert (code, data["verdict"]) == (0, "safe")


def test_a_retry_macro_rethrows_the_failure_it_is_given(tmp_path, capsys) -> None:
    rethrow = ":rethrow-failure 'common-fail:environment-unreachable"
    code, data = verify(tmp_path, capsys, _retry("nil", rethrow, "(clean)"), "rethrow")
    assert (code, data["verdict"]) == (1, "unsafe")  # only the rethrown failure cleans
    code, data = verify(tmp_path, capsys, _retry("nil", "", "(clean)"), "no-rethrow")
    assert (code, data["verdict"]) == (0, "safe")


PROJECTED = """
(defun main ()
  %s
  (let ((?a nil) (?seen nil))
    (proj-reasoning:with-projected-task-tree (?a) 3
        #'proj-reasoning:pick-best-parameters-by-distance
      (when ?a (clean))
      (setf ?seen t))
    (when ?seen %s)))
"""


def test_with_projected_task_tree_runs_its_body_with_picked_parameters(tmp_path, capsys) -> None:
    # projected: ?a stays NIL; otherwise it is the picked parameter (an external value)
    code, data = verify(tmp_path, capsys, HELPERS + PROJECTED % (ALL_CLEAN, "nil"), "picked")
    assert (code, data["verdict"]) == (1, "unsafe")
    steps = [str(s) for cx in data["counterexamples"] for s in cx["path"]]
    assert any("external proj-reasoning:pick-best-parameters-by-distance" in s for s in steps)
    # the body always runs (for real) once: code after it sees what it set
    text = (HELPERS + PROJECTED % (ALL_CLEAN, "(clean)")).replace("(when ?a (clean))", "")
    code, data = verify(tmp_path, capsys, text, "after")
    assert (code, data["verdict"]) == (1, "unsafe")
    text = (HELPERS + PROJECTED % (ALL_CLEAN, "nil")).replace("(when ?a (clean))", "")
    code, data = verify(tmp_path, capsys, text, "nothing")
    assert (code, data["verdict"]) == (0, "safe")


def test_check_expands_the_cram_macros_and_refuses_unknown_ones(tmp_path, capsys) -> None:
    projected = (PROJECTED % ("nil", "nil")).replace("(defun main ()", "(defun projected ()")
    code, out = check(tmp_path, capsys, _retry("(clean)") + projected)
    assert code == 0, out
    assert out.splitlines()[-1] == (
        "supported: 6 of 6 functions expand, 0 errors, 0 warnings, 7 externals"
    )
    assert "external function common-fail:next-different-location-solution" in out
    assert "external function desig:reset" in out
    code, out = check(tmp_path, capsys, "(defun main () (proj-reasoning:with-other (x) (f)))\n")
    assert code == 2
    assert "c.lisp:1:16: unsupported form PROJ-REASONING:WITH-OTHER: an unknown macro" in out


def test_setting_part_of_a_list_a_function_returned_cuts_the_path(tmp_path, capsys) -> None:
    body = (
        "(let ((props (list (list :arm :left)))) (go-left) "
        "(setf (cadr (find :arm props :key #'car)) :right) (clean-if-dirty))"
    )
    code, out = check(tmp_path, capsys, HELPERS + f"(defun main () {body})\n")
    assert code == 0, out
    code, data = verify(tmp_path, capsys, HELPERS + f"(defun main () {body})\n")
    assert (code, data["verdict"]) == (3, "unknown")
    assert data["reasons"] == [
        f"1 path cut at {tmp_path / 'p.lisp'}:8:78: setting a part of a list a function"
        " returned (it may be shared) is not modelled"
    ]


# ------------------------------------------------------------ CLOS method qualifiers

TIDY = """
(defclass robot () ())
(defgeneric tidy (r))
(defmethod tidy ((r robot)) (clean-if-dirty))
%s
(defun main () (go-left) (tidy (make-instance 'robot)) (go-right) (clean-if-dirty))
"""


def test_a_before_method_that_performs_is_counted(tmp_path, capsys) -> None:
    orders = ["(go-left) (clean) (clean-if-dirty) (go-right) (clean-if-dirty)"]
    assert _oracle_orders(tmp_path, orders) is True
    before = "(defmethod tidy :before ((r robot)) (clean))"
    code, data = verify(tmp_path, capsys, HELPERS + TIDY % before, "before")
    assert (code, data["verdict"]) == (1, "unsafe")
    assert {
        tuple(a for step in cx["actions"].values() for a in step)[:2]
        for cx in data["counterexamples"]
    } == {("Left()", "Clean()")}
    code, data = verify(tmp_path, capsys, HELPERS + TIDY % "", "plain")
    assert (code, data["verdict"]) == (0, "safe")
    # an :after method that cleans again after the primary cleaned
    after = "(defmethod tidy :after ((r robot)) (clean))"
    code, data = verify(tmp_path, capsys, HELPERS + TIDY % after, "after")
    assert (code, data["verdict"]) == (1, "unsafe")
    # an :around method that does not call the next method skips the cleaning
    around = "(defmethod tidy :around ((r robot)) nil)"
    code, data = verify(tmp_path, capsys, HELPERS + TIDY % around, "around")
    assert (code, data["verdict"]) == (1, "unsafe")
    assert all(
        [v["property"] for v in cx["violations"]] == ["AllClean"] for cx in data["counterexamples"]
    )


def test_a_qualified_method_on_a_generic_of_an_unread_file_still_runs(tmp_path, capsys) -> None:
    # the generic's primary methods are elsewhere: an external; the :before here runs
    text = HELPERS + (
        "(defmethod cram-tf:prepare :before (x) (declare (ignore x)) (clean))\n"
        "(defun main () (go-left) (cram-tf:prepare 1) (clean-if-dirty)"
        " (go-right) (clean-if-dirty))\n"
    )
    code, out = check(tmp_path, capsys, text)
    assert code == 0, out
    assert "c.lisp:8:1: note: external function prepare%primary" in out
    code, data = verify(tmp_path, capsys, text)
    assert (code, data["verdict"]) == (1, "unsafe")


COMBINATION = """
(defvar *log* nil)
(defclass animal () ())
(defclass dog (animal) ())
(defgeneric speak (x))
(defmethod speak ((x animal)) (push :an *log*) :a)
(defmethod speak ((x dog)) (push :dg *log*) (list :d (call-next-method)))
(defmethod speak :before ((x animal)) (push :ba *log*))
(defmethod speak :before ((x dog)) (push :bd *log*))
(defmethod speak :after ((x animal)) (push :fa *log*))
(defmethod speak :after ((x dog)) (push :fd *log*))
(defmethod speak :around ((x dog))
  (push :rd *log*) (list :around (next-method-p) (call-next-method)))
(defmethod speak :around ((x animal)) (push :ra *log*) (call-next-method))
(defun main ()
  (format t "~a~%" (speak (make-instance 'dog)))
  (format t "~a~%" (reverse *log*))
  (setf *log* nil)
  (format t "~a ~a~%" (speak (make-instance 'animal)) (reverse *log*)))
"""

HANDLERS_AND_SLOTS = """
(defclass pt () ((x :initarg :x :accessor pt-x) (y :initarg :y)))
(defvar *log* nil)
(defun risky (n) (when (> n 1) (error "too big ~a" n)) n)
(defun main ()
  (let ((p (make-instance 'pt :x 1 :y 2)))
    (with-slots (x (why y)) p
      (setf x (+ x why))
      (incf why 10)
      (format t "~a ~a~%" x why))
    (with-accessors ((px pt-x)) p
      (setf px (* px 2))
      (format t "~a ~a ~a~%" px (slot-value p 'y) '(x why)))
    (format t "~a~%"
      (block done
        (handler-bind ((error (lambda (c) (declare (ignore c)) (push :first *log*)))
                       (simple-error
                         (lambda (c) (declare (ignore c)) (push :second *log*)
                           (return-from done :caught))))
          (risky 1)
          (risky 5))))
    (format t "~a~%"
      (handler-case
          (handler-bind ((error (lambda (c) (declare (ignore c)) (push :declined *log*))))
            (risky 7))
        (error (e) (format nil "outer: ~a" e))))
    (format t "~a~%" (reverse *log*))))
"""


def test_method_combination_handler_bind_and_with_slots_print_as_in_sbcl(tmp_path) -> None:
    import shutil

    import pytest

    if shutil.which("sbcl") is None:
        pytest.skip("sbcl is not installed (apt-get install sbcl)")
    from test_sbcl_oracle import same

    same(COMBINATION, tmp_path)
    same(HANDLERS_AND_SLOTS, tmp_path)


def test_with_slots_refuses_a_slot_variable_bound_again(tmp_path, capsys) -> None:
    text = "(defun main (p)\n  (with-slots (x) p (let ((x 1)) x)))\n"
    code, out = check(tmp_path, capsys, text)
    assert code == 2
    assert "c.lisp:2:21: WITH-SLOTS: its variable X is bound again inside (not supported)" in out


def test_an_unknown_external_macro_runs_its_code_arguments_once_and_says_so(
    tmp_path, capsys
) -> None:
    text = (
        "(defun main ()\n"
        '  (common-fail:some-retry ?x 3 (:error-object-or-string "e" :warning-namespace (d))\n'
        "    (exe:perform (desig:an action (type clean)))))\n"
    )
    code, out = check(tmp_path, capsys, text)
    assert code == 0, out
    assert (
        "c.lisp:2:3: warning: COMMON-FAIL:SOME-RETRY is defined in no file read and is given"
        ' (:ERROR-OBJECT-OR-STRING "e" :WARNING..., which is not a form: taken for an'
        " external macro whose other arguments run once, in order"
    ) in out
    assert out.splitlines()[-1] == (
        "supported: 1 of 1 functions expand, 0 errors, 1 warning, 2 externals"
    )
    # its perform is not dropped
    plan = HELPERS + text.replace("(defun main ()\n", f"(defun main ()\n  {ALL_CLEAN}\n")
    code, data = verify(tmp_path, capsys, plan)
    assert (code, data["verdict"]) == (1, "unsafe")
    assert {v["property"] for cx in data["counterexamples"] for v in cx["violations"]} == {
        "NoCleanWhenClean"
    }
    # a known function given such a list is still an error
    code, out = check(tmp_path, capsys, "(defun main () (list (:a 1)))\n")
    assert code == 2 and "illegal function call (:A 1)" in out
    # (without the macro the same plan is Safe: the unsafe clean is the macro's)
    code, data = verify(tmp_path, capsys, HELPERS + f"(defun main () {ALL_CLEAN})\n", "safe")
    assert (code, data["verdict"]) == (0, "safe")


def test_fluent_operators_as_a_package_using_cpl_writes_them(tmp_path) -> None:
    from seecer.cpl.interp import run
    from seecer.cpl.load import load_plan_files

    plan = tmp_path / "unq.lisp"
    plan.write_text(
        "(defpackage :tut (:use :cpl))\n(in-package :tut)\n"
        "(defun main ()\n"
        "  (let* ((f (make-fluent :value 2)) (g (fl-and (< f 3) (fl+ f 1)))\n"
        "         (h (fl-not (fl-eql f 2))))\n"
        "    (list (value g) (value h) (value (fl-pulsed f)) (value (fl-or nil (* f 2))))))\n",
        encoding="utf-8",
    )
    loaded = load_plan_files([plan])
    assert (loaded.errors, loaded.externals) == ([], [])

    class NoWorld:
        def perform(self, designator: dict) -> None:
            raise AssertionError("no perform")

    assert run(loaded.program, "MAIN", [], NoWorld()).result == (3, None, 2, 4)


def test_a_pursue_of_several_children_says_the_others_are_not_explored(tmp_path, capsys) -> None:
    text = HELPERS + "(defun main () (cpl:pursue (go-left) (clean)) (cpl:pursue (go-right)))\n"
    code, out = check(tmp_path, capsys, text)
    assert code == 0, out
    assert [line for line in out.splitlines() if "warning:" in line] == [
        f"{tmp_path / 'c.lisp'}:8:16: warning: PURSUE with 2 children that are not whenever /"
        " wait-for: seecer runs the first only (it finishes first when run sequentially);"
        " what the others do is not explored"
    ]


def test_a_par_waits_for_its_wait_for_child_and_never_ends_with_a_whenever() -> None:
    from test_cpl_lang import concrete, err

    from seecer.cpl.errors import NotModelled

    # a par runs its children in turn: the wait-for after the child that sets the fluent
    text = """
    (defun main ()
      (let ((f (cpl:make-fluent :value nil)) (log nil))
        (cpl:par (progn (push :a log) (setf (cpl:value f) t)) (cpl:wait-for f))
        (push :b log)
        (reverse log)))
    """
    assert concrete(text) == (Keyword("A"), Keyword("B"))
    e = err("(defun main ()\n  (cpl:par (cpl:whenever (nil) 1) (list 1)))")
    assert isinstance(e, NotModelled) and e.message == (
        "PAR never returns: the run would wait here forever"
    )


def test_a_designator_with_many_when_clauses_splices_each_where_true(tmp_path, capsys) -> None:
    from test_cpl_lang import concrete

    from seecer.cpl.values import DesignatorValue

    whens = " ".join(f"(desig:when (oddp ?n{i}) (k{i} {i}))" for i in range(6))
    text = f"""
    (defun main (?n0 ?n1 ?n2 ?n3 ?n4 ?n5)
      (desig:an action (type go) {whens} (last-one t)))
    """
    value = concrete(text, 1, 2, 3, 4, 5, 6)
    assert isinstance(value, DesignatorValue)
    assert value.props == (
        ("TYPE", Keyword("GO")),
        ("K0", 0),
        ("K2", 2),
        ("K4", 4),
        ("LAST-ONE", True),
    )
    # symbolically: a test on a perform's result splits as with fewer clauses
    clauses = " ".join(f"(desig:when ?d (side{i} left))" for i in range(5))
    body = (
        "(go-left) (let ((?d (exe:perform (desig:a motion (type detect)))))"
        f" (exe:perform (desig:an action (type clean) {clauses})))"
        " (go-right) (clean-if-dirty)"
    )
    code, data = verify(tmp_path, capsys, HELPERS + f"(defun main () {body})\n")
    assert (code, data["verdict"]) == (1, "unsafe")  # it cleans a clean left room too
    code, out = check(tmp_path, capsys, HELPERS + f"(defun main () {body})\n")
    assert code == 0, out


def test_with_projected_robot_runs_its_body(tmp_path, capsys) -> None:
    text = HELPERS + f"(defun main () (urdf-proj:with-projected-robot {ALL_CLEAN} (clean)))\n"
    code, out = check(tmp_path, capsys, text)
    assert code == 0, out
    code, data = verify(tmp_path, capsys, text)
    assert (code, data["verdict"]) == (1, "unsafe")  # its last clean cleans a clean room


def test_a_fact_group_inside_a_function_is_a_declaration(tmp_path, capsys) -> None:
    text = (
        "(defun setup ()\n  (prolog:def-fact-group meta (costmap:size)\n"
        "    (prolog:<- (costmap:size 12 12)))\n  (prolog:prolog '(costmap:size ?w ?h)))\n"
    )
    code, out = check(tmp_path, capsys, text)
    assert code == 0, out
    assert out.splitlines()[-1] == (
        "supported: 1 of 1 functions expand, 0 errors, 0 warnings, 1 external"
    )


LET_OVER_GLOBALS = """
(let ((y -0.5) (names '(a b)))
  (defparameter *poses* `((0 ,y) (1 ,(+ y 0.75))) "shelf poses")
  (defvar *names* (reverse names)))
(defun main () (format t "~a ~a~%" *poses* *names*))
"""


def test_a_top_level_let_around_globals_prints_as_in_sbcl(tmp_path, capsys) -> None:
    import shutil

    import pytest

    if shutil.which("sbcl") is None:
        pytest.skip("sbcl is not installed (apt-get install sbcl)")
    from test_sbcl_oracle import same

    same(LET_OVER_GLOBALS, tmp_path)
    # a binding that is not a literal stays a located error (it would run once per global)
    code, out = check(tmp_path, capsys, "(let ((y (btr:f))) (defparameter *p* y))\n")
    assert code == 2 and "c.lisp:1:1: unsupported top-level form (LET ((Y (BTR:F)))" in out


def test_a_plan_resting_on_an_assumed_external_macro_is_never_safe(tmp_path, capsys) -> None:
    """An external taken for a macro runs its code arguments once here; the real macro
    may run them another number of times, so a run through it proves nothing Safe:
    the verdict is Unknown with the assumption as its reason (Unsafe stays Unsafe)."""
    text = (
        HELPERS
        + "(defun main ()\n"
        + f"  {ALL_CLEAN}\n"
        + '  (common-fail:some-retry ?x 3 (:error-object-or-string "e")\n'
        + "    (go-left)))\n"
    )
    code, data = verify(tmp_path, capsys, text)
    assert (code, data["verdict"]) == (3, "unknown")
    assert any(
        "COMMON-FAIL:SOME-RETRY was taken for a macro of an unread file whose other"
        " arguments run once, in order (they may run another number of times)" in r
        for r in data["reasons"]
    ), data["reasons"]
    # a plan that never calls it stays Safe
    text = HELPERS + "(defun other () (common-fail:some-retry ?x 3 (:e 1) (go-left)))\n"
    code, data = verify(tmp_path, capsys, text + f"(defun main () {ALL_CLEAN})\n", "never")
    assert (code, data["verdict"]) == (0, "safe")


def test_a_pursue_whose_other_children_are_not_explored_is_never_safe(tmp_path, capsys) -> None:
    """Only a pursue's first child runs; what the others would do is unseen, so a run
    through one with several children cannot give Safe (a single child can)."""
    code, data = verify(
        tmp_path, capsys, HELPERS + f"(defun main () (cpl:pursue (progn {ALL_CLEAN}) (clean)))\n"
    )
    assert (code, data["verdict"]) == (3, "unknown")
    assert any(
        "a pursue of 2 children ran its first only; what the others do is not explored" in r
        for r in data["reasons"]
    ), data["reasons"]
    code, data = verify(
        tmp_path, capsys, HELPERS + f"(defun main () (cpl:pursue (progn {ALL_CLEAN})))\n", "one"
    )
    assert (code, data["verdict"]) == (0, "safe")
