"""The expander: each surface form lowered to core, and located expand-time errors."""

import pytest

from seecer.cpl import core as c
from seecer.cpl.builtins import BUILTINS
from seecer.cpl.errors import CplError
from seecer.cpl.expand import expand_expr, expand_program
from seecer.cpl.forms import Keyword
from seecer.cpl.natives import NATIVES
from seecer.cpl.pretty import pretty
from seecer.cpl.reader import read_text
from seecer.dec.syntax import Span


def ex(text: str, *variables: str) -> str:
    (form,) = read_text(text, "t.lisp")
    return pretty(expand_expr(form, [v.upper() for v in variables]))


def prog(text: str) -> c.Program:
    return expand_program(read_text(text, "p.lisp"))


def err(text: str) -> CplError:
    with pytest.raises(CplError) as info:
        prog(text)
    return info.value


def test_constants_and_variables() -> None:
    assert ex('(list 1 0.5 "s" :k nil t x)', "x") == '(LIST 1 0.5 "s" :K NIL T X)'


def test_if_when_unless_cond() -> None:
    assert ex("(if a 1)", "a") == "(if A 1 NIL)"
    assert ex("(when a 1 2)", "a") == "(if A (seq 1 2) NIL)"
    assert ex("(unless a 1)", "a") == "(if A NIL 1)"
    assert ex("(cond ((> a 1) :big) (a) (t :other))", "a") == (
        "(if (> A 1) :BIG (let ((#:COND.1 A)) (if #:COND.1 #:COND.1 :OTHER)))"
    )


def test_and_or_not_value_returning() -> None:
    assert ex("(and)") == "T"
    assert ex("(and a b c)", "a", "b", "c") == "(if A (if B C NIL) NIL)"
    assert ex("(or a b)", "a", "b") == "(let ((#:OR.1 A)) (if #:OR.1 #:OR.1 B))"
    assert ex("(not a)", "a") == "(NOT A)"


def test_case_and_ecase() -> None:
    assert ex("(case k (:left 1) ((:a :b) 2) (otherwise 3))", "k") == (
        "(let ((#:KEY.1 K)) (if (EQL #:KEY.1 :LEFT) 1 "
        "(if (if (EQL #:KEY.1 :A) T (EQL #:KEY.1 :B)) 2 3)))"
    )
    assert ex("(ecase k (left 1))", "k") == (
        "(let ((#:KEY.1 K)) (if (EQL #:KEY.1 'LEFT) 1 (fail 'CASE-FAILURE #:KEY.1)))"
    )


def test_let_is_parallel_let_star_sequential() -> None:
    # the inner A shadows the outer one and is renamed; B's init sees the outer A
    assert ex("(let ((a 2) (b a)) (list a b))", "a") == ("(let ((#:A.1 2) (B A)) (LIST #:A.1 B))")
    assert ex("(let* ((a 1) (b a)) b)") == "(let ((A 1) (B A)) B)"
    assert ex("(let (x (y)) x)") == "(let ((X NIL) (Y NIL)) X)"


def test_setf_push_pop_incf() -> None:
    assert ex("(setf a 1 b 2)", "a", "b") == "(seq (set A 1) (set B 2))"
    assert ex("(setq a 1)", "a") == "(set A 1)"
    assert ex("(push 1 l)", "l") == "(set L (CONS 1 L))"
    assert ex("(pop l)", "l") == "(let ((#:POP.1 (CAR L))) (seq (set L (CDR L)) #:POP.1))"
    assert ex("(incf y 0.15)", "y") == "(set Y (+ Y 0.15))"
    assert ex("(decf y)", "y") == "(set Y (- Y 1))"


def test_quote_and_backquote() -> None:
    assert ex("'(a 1 :k (b))") == "'(A 1 :K (B))"
    assert ex("'()") == "NIL"
    assert ex("`(1 ,x ,@r foo)", "x", "r") == "(APPEND (LIST 1 X) R (LIST 'FOO))"
    assert ex("`((:pose ,p))", "p") == "(LIST (LIST :POSE P))"
    assert ex("`(a b)") == "'(A B)"


def test_lambda_funcall_function() -> None:
    assert ex("(funcall (lambda (x &optional (y x) &rest r) (list x y r)) 1)") == (
        "(funcall (lambda (X &optional (Y X) &rest R) (LIST X Y R)) 1)"
    )
    assert ex("(funcall #'car l)", "l") == "(CAR L)"
    assert ex("(funcall f 1)", "f") == "(funcall F 1)"
    assert ex("#'+") == "#'+"


