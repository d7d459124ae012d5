"""The Common Lisp layer (issue 13, item 4), one test plan per construct, in both
interpreters.

Symbolic oracle: the entry's arguments are symbolic choices over a few values.  For
every combination of values, the symbolic interpreter, with its decisions taken from
that combination (a model), must give the same result and the same performs as the
concrete interpreter run on those values.  Where a construct only moves values
around (keyword arguments, slots, hash tables, multiple values), a symbolic run that
may take no decision at all must keep the value symbolic.
"""

from __future__ import annotations

import itertools
from typing import Any

import pytest

from seecer.cpl.errors import CplError, StepLimit
from seecer.cpl.expand import expand_program
from seecer.cpl.forms import Keyword, Symbol
from seecer.cpl.interp import run
from seecer.cpl.reader import read_text
from seecer.symex.engine import NOT_HANDLED, SymbolicInterpreter, is_symbolic
from seecer.symex.values import Expr, SymChoice, atom

A, B, C = Keyword("A"), Keyword("B"), Keyword("C")


def program(text: str):
    return expand_program(read_text(text, "lang.lisp"))


class _Recorder:
    """A world for both interpreters: records performs, returns T."""

    def __init__(self) -> None:
        self.performed: list[dict] = []

    def perform(self, designator: dict, step: int | None = None, span: Any = None) -> Any:
        self.performed.append(designator)
        return True

    def perform_options(self, options, step, span) -> Any:
        return NOT_HANDLED

    def call_function(self, name, args, span) -> Any:
        return NOT_HANDLED


def _holds(e: Expr, model: set) -> bool:
    if e.kind == "const":
        return bool(e.arg)
    if e.kind == "atom":
        return e.arg in model
    if e.kind == "not":
        return not _holds(e.arg, model)
    if e.kind == "and":
        return all(_holds(x, model) for x in e.arg)
    return any(_holds(x, model) for x in e.arg)


class _Model:
    """Decides every symbolic value as the model (a set of true atoms) says."""

    def __init__(self, model: set) -> None:
        self.model = model

    def truth(self, value, span) -> bool:
        return _holds(value.expr, self.model)

    def choose(self, value, span) -> Any:
        return next(v for v, cond in value.options if _holds(cond, self.model))


class _NoDecisions:
    def truth(self, value, span) -> bool:
        raise AssertionError(f"decided {value}")

    def choose(self, value, span) -> Any:
        raise AssertionError(f"decided {value}")


def _input(name: str, values: tuple) -> SymChoice:
    return SymChoice("value", tuple((v, atom((name, (i,)))) for i, v in enumerate(values)), name)


def agree(text: str, *domains: tuple, entry: str = "main") -> list[Any]:
    """Concrete and symbolic runs agree on every combination; the concrete results."""
    p = program(text)
    inputs = [_input(f"ARG{i}", d) for i, d in enumerate(domains)]
    results = []
    for combo in itertools.product(*(range(len(d)) for d in domains)):
        values = [d[i] for d, i in zip(domains, combo, strict=True)]
        model = {(f"ARG{k}", (i,)) for k, i in enumerate(combo)}
        concrete_world = _Recorder()
        expected = run(p, entry, values, concrete_world)
        sym_world = _Recorder()
        interp = SymbolicInterpreter(p, sym_world, _Model(model))
        trace = interp.run(entry, inputs)
        got = interp.concrete(trace.result, None)
        assert (got, trace.failure) == (expected.result, expected.failure), values
        assert [interp.concrete(d, None) for d in sym_world.performed] == (
            concrete_world.performed
        ), values
        results.append(expected.result)
    return results


def undecided(text: str, *domains: tuple, entry: str = "main") -> Any:
    """The symbolic result of a run that must take no decision."""
    p = program(text)
    inputs = [_input(f"ARG{i}", d) for i, d in enumerate(domains)]
    trace = SymbolicInterpreter(p, _Recorder(), _NoDecisions()).run(entry, inputs)
    return trace.result


def concrete(text: str, *args: Any, entry: str = "main") -> Any:
    trace = run(program(text), entry, list(args), _Recorder())
    assert trace.failure is None, trace.failure
    return trace.result


