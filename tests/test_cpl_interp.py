"""The concrete interpreter: a shopping-demo style plan, failure handling, par steps."""

from fractions import Fraction
from typing import Any

import pytest

from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.expand import expand_program
from seecer.cpl.forms import Keyword
from seecer.cpl.interp import CplFailure, run
from seecer.cpl.reader import read_text
from seecer.cpl.values import Failure, Vec3

PLAN = """
(in-package :shopping)

(defparameter *table-z* 0.75)

(defun try-detecting (articles)
  (exe:perform (desig:an action (type going) (target (desig:a location (pose detection)))))
  (let ((found nil))
    (dolist (?article articles)
      (push (exe:perform (desig:a motion (type detecting)
                                  (object (desig:an object (type ?article)))))
            found))
    found))

(defun move-object (?object ?destination &optional (?arm :right))
  (let ((?pos (desig:desig-prop-value ?object :pose)))
    (when (>= (cl-transforms:y ?pos) 0.8)
      (setf ?arm :left))
    (exe:perform (desig:an action (type picking-up) (arm ?arm) (grasp left-side)
                           (object ?object)))
    (exe:perform (desig:an action (type placing) (arm ?arm)
                           (target (desig:a location (pose ?destination)))))
    ?arm))

(defun collect-article ()
  (let ((y 0.2)
        (objects (try-detecting '(:heitmann :dove))))
    (loop for ?o in objects
          collect (move-object ?o (cl-transforms:make-3d-vector -3.1 y *table-z*))
          do (incf y 0.15))))
"""


class Shelf:
    """A world stub: detecting returns an object designator with a pose; records calls."""

    def __init__(self, ys: dict[str, Fraction]) -> None:
        self.ys = ys
        self.calls: list[dict[str, Any]] = []

    def perform(self, designator: dict[str, Any]) -> Any:
        self.calls.append(designator)
        if designator["type"] == ":DETECTING":
            kind = designator["object"]["type"]
            return {"kind": "object", "type": kind, "pose": Vec3(0, self.ys[kind], 0)}
        return True


def program(text: str):
    return expand_program(read_text(text, "plan.lisp"))


def test_shopping_plan_performs_and_result() -> None:
    world = Shelf({":HEITMANN": Fraction(9, 10), ":DOVE": Fraction(-1, 2)})
    trace = run(program(PLAN), "collect-article", [], world)
    dove = {"kind": "object", "type": ":DOVE", "pose": Vec3(0, Fraction(-1, 2), 0)}
    heit = {"kind": "object", "type": ":HEITMANN", "pose": Vec3(0, Fraction(9, 10), 0)}
    assert trace.designators == [
        {"kind": "action", "type": ":GOING", "target": {"kind": "location", "pose": ":DETECTION"}},
        {"kind": "motion", "type": ":DETECTING", "object": {"kind": "object", "type": ":HEITMANN"}},
        {"kind": "motion", "type": ":DETECTING", "object": {"kind": "object", "type": ":DOVE"}},
        # pushed, so the list comes back reversed: dove first
        {
            "kind": "action",
            "type": ":PICKING-UP",
            "arm": ":RIGHT",
            "grasp": ":LEFT-SIDE",
            "object": dove,
        },
        {
            "kind": "action",
            "type": ":PLACING",
            "arm": ":RIGHT",
            "target": {
                "kind": "location",
                "pose": Vec3(Fraction(-31, 10), Fraction(1, 5), Fraction(3, 4)),
            },
        },
        {
            "kind": "action",
            "type": ":PICKING-UP",
            "arm": ":LEFT",
            "grasp": ":LEFT-SIDE",
            "object": heit,
        },
        {
            "kind": "action",
            "type": ":PLACING",
            "arm": ":LEFT",
            "target": {
                "kind": "location",
                "pose": Vec3(Fraction(-31, 10), Fraction(7, 20), Fraction(3, 4)),
            },
        },
    ]
    assert world.calls == trace.designators
    assert [p.step for p in trace.performs] == [0, 1, 2, 3, 4, 5, 6]
    assert trace.result == (Keyword("RIGHT"), Keyword("LEFT"))
    assert trace.failure is None


def test_optional_default_and_explicit() -> None:
    p = program("(defun f (a &optional (b (* a 2)) &rest r) (list a b r))")
    assert run(p, "f", [1], Shelf({})).result == (1, 2, None)
    assert run(p, "f", [1, 5, 6, 7], Shelf({})).result == (1, 5, (6, 7))


RETRY_PLAN = """
(defun go-there ()
  (cpl:with-retry-counters ((tries 2))
    (cpl:with-failure-handling
        ((common:navigation-failure (e)
           (print e)
           (cpl:do-retry tries (cpl:retry))
           (return :gave-up)))
      (exe:perform (desig:an action (type going))))))

(defun forever ()
  (cpl:with-failure-handling ((cpl:plan-failure (e) (declare (ignore e)) (cpl:retry)))
    (exe:perform (desig:an action (type going)))))

(defun declines ()
  (cpl:with-failure-handling ((cpl:plan-failure (e) (print :seen)))
    (cpl:fail "no ~a here" 1)))
"""