def test_mapcar_lowered_to_loop() -> None:
    assert ex("(mapcar (lambda (x) (1+ x)) l)", "l") == (
        "(let ((#:LIST.1 L) (#:ACC.2 NIL)) (seq (loop #:LIST.1 "
        "(set #:ACC.2 (CONS (let ((X (CAR #:LIST.1))) (1+ X)) #:ACC.2)) "
        "(set #:LIST.1 (CDR #:LIST.1))) (REVERSE #:ACC.2)))"
    )
    assert "(CONS (CAR (CAR #:LIST.1)) #:ACC.2)" in ex("(mapcar #'car l)", "l")


def test_dolist_dotimes() -> None:
    assert ex("(dolist (x l) (print x))", "l") == (
        "(block NIL (let ((#:LIST.1 L) (X (CAR #:LIST.1))) (seq (loop #:LIST.1 (print X) "
        "(seq (set #:LIST.1 (CDR #:LIST.1)) (set X (CAR #:LIST.1)))) NIL)))"
    )
    assert ex("(dotimes (i 3 i) (print i))") == (
        "(block NIL (let ((I 0)) (seq (loop (< I 3) (print I) (set I (1+ I))) I)))"
    )


def test_loop_for_in_collect() -> None:
    assert ex("(loop for x in l collect (* x 2))", "l") == (
        "(block NIL (let ((#:LIST.1 L) (X (CAR #:LIST.1)) (#:ACC.2 NIL)) "
        "(seq (loop #:LIST.1 (set #:ACC.2 (CONS (* X 2) #:ACC.2)) "
        "(seq (set #:LIST.1 (CDR #:LIST.1)) (set X (CAR #:LIST.1)))) (REVERSE #:ACC.2))))"
    )


def test_loop_ranges_until_while_do() -> None:
    assert ex("(loop for i from 1 to n do (print i))", "n") == (
        "(block NIL (let ((I 1) (#:END.1 N)) (seq (loop (<= I #:END.1) (print I) "
        "(set I (+ I 1))) NIL)))"
    )
    assert ex("(loop for i from 0 below 3 sum i)") == (
        "(block NIL (let ((I 0) (#:ACC.1 0)) (seq (loop (< I 3) (set #:ACC.1 (+ #:ACC.1 I)) "
        "(set I (+ I 1))) #:ACC.1)))"
    )
    assert ex("(loop until (f) do (g))".replace("(f)", "a").replace("(g)", "(print a)"), "a") == (
        "(block NIL (seq (loop (NOT A) (print A) NIL) NIL))"
    )
    mid = ex("(loop for i from 0 do (print i) while (< i 3))")
    assert mid == (
        "(block NIL (let ((I 0)) (seq (block #:LOOP-END.1 (loop T (seq (print I) "
        "(if (NOT (< I 3)) (return-from #:LOOP-END.1 NIL) NIL)) (set I (+ I 1)))) NIL)))"
    )
    assert ex("(loop (return 1))") == "(block NIL (loop T (return-from NIL 1) NIL))"
    assert ex("(loop repeat 2 do (print 1))") == (
        "(block NIL (let ((#:REPEAT.1 2)) (seq (loop (> #:REPEAT.1 0) (print 1) "
        "(set #:REPEAT.1 (1- #:REPEAT.1))) NIL)))"
    )


def test_block_return_from() -> None:
    assert ex("(block b (return-from b 1))") == "(block B (return-from B 1))"
    p = prog("(defun f (x) (when x (return-from f 1)) 2)")
    assert pretty(p.function("f").body) == "(block F (seq (if X (return-from F 1) NIL) 2))"


def test_designators_keywords_variables_nested() -> None:
    text = (
        "(exe:perform (desig:an action (type going) (arm ?arm) (speed 0.5) "
        "(target (desig:a location (pose (make-identity-pose))))))"
    )
    assert ex(text, "?arm") == (
        "(perform (a action (:TYPE :GOING) (:ARM ?ARM) (:SPEED 0.5) "
        "(:TARGET (a location (:POSE (MAKE-IDENTITY-POSE))))))"
    )
    node = expand_expr(read_text("(a motion (:type detecting))", "t")[0])
    assert node == c.Designator("motion", (("TYPE", c.Const(Keyword("DETECTING"))),))