def err(text: str, *args: Any) -> CplError:
    with pytest.raises(CplError) as info:
        run(program(text), "main", list(args), _Recorder())
    return info.value


# ---------------------------------------------------------------- lambda lists

KEYS = """
(defun g (&key (v :none v-p) ((:other o) :default)) (list v v-p o))
(defun main (x y) (list (g :v x) (g :other y) (g)))
"""


def test_keyword_arguments_both_interpreters() -> None:
    results = agree(KEYS, (A, B), (C, 1))
    assert results[0] == (
        (A, True, Keyword("DEFAULT")),
        (Keyword("NONE"), None, C),
        (Keyword("NONE"), None, Keyword("DEFAULT")),
    )


def test_keyword_arguments_pass_symbolic_values_through() -> None:
    result = undecided(KEYS, (A, B), (C, 1))
    assert is_symbolic(result[0][0]) and result[0][1] is True
    assert is_symbolic(result[1][2])


def test_optional_supplied_p_rest_and_aux() -> None:
    text = "(defun main (&optional (a 1 a-p) &rest r &aux (n (length r))) (list a a-p r n))"
    assert concrete(text) == (1, None, None, 0)
    assert concrete(text, 5, 6, 7) == (5, True, (6, 7), 2)


def test_keyword_errors_are_located() -> None:
    e = err("(defun g (&key a) a)\n(defun main () (g :b 1))")
    assert e.span is not None and (e.span.line, e.span.column) == (2, 19)
    assert "unknown keyword argument :B (expected :A)" in e.message
    e = err("(defun g (&key a) a)\n(defun main (k) (g k 1))", Keyword("Z"))
    assert "G: unknown keyword argument :Z" in e.message
    e = err("(defun g (&key a) a)\n(defun main () (g :a))")
    assert "G expects" in e.message
    assert concrete("(defun g (&key a) a)\n(defun main () (g :b 1 :allow-other-keys t))") is None


# ---------------------------------------------------------------- CLOS and structs

CLOS = """
(defclass thing () ((kind :initarg :kind :accessor kind) (count :initform 0 :accessor cnt)))
(defclass gadget (thing) ())
(defgeneric handle (k obj))
(defmethod handle ((k (eql :a)) (obj thing)) (list :a-thing (kind obj)))
(defmethod handle ((k (eql :a)) (obj gadget)) (list :a-gadget (call-next-method)))
(defmethod handle (k (obj thing)) (list :other k))
(defun main (x y)
  (let ((obj (if (eq y :c) (make-instance 'gadget :kind y) (make-instance 'thing :kind y))))
    (incf (cnt obj))
    (list (handle x obj) (cnt obj) (slot-value obj 'kind))))
"""


def test_clos_dispatch_on_symbolic_arguments() -> None:
    results = agree(CLOS, (A, B), (C, 1))
    assert results[0] == (((Keyword("A-GADGET"), (Keyword("A-THING"), C))), 1, C)
    assert results[1] == ((Keyword("A-THING"), 1), 1, 1)
    assert results[2] == ((Keyword("OTHER"), B), 1, C)


STRUCT = """
(defstruct cell (value nil) (seen 0))
(defun main (x y)
  (let ((c (make-cell :value x)))
    (setf (cell-seen c) y)
    (list (cell-value c) (cell-seen c) (cell-p c) (cell-p 3))))
"""


def test_defstruct_slots_hold_symbolic_values() -> None:
    agree(STRUCT, (A, B), (C, 1))
    result = undecided(STRUCT, (A, B), (C, 1))
    assert is_symbolic(result[0]) and is_symbolic(result[1])
    assert result[2:] == (True, None)