class Failing:
    """Every `going` fails with a navigation failure."""

    def __init__(self) -> None:
        self.count = 0

    def perform(self, designator: dict[str, Any]) -> Any:
        self.count += 1
        raise CplFailure(Failure("NAVIGATION-FAILURE", "blocked"))


def test_failure_handling_retry_bounded_by_counter() -> None:
    world = Failing()
    trace = run(program(RETRY_PLAN), "go-there", [], world)
    assert world.count == 3  # first try + 2 retries
    assert trace.result == Keyword("GAVE-UP")
    assert trace.failure is None
    assert trace.prints == ["#<NAVIGATION-FAILURE blocked>"] * 3


def test_unbounded_retry_hits_step_limit() -> None:
    with pytest.raises(StepLimit):
        run(program(RETRY_PLAN), "forever", [], Failing(), max_steps=500)


def test_declined_failure_escapes_to_trace() -> None:
    trace = run(program(RETRY_PLAN), "declines", [], Failing())
    assert trace.prints == [":SEEN"]
    assert trace.failure == Failure("SIMPLE-PLAN-FAILURE", "no 1 here", (1,))
    assert trace.result is None


def test_par_children_share_steps() -> None:
    p = program(
        """(defun f ()
             (exe:perform (a motion (type a)))
             (cpl:par (progn (exe:perform (a motion (type b))) (exe:perform (a motion (type c))))
                      (exe:perform (a motion (type d))))
             (exe:perform (a motion (type e))))"""
    )
    trace = run(p, "f", [], Shelf({}))
    assert [(p.designator["type"], p.step) for p in trace.performs] == [
        (":A", 0),
        (":B", 1),
        (":C", 2),
        (":D", 1),
        (":E", 3),
    ]


def test_try_in_order_and_seq() -> None:
    p = program(
        """(defun f ()
             (cpl:try-in-order (cpl:fail 'first-failed) (cpl:seq 1 2) 3))
           (defun g () (cpl:try-in-order (cpl:fail) (cpl:fail 'x)))"""
    )
    assert run(p, "f", [], Shelf({})).result == 2
    failure = run(p, "g", [], Shelf({})).failure
    assert failure is not None and failure.type == "COMPOSITE-FAILURE"
    assert [f.type for f in failure.children] == ["SIMPLE-PLAN-FAILURE", "X"]


def test_surface_forms_evaluate_like_lisp() -> None:
    p = program(
        """(defun f (k)
             (list (case k (:left 1) ((:a :b) 2) (otherwise 3))
                   (or nil k) (and 1 nil) (and 1 2)
                   (cond ((eq k :a) :is-a) (t :other))
                   (mapcar (lambda (x) (* x x)) '(1 2 3))
                   (mapcar #'+ '(1 2) '(10 20))
                   (loop for i from 0 below 5 when (> i 2) collect i)
                   (loop for x in '(1 2 3) sum x)
                   (let ((l '(1 2))) (pop l) l)
                   (dotimes (i 3 i))
                   (block b (return-from b 7) 8)
                   (loop for i from 0 do (when (= i 4) (return i)))
                   `(1 ,k ,@(list 2 3))
                   (funcall (lambda (&rest xs) (length xs)) 1 2 3)
                   (/ 1 2) (+ 0.1 0.2)
                   (format nil "~a-~s" :x "y")))"""
    )
    result = run(p, "f", [Keyword("A")], Shelf({})).result
    assert result == (
        2,
        Keyword("A"),
        None,
        2,
        Keyword("IS-A"),
        (1, 4, 9),
        (11, 22),
        (3, 4),
        6,
        (2,),
        3,
        7,
        4,
        (1, Keyword("A"), 2, 3),
        3,
        Fraction(1, 2),
        Fraction(3, 10),
        'X-"y"',  # ~a prints a keyword without its colon, as Common Lisp does
    )


def test_ecase_without_match_fails() -> None:
    p = program("(defun f (k) (ecase k (:a 1)))")
    failure = run(p, "f", [Keyword("B")], Shelf({})).failure
    assert failure == Failure("CASE-FAILURE", "", (Keyword("B"),))


def test_globals_and_copy_designator() -> None:
    p = program(
        """(defparameter *pose* (cl-transforms:make-3d-vector 1 2 3))
           (defun f ()
             (setf *pose* (cl-transforms:make-3d-vector 0 0 (cl-transforms:z *pose*)))
             (let ((d (a location (pose *pose*))))
               (desig-prop-value (copy-designator d :new-description `((:side :left)))
                                 :side)))"""
    )
    trace = run(p, "f", [], Shelf({}))
    assert trace.result == Keyword("LEFT")


def test_runtime_errors_are_located() -> None:
    p = program("(defun f ()\n  (car 5))")
    with pytest.raises(CplError) as info:
        run(p, "f", [], Shelf({}))
    assert str(info.value).startswith("plan.lisp:2:3: CAR")
    with pytest.raises(CplError, match="no function NOPE"):
        run(p, "nope", [], Shelf({}))