def test_cpl_plan_forms() -> None:
    assert ex("(cpl:par (print 1) (print 2))") == "(par (print 1) (print 2))"
    assert ex("(cpl:seq 1 2)") == "(seq-plan 1 2)"
    assert ex("(cpl:pursue 1 2)") == "(pursue 1 2)"
    assert ex("(cpl:try-in-order 1 2)") == "(try-in-order 1 2)"
    assert ex("(cpl:fail 'common:object-not-found :object 1)") == (
        "(fail 'OBJECT-NOT-FOUND :OBJECT 1)"
    )
    assert ex('(format t "a ~a" 1)') == '(format T "a ~a" 1)'
    assert ex('(format nil "~a" 1)') == '(format NIL "~a" 1)'


def test_failure_handling_and_retry_counters() -> None:
    text = """(cpl:with-retry-counters ((tries 2))
                (cpl:with-failure-handling
                    ((cpl:plan-failure (e) (cpl:do-retry tries (cpl:retry)) (return :gave-up)))
                  (cpl:fail)))"""
    assert ex(text) == (
        "(let ((#:TRIES.1 2)) (block NIL (wfh ((PLAN-FAILURE (E) (seq (if (> #:TRIES.1 0) "
        "(seq (set #:TRIES.1 (1- #:TRIES.1)) (retry)) NIL) (return-from NIL :GAVE-UP)))) "
        "(fail NIL))))"
    )


def test_program_definitions() -> None:
    p = prog(
        """(in-package :demo)
           (defparameter *y* 0.2)
           (defvar *z*)
           (defun g () (f 1))
           (cpl:def-cram-function f (a &optional (b *y*)) "Doc." (declare (ignore b)) a)"""
    )
    assert list(p.functions) == ["G", "F"]
    f = p.function("f")
    assert f.doc == "Doc."
    assert f.params == c.Params(("A",), (("B", c.VarRef("*Y*")),), None)
    assert pretty(f.body) == "(block F A)"
    assert [(g.name, g.kind, pretty(g.init)) for g in p.globals] == [
        ("*Y*", "defparameter", "0.2"),
        ("*Z*", "defvar", "NIL"),
    ]
    assert f.span == Span("p.lisp", 5, 12)


@pytest.mark.parametrize(
    ("text", "message", "line", "col"),
    [
        ("(defun f ()\n  (print ?pos))", "unbound variable ?POS", 2, 10),
        (
            "(defun f ()\n  (symbol-macrolet () 1))",
            "unknown function or unsupported form SYMBOL-MACROLET",
            2,
            3,
        ),
        ("(defun f () (g 1))", "unknown function or unsupported form G", 1, 13),
        ("(defun f () (car 1 2))", "CAR expects 1 arguments, got 2", 1, 13),
        (
            "(defun g (a &optional b) a)\n(defun f () (g))",
            "G expects 1 to 2 arguments, got 0",
            2,
            13,
        ),
        ("(defun f () (return 1))", "RETURN outside a loop", 1, 13),
        ("(defun f () (retry))", "RETRY outside", 1, 13),
        ("(defun f (l) (setf (car l 1) 1))", "CAR expects 1 arguments", 1, 20),
        ("(defun f () (a thing (type x)))", "unknown designator kind THING", 1, 16),
        ("(defun f () (an action (type)))", "designator property must be (key value)", 1, 24),
        ("(defparameter *x* 1)\n(defun f () (let ((*x* 2)) *x*))", "cannot bind global", 2, 20),
        ("(defun f (&whole a) a)", "&WHOLE is only allowed in a macro", 1, 11),
        ("(defun f () 1)\n(defun f () 2)", "defined twice", 2, 8),
        ("(defun car (x) x)", "cannot redefine the builtin CAR", 1, 8),
        ("(print 1)", "unsupported top-level form", 1, 1),
        ("(defun f () (loop for x in l by 2))", "unbound variable L", 1, 28),
        ("(defun f (l) (loop for x in l collect x into y))", "INTO is not supported", 1, 41),
        ("(defun f () (do-retry c (retry)))", "unknown retry counter C", 1, 23),
        ("(defun f () `(a ,@b . c))", "a dotted list with ','", 1, 14),
        ("(defun f () (if 1))", "IF expects 2 to 3 arguments, got 1", 1, 13),
        ("(defun f (x) ,x)", "comma is not inside a backquote", 1, 14),
    ],
)
def test_errors_are_located(text: str, message: str, line: int, col: int) -> None:
    e = err(text)
    assert message in e.message
    assert e.span == Span("p.lisp", line, col)


def test_every_builtin_has_a_concrete_implementation() -> None:
    assert set(BUILTINS) == set(NATIVES)