def test_clos_errors_are_located() -> None:
    # a class no file read defines: make-instance is a function seecer does not know
    e = err("(defclass k () ())\n(defun main () (make-instance 'nope))")
    assert "unknown function or unsupported form MAKE-INSTANCE" in e.message
    assert e.span.line == 2
    # :before / :after / :around combine (test_cram_constructs); another combination's
    # qualifiers on a generic of the files read are not supported
    e = err("(defgeneric m (x))\n(defmethod m :heuristics 20 ((x integer)) x)\n(defun main () 1)")
    assert "method qualifier :HEURISTICS is not supported" in e.message and e.span.line == 2
    # methods of another file's generic, one with its method combination's qualifiers:
    # the generic is unknown here (what runs depends on that file)
    text = """(defmethod other:effort :heuristics 20 ((k (eql :a))) 50)
              (defmethod other:effort ((k (eql :b))) 10)
              (defun main () (other:effort :a))"""
    e = err(text)
    assert "unknown function or unsupported form EFFORT" in e.message and e.span.line == 3
    e = err("(defmethod m ((x integer)) x)\n(defun main () (m :k))")
    assert "no applicable method of M for (:K)" in e.message
    e = err("(defclass k () ((a :initarg :a)))\n(defun main () (make-instance 'k :b 1))")
    assert "unknown keyword argument :B" in e.message


# ---------------------------------------------------------------- places and mutable data

HASH = """
(defun main (x y)
  (let ((h (make-hash-table)))
    (list (gethash x h)
          (progn (setf (gethash :a h) y) (gethash x h))
          (multiple-value-list (gethash :b h)))))
"""


def test_hash_tables_are_not_cached_across_mutation() -> None:
    # a symbolic key: a cached (lifted) lookup would miss the later setf
    results = agree(HASH, (A, B), (C, 1))
    assert results[0] == (None, C, (None, None))
    assert results[3] == (None, None, (None, None))


BRANCH_MUTATION = """
(defstruct box (v 0))
(defun main (x y)
  (let ((h (make-hash-table)) (b (make-box)))
    (if (eq x :a) (setf (gethash :k h) 1) (setf (gethash :k h) 2))
    (if (eq y :c) (setf (box-v b) 10) (setf (box-v b) 20))
    (list (gethash :k h) (box-v b))))
"""


def test_a_branch_that_mutates_is_never_merged() -> None:
    # merging would run both sides: the table would hold the else value everywhere
    assert agree(BRANCH_MUTATION, (A, B), (C, 1)) == [(1, 10), (1, 20), (2, 10), (2, 20)]


LIST_PLACES = """
(defun main (x y)
  (let ((l (list 1 2 3)) (pl (list :p 0)))
    (setf (car l) x (nth 2 l) y)
    (setf (getf pl :q) x)
    (push y (cdr l))
    (incf (getf pl :p) 5)
    (list l pl (pop l) l)))
"""


def test_setf_of_list_places() -> None:
    results = agree(LIST_PLACES, (A, B), (C, 1))
    assert results[0] == ((A, C, 2, C), (Keyword("Q"), A, Keyword("P"), 5), A, (C, 2, C))


def test_setf_of_an_unknown_place() -> None:
    # a function no file defines: reading and writing it are calls of unknown functions
    e = err("(defun main (l)\n  (setf (frob l) 1))", None)
    assert "unknown function or unsupported form %SETF-FROB" in e.message
    assert e.span.line == 2
    text = "(defun frob (l) (car l))\n(defun main (l)\n  (setf (frob l) 1))"
    e = err(text, None)
    assert "cannot assign to (FROB L): FROB is not a place" in e.message
    text = """(defun frob (l) (car l))
              (defun (setf frob) (v l) (list :set v l))
              (defun main (l) (list (setf (frob l) 1) (incf (frob l) 2)))"""
    # as in Common Lisp, the value of such a setf is what the setf function returns
    assert concrete(text, (5,)) == ((Keyword("SET"), 1, (5,)), (Keyword("SET"), 7, (5,)))


# ---------------------------------------------------------------- control and conditions

CONDITIONS = """
(define-condition bad-input (error) ((what :initarg :what :reader what)))
(defun check (v) (if (eq v :b) (error 'bad-input :what v) v))
(defun main (x y)
  (let ((log nil))
    (list (handler-case (check x) ((or type-error bad-input) (e) (list :bad (what e))))
          (handler-case (progn (unwind-protect (check x) (push :cleanup log)) :fine)
            (error () :failed))
          log
          (ignore-errors (check y) (check x))
          (typecase y (keyword :kw) (integer :int))
          (etypecase x (keyword (list :key x))))))
"""


def test_conditions_and_typecase_on_symbolic_values() -> None:
    results = agree(CONDITIONS, (A, B), (C, 1))
    assert results[2] == (
        (Keyword("BAD"), B),
        Keyword("FAILED"),
        (Keyword("CLEANUP"),),
        None,
        Keyword("KW"),
        (Keyword("KEY"), B),
    )


def test_failure_handling_with_an_or_type() -> None:
    text = """(defun main (k)
                (with-failure-handling (((or low-failure high-failure) (e)
                                          (return (list :caught e))))
                  (cpl:fail k)))"""
    assert concrete(text, Symbol("HIGH-FAILURE"))[0] == Keyword("CAUGHT")
    trace = run(program(text), "main", [Symbol("OTHER-FAILURE")], _Recorder())
    assert trace.failure is not None and trace.failure.type == "OTHER-FAILURE"


def test_uncaught_error_and_assert_escape_as_failures() -> None:
    trace = run(program("(defun main (x) (assert (> x 1)) x)"), "main", [0], _Recorder())
    assert trace.failure is not None and trace.failure.type == "SIMPLE-ERROR"
    assert trace.failure.message == "The assertion (> X 1) failed."
    trace = run(program("(defun main () (etypecase 1 (string 2)))"), "main", [], _Recorder())
    assert trace.failure is not None and trace.failure.type == "TYPE-ERROR"


VALUES = """
(defun split (v) (values v (list v v)))
(defun main (x y)
  (multiple-value-bind (a b) (split x)
    (destructuring-bind (p (q &optional (r :none)) &key (s y)) (list a b)
      (list p q r s (nth-value 1 (split y)) (prog1 y x) (prog2 x y x)))))
"""


def test_multiple_values_and_destructuring_pass_values_through() -> None:
    results = agree(VALUES, (A, B), (C, 1))
    assert results[0] == (A, A, A, C, (C, C), C, C)
    result = undecided(VALUES, (A, B), (C, 1))
    assert all(is_symbolic(v) for v in result[:4])


def test_destructuring_errors() -> None:
    e = err("(defun main (l) (destructuring-bind (a b) l a))", (1,))
    assert "DESTRUCTURING-BIND: too few elements" in e.message
    e = err("(defun main (l) (destructuring-bind (a) l a))", (1, 2))
    assert "DESTRUCTURING-BIND: too many arguments" in e.message


LOCAL = """
(defmacro twice (form) `(progn ,form ,form))
(defmacro with-item ((var list) &body body) `(dolist (,var ,list) ,@body))
(defun main (x y)
  (let ((n 0) (seen nil))
    (flet ((note (v) (push v seen) (incf n)))
      (twice (note x))
      (with-item (i (list y x)) (note i)))
    (labels ((count-down (k) (if (<= k 0) nil (cons k (count-down (1- k))))))
      (list n seen (count-down 3)
            (loop for v in seen thereis (and (eq v :a) v))
            (apply #'list x y '(1))))))
"""


def test_local_functions_macros_and_loop_clauses() -> None:
    results = agree(LOCAL, (A, B), (C, 1))
    assert results[0] == (4, (A, C, A, A), (3, 2, 1), A, (A, C, 1))


def test_macro_errors_are_located() -> None:
    e = err("(defmacro m (a) (list 'm a))\n(defun main () (m 1))")
    assert "expands more than" in e.message and e.span.line == 2
    e = err("(defmacro m (a b) a)\n(defun main () (m 1))")
    assert "while expanding macro M" in e.message and "too few" in e.message


# ---------------------------------------------------------------- CRAM forms

DESIGNATORS = """
(defparameter *speed* 3)
(defun main (x y)
  (let ((?arm x) (?extra (if (eq y :c) (list :extra y) nil)))
    (cpl:top-level
      (with-process-modules-running (pm-a pm-b)
       (urdf-proj:with-simulated-robot
        (cpl:with-tags
          (:tag move
            (exe:perform (desig:an action (type going) (arm ?arm)
                                   (desig:when (eq ?arm :a) (side left))
                                   ?extra
                                   (grippers (left right))
                                   (speed *speed*)
                                   (target (desig:the location (pose (1 2)))))))
          (exe:perform (desig:all object (type bottle)))))))))
"""


def test_cram_designators_and_wrappers() -> None:
    agree(DESIGNATORS, (A, B), (C, 1))
    world = _Recorder()
    run(program(DESIGNATORS), "main", [A, C], world)
    assert world.performed[0] == {
        "kind": "action",
        "type": ":GOING",
        "arm": ":A",
        "side": ":LEFT",
        "extra": ":C",
        "grippers": (":LEFT", ":RIGHT"),
        "speed": 3,
        "target": {"kind": "location", "pose": (1, 2)},
    }
    assert world.performed[1] == {"kind": "object", "type": ":BOTTLE"}
    world = _Recorder()
    run(program(DESIGNATORS), "main", [B, 1], world)
    assert list(world.performed[0]) == ["kind", "type", "arm", "grippers", "speed", "target"]
    text = "(defun main (?props) (exe:perform (an action (type going) ?props)))"
    world = _Recorder()
    run(program(text), "main", [((Keyword("ARM"), A), (Keyword("SIDE"), B))], world)
    assert world.performed == [{"kind": "action", "type": ":GOING", "arm": ":A", "side": ":B"}]


FLUENTS = """
(defun main (x)
  (let ((f (cpl:make-fluent :name :ready :value nil)))
    (setf (cpl:value f) x)
    (cpl:wait-for f)
    (cpl:value f)))
"""


def test_fluents_single_threaded() -> None:
    assert concrete(FLUENTS, A) == A
    e = err(FLUENTS, None)
    assert "WAIT-FOR: the fluent is false" in e.message and "not supported" in e.message
    # a whenever alone: its body may run, then the run waits forever (a cut: Unknown)
    e = err("(defun main (f)\n  (cpl:whenever (f) 1))", None)
    assert isinstance(e, StepLimit) and e.span.line == 2
    assert e.message == "WHENEVER never returns: the run would wait here forever"


def test_common_lisp_library_functions() -> None:
    text = """
    (defun main ()
      (list (remove-if #'evenp '(1 2 3)) (find :b '((:a 1) (:b 2)) :key #'car)
            (position-if #'minusp '(1 -2)) (reduce #'* '(1 2 3 4)) (mapcan #'list '(1 2))
            (sort (list 3 1 2) #'>) (assoc 2 '((1 :x) (2 :y))) (cadr '(1 2)) (getf '(:k 5) :k)
            (format nil "~a/~a" 1 :b) (> pi 3) (typep 1 '(integer 0 5)) (member 2 '(1 2 3))))
    """
    assert concrete(text) == (
        (1, 3),
        (Keyword("B"), 2),
        1,
        24,
        (1, 2),
        (3, 2, 1),
        (2, Keyword("Y")),
        2,
        5,
        "1/B",
        True,
        True,
        (2, 3),
    )
    assert concrete('(defun main () (intern "X"))') == Symbol("X")


MALFORMED = [
    "(defstruct (p (:include)))",
    "(defstruct (p (:include q)) a)",
    "(defclass c () ((a :initarg)))",
    "(defclass c () ((a :initarg 1)))",
    "(defmethod m ((x (eql a))) x)",
    "(defmethod m ((x (foo bar))) x)",
    "(defmethod m (x) x)\n(defmethod m (x y) x)",
    "(define-condition c (error) ((a :reader)))",
    "(defmacro m (&whole) 1)",
    "(defmacro m () (car 5))\n(defun f () (m))",
    "(defmacro m () 1.5)\n(defun f () (m 1))",
    "(defun f (&key ((:a))) 1)",
    "(defun f (&optional (a 1 2 3)) 1)",
    "(defun f (&key &key) 1)",
    "(defun f ((a b)) 1)",
    "(defun f () (flet ((f)) 1))",
    "(defun f () (labels ((f (x) (f))) (f 1)))",
    "(defun f () (handler-case 1 ((and a b) () 1)))",
    "(defun f () (handler-case 1 (error (a b) 1)))",
    "(defun f () (with-output-to-string (s t)))",
    '(defun f () (format x "~a" 1))',
    "(defun f () (setf (nth 1) 1))",
    "(defun f () (an action (desig:when t)))",
    "(defun f () (call-next-method))",
    "(defun f () (%generic x))",
    "(defun f () (loop for (a b) = 1 do (print a)))",
    "(defun f () (reduce #'+ '(1) :bad 1))",
    "(progn (defun f () 1) (defun f () 2))",
]


@pytest.mark.parametrize("text", MALFORMED)
def test_malformed_forms_are_located_errors(text: str) -> None:
    with pytest.raises(CplError) as info:
        p = program(text)
        run(p, "f", [], _Recorder())
    assert info.value.span is not None and info.value.span.file == "lang.lisp"


def test_return_from_a_pure_branch_still_merges() -> None:
    # return-from passes multiple values, but a form that returns one value is
    # evaluated as before, so a branch on a symbolic test merges instead of splitting
    text = "(defun main (x) (return-from main (if (eq x :a) 1 2)))"
    result = undecided(text, (A, B))
    assert is_symbolic(result)
    assert agree(text, (A, B)) == [1, 2]
    text = "(defun main (x) (return-from main (if (eq x :a) (values 1 2) 3)))"
    assert agree(text, (A, B)) == [1, 3]


# ---------------------------------------------------------------- a whole plan

SUPER = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples" / "supermarket"

REWRITES = [
    ("(defun go-to (?pose)\n", "(defun go-to (&key ((:pose ?pose)) (speed 1 speed-p))\n"),
    ("(go-to ?detection-pose)", "(go-to :pose ?detection-pose)"),
    ("(go-to ?grasp-pose)", "(go-to :pose ?grasp-pose :speed 2)"),
    ("(go-to ?grasp-pose-left)", "(go-to :pose ?grasp-pose-left)"),
    ("(go-to ?grasp-pose-right)", "(go-to :pose ?grasp-pose-right)"),
    ("(go-to ?table-pose)", "(go-to :pose ?table-pose)"),
    (
        "(push (list ?article ?position) detected)",
        "(push (make-entry :what ?article :place ?position) detected)",
    ),
    (
        "(defun collect-articles (articles)",
        "(defstruct entry what place)\n"
        "(defmacro for-each ((var list) &body body) `(dolist (,var ,list) ,@body))\n"
        "(defun collect-articles (articles)",
    ),
    (
        "(dolist (entry detected)\n"
        "      (move-object (first entry) (second entry) (map-pose -3.1 y 0.75 *facing-shelf*))",
        "(for-each (entry detected)\n"
        "      (flet ((destination () (map-pose -3.1 y 0.75 *facing-shelf*)))\n"
        "        (move-object (entry-what entry) (entry-place entry) (destination)))",
    ),
    (
        "(defun main ()\n  (collect-articles *articles*))",
        "(defun main ()\n  (cpl:top-level (with-simulated-robot"
        " (handler-case (collect-articles *articles*) (simple-error (e) (error e))))))",
    ),
]


def _rewritten(name: str, tmp: Any) -> str:
    text = (SUPER / name).read_text(encoding="utf-8")
    for old, new in REWRITES:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp / name
    path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize(
    ("name", "safe"), [("shopping_demo.lisp", True), ("shopping_demo_mod1.lisp", False)]
)
def test_shopping_demo_written_with_common_lisp_constructs(name: str, safe: bool, tmp_path) -> None:
    """The Shopping Demo (and a mutant) with &key, defstruct, a macro, flet,
    handler-case and CRAM wrappers: the same verdict, paths and solver calls."""
    from seecer.dec.reasoner import load_domain
    from seecer.verify.binding import Binding
    from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan
    from seecer.verify.sequence import Verdict

    dom = load_domain(str(SUPER / "shopping.e"))
    binding = Binding.load(str(SUPER / "binding.toml"))

    def verify(path: str, merge: bool = True):
        return PlanVerifier(load_plan(path), dom, binding, PlanOptions(merge=merge)).run()

    original = verify(str(SUPER / name))
    rewritten_path = _rewritten(name, tmp_path)
    rewritten = verify(rewritten_path)
    assert rewritten.verdict is (Verdict.SAFE if safe else Verdict.UNSAFE)
    assert rewritten.verdict is original.verdict
    # Merging depends on the shape of the code (the rewritten plan's branches that
    # assign merge where the original's perform); without it, the same search.
    original, rewritten = (verify(p, merge=False) for p in (str(SUPER / name), rewritten_path))
    assert (rewritten.paths, rewritten.solver_calls) == (original.paths, original.solver_calls)
