"""A differential oracle against a real Common Lisp: pure CL programs must print the
same in SBCL (`sbcl --script`) and in seecer's concrete interpreter.

Hand-written programs cover lists, arithmetic, strings, `loop`, macros, `&key`,
multiple values, `handler-case`, CLOS, defstruct and setf of places; generated ones
(hypothesis, derandomised and bounded) combine integer arithmetic, list functions,
`loop`, keyword calls, local functions and multiple values at random.  Each
program defines `main`; only `format t` output is compared.  Skipped when `sbcl` is
not installed (`apt-get install sbcl`).
"""

from __future__ import annotations

import shutil
import subprocess
import textwrap
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seecer.cpl.expand import expand_program
from seecer.cpl.interp import run
from seecer.cpl.reader import read_text

SBCL = shutil.which("sbcl")
pytestmark = pytest.mark.skipif(
    SBCL is None, reason="sbcl is not installed (apt-get install sbcl): no Common Lisp oracle"
)


class _NoWorld:
    def perform(self, designator: dict) -> None:
        raise AssertionError("pure programs perform nothing")


def seecer_output(text: str) -> str:
    program = expand_program(read_text(text, "oracle.lisp"))
    trace = run(program, "main", [], _NoWorld(), max_steps=2_000_000)
    assert trace.failure is None, trace.failure
    return "".join(trace.prints)


def sbcl_output(text: str, tmp: Path) -> str:
    path = tmp / "program.lisp"
    path.write_text(text + "\n(main)\n", encoding="utf-8")
    assert SBCL is not None
    done = subprocess.run(
        [SBCL, "--script", str(path)], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def same(text: str, tmp: Path) -> None:
    expected = sbcl_output(text, tmp)
    assert expected, "the program printed nothing in SBCL"
    assert seecer_output(text).splitlines() == expected.splitlines()


HAND_WRITTEN = {
    "lists": """
        (defun main ()
          (let ((l (list 5 3 8 1)))
            (format t "~a ~a ~a~%" (reverse l) (append l '(9)) (length l))
            (format t "~a ~a ~a~%" (nth 2 l) (nthcdr 2 l) (last l))
            (format t "~a ~a~%" (member 8 l) (remove 3 l))
            (format t "~a ~a~%" (sort (copy-list l) #'<) (sort (copy-list l) #'> :key #'-))
            (format t "~a ~a~%" (remove-if #'oddp l) (remove-if-not #'oddp l))
            (format t "~a ~a ~a~%" (find-if #'evenp l) (position 8 l) (count-if #'oddp l))
            (format t "~a ~a~%" (reduce #'max l) (reduce #'- l :from-end t))
            (format t "~a ~a~%" (mapcan (lambda (x) (list x x)) '(1 2)) (mapcar #'+ l l))
            (format t "~a~%" (assoc :b '((:a 1) (:b 2))))
            (format t "~a~%" (assoc "b" '(("a" 1) ("b" 2)) :test #'string=))
            (format t "~a ~a~%" (some #'evenp l) (every #'plusp l))
            (format t "~a~%" (remove-duplicates '(1 2 1 3 2)))
            (format t "~a ~a~%" (subseq l 1 3) (butlast l))
            (format t "~a~%" (getf '(:x 1 :y 2) :y))
            (format t "~a~%" (list* 1 2 '(3)))))
    """,
    "arithmetic": """
        (defun main ()
          (format t "~a ~a ~a ~a~%" (+ 1 2 3) (- 10 4 3) (* 2 3 4) (- 5))
          (format t "~a ~a ~a~%" (max 3 9 2) (min 3 9 2) (abs -7))
          (format t "~a ~a ~a ~a~%" (mod -7 3) (rem -7 3) (expt 2 10) (1+ 41))
          (format t "~a ~a~%" (multiple-value-list (floor -7 2))
                              (multiple-value-list (truncate -7 2)))
          (format t "~a ~a~%" (multiple-value-list (ceiling 7 2))
                              (multiple-value-list (round 5 2)))
          (format t "~a ~a ~a~%" (evenp 4) (oddp 4) (zerop 0))
          (format t "~a ~a~%" (< 1 2 3) (= 2 2 3))
          (format t "~a ~a~%" (isqrt 17) (gcd 12 18)))
    """,
    "strings": """
        (defun main ()
          (format t "~a|~s|~d~%" "abc" "abc" 42)
          (format t "~a ~a~%" (string-upcase "abc") (string-downcase "ABC"))
          (format t "~a~%" (concatenate 'string "ab" "cd"))
          (format t "~a ~a~%" (string= "a" "a") (string-equal "a" "A"))
          (format t "~a ~a~%" (length "hello") (subseq "hello" 1 3))
          (format t "~a~%" (with-output-to-string (s) (format s "x=~a" 1) (princ :y s)))
          (format t "~a ~s~%" :key :key)
          (format t "~a~%" (symbol-name 'foo))
          (format t "~a~%" (parse-integer "123"))
          (format t "~a ~a~%" (write-to-string :k) (write-to-string "s" :escape nil))
          (format t "~a ~a~%" (search "lo" "hello") (search '(2 3) '(1 2 3)))
          (format t "~a~%" (map 'list #'+ '(1 2) '(10 20))))
    """,
    "loop": """
        (defun main ()
          (format t "~a~%" (loop for i from 1 to 5 collect (* i i)))
          (format t "~a~%" (loop for i from 10 downto 7 collect i))
          (format t "~a~%" (loop for x in '(1 2 3 4) when (evenp x) sum x))
          (format t "~a~%" (loop for x in '(1 2 3) for y = (* x 10) collect (+ x y)))
          (format t "~a~%" (loop for (a b) in '((1 2) (3 4)) collect (* a b)))
          (format t "~a~%" (loop for x in '(1 2 3) thereis (and (> x 1) x)))
          (format t "~a ~a~%" (loop for x in '(1 2) always (> x 0))
                              (loop for x in '(1 2) never (> x 1)))
          (format t "~a~%" (loop named outer for x in '(1 2 3)
                                 do (when (= x 2) (return-from outer (* x 100)))))
          (format t "~a~%" (loop repeat 3 count t))
          (format t "~a~%" (loop for ch across (vector 1 2 3) collect (* ch 2)))
          (format t "~a~%" (mapcar 'abs '(-1 2 -3)))
          (format t "~a~%" (funcall 'max 1 5 2))
          (format t "~a~%" (let ((n 0)) (dotimes (i 4 n) (incf n i)))))
    """,
    "macros": """
        (defmacro my-when (test &body body) `(if ,test (progn ,@body) nil))
        (defmacro swap! (a b)
          (let ((tmp (gensym)))
            `(let ((,tmp ,a)) (setf ,a ,b) (setf ,b ,tmp))))
        (defmacro with-doubled ((var value) &body body)
          `(let ((,var (* 2 ,value))) ,@body))
        (defmacro opt (a &optional (b 5) &key (c 7)) `(list ,a ,b ,c))
        (defmacro whole (&whole form x) `(list ',(car form) ,x))
        (defun main ()
          (format t "~a~%" (my-when t 1 2 3))
          (let ((x 1) (y 2)) (swap! x y) (format t "~a ~a~%" x y))
          (format t "~a~%" (with-doubled (z 21) z))
          (format t "~a ~a~%" (opt 1) (opt 1 2 :c 3))
          (format t "~a~%" (whole 4)))
    """,
    "keywords": """
        (defun f (a &optional (b 10 b-p) &rest more &key (c 1) ((:dee d) 2 d-p) &allow-other-keys)
          (list a b b-p more c d d-p))
        (defun g (&key (x 0) y) (list x y))
        (defun h (&aux (n 3)) n)
        (defun main ()
          (format t "~a~%" (f 1))
          (format t "~a~%" (f 1 2 :dee 4 :c 3 :other 9))
          (format t "~a ~a ~a~%" (g) (g :y 2) (g :x 1 :x 5))
          (format t "~a~%" (h))
          (format t "~a~%" (funcall (lambda (&key (k :none)) k) :k 7))
          (format t "~a~%" (apply #'g '(:y 8))))
    """,
    "multiple_values": """
        (defun two () (values 1 2))
        (defun through () (two))
        (defun early (x) (when x (return-from early (values :a :b))) (values :c :d))
        (defun main ()
          (multiple-value-bind (a b c) (two) (format t "~a ~a ~a~%" a b c))
          (format t "~a~%" (multiple-value-list (through)))
          (format t "~a ~a~%" (multiple-value-list (early t)) (multiple-value-list (early nil)))
          (format t "~a~%" (+ (two) 10))
          (format t "~a~%" (nth-value 1 (two)))
          (format t "~a~%" (multiple-value-list (values)))
          (format t "~a~%" (multiple-value-call #'list (two) (two)))
          (format t "~a ~a~%" (prog1 1 2) (prog2 1 2 3))
          (format t "~a~%" (multiple-value-list (let ((x 1)) (if x (values x 2) 3)))))
    """,
    "conditions": """
        (define-condition my-error (error) ((code :initarg :code :reader code)))
        (defun risky (n) (if (> n 2) (error 'my-error :code n) n))
        (defun main ()
          (format t "~a~%" (handler-case (risky 1) (my-error (e) (code e))))
          (format t "~a~%" (handler-case (risky 5) (my-error (e) (list :code (code e)))))
          (format t "~a~%" (handler-case (error "oops ~a" 1) (error (e) (format nil "~a" e))))
          (format t "~a~%" (handler-case (risky 9) (error () :generic)))
          (format t "~a~%" (handler-case 7 (error () 0) (:no-error (v) (* v 2))))
          (format t "~a~%" (multiple-value-list (ignore-errors (error "x"))))
          (format t "~a~%" (ignore-errors 42))
          (format t "~a~%" (handler-case (assert (= 1 2)) (error () :asserted)))
          (let ((log nil))
            (handler-case (unwind-protect (error "inner") (push :cleaned log))
              (error () (push :handled log)))
            (format t "~a~%" log))
          (format t "~a~%" (block b (unwind-protect (return-from b 1) (format t "cleanup~%")))))
    """,
    "clos": """
        (defclass shape () ((name :initarg :name :initform "shape" :accessor shape-name)))
        (defclass circle (shape) ((r :initarg :r :reader radius)))
        (defclass square (shape) ((side :initarg :side :accessor side)))
        (defgeneric area (s))
        (defmethod area ((s circle)) (* 3 (radius s) (radius s)))
        (defmethod area ((s square)) (* (side s) (side s)))
        (defgeneric describe-shape (s))
        (defmethod describe-shape ((s shape)) (format nil "a ~a" (shape-name s)))
        (defmethod describe-shape ((s circle)) (format nil "round, ~a" (call-next-method)))
        (defmethod kind ((x (eql :a))) :is-a)
        (defmethod kind ((x symbol)) :symbol)
        (defmethod kind ((x integer)) :integer)
        (defmethod kind (x) :other)
        (defun main ()
          (let ((c (make-instance 'circle :r 2 :name "c1"))
                (s (make-instance 'square :side 3)))
            (format t "~a ~a~%" (area c) (area s))
            (format t "~a | ~a~%" (describe-shape c) (describe-shape s))
            (setf (side s) 5)
            (setf (shape-name s) "big")
            (format t "~a ~a ~a~%" (area s) (shape-name s) (slot-value s 'side))
            (setf (slot-value c 'r) 1)
            (format t "~a~%" (area c))
            (format t "~a ~a ~a~%" (typep c 'shape) (typep c 'square) (typep s 'square))
            (format t "~a ~a ~a ~a~%" (kind :a) (kind :b) (kind 1) (kind "x"))))
    """,
    "structs_and_places": """
        (defstruct point (x 0) (y 0))
        (defstruct (robot (:conc-name bot-)) name (arms '(:right)))
        (defun main ()
          (let ((p (make-point :x 1)) (r (make-robot :name "pr2")))
            (incf (point-x p) 10)
            (setf (point-y p) 5)
            (format t "~a ~a ~a~%" (point-x p) (point-y p) (point-p p))
            (push :left (bot-arms r))
            (format t "~a ~a~%" (bot-name r) (bot-arms r))
            (let ((q (copy-point p)))
              (setf (point-x q) 0)
              (format t "~a ~a~%" (point-x p) (point-x q))))
          (let ((l (list 1 2 3)) (pl (list :a 1)) (h (make-hash-table)))
            (setf (car l) :first (nth 2 l) :third)
            (setf (getf pl :b) 2 (getf pl :a) 0)
            (setf (gethash :k h) 1)
            (incf (gethash :k h) 5)
            (push 9 (gethash :list h))
            (pushnew 9 (gethash :list h))
            (pushnew (list 1) (gethash :list h) :test #'equal)
            (pushnew (list 1) (gethash :list h) :test #'equal)
            (format t "~a ~a ~a ~a~%" l pl (gethash :k h) (gethash :list h))
            (format t "~a~%" (multiple-value-list (gethash :missing h)))
            (let ((n 0)) (maphash (lambda (k v) (declare (ignore k v)) (incf n)) h)
              (format t "~a ~a~%" n (hash-table-count h)))))
    """,
    "local_functions_and_binding": """
        (defun main ()
          (flet ((twice (x) (* 2 x)))
            (format t "~a~%" (mapcar #'twice '(1 2 3))))
          (labels ((even? (n) (if (= n 0) t (odd? (1- n))))
                   (odd? (n) (if (= n 0) nil (even? (1- n)))))
            (format t "~a ~a~%" (even? 10) (odd? 7)))
          (flet ((early (x) (when (> x 1) (return-from early :big)) :small))
            (format t "~a ~a~%" (early 1) (early 5)))
          (destructuring-bind (a (b &optional (c 3)) &key d) '(1 (2) :d 4)
            (format t "~a ~a ~a ~a~%" a b c d))
          (format t "~a~%" (typecase "s" (integer :int) (string :str) (t :other)))
          (format t "~a~%" (typecase 1.5 (integer :int) (number :num)))
          (format t "~a~%" (let ((f (complement #'evenp))) (funcall f 3))))
    """,
}


@pytest.mark.parametrize("name", sorted(HAND_WRITTEN))
def test_hand_written_programs_print_the_same(name: str, tmp_path: Path) -> None:
    same(textwrap.dedent(HAND_WRITTEN[name]), tmp_path)


# ---------------------------------------------------------------- generated programs

VARS = ("a", "b", "c")


def _int_expr(depth: int) -> st.SearchStrategy[str]:
    leaf = st.one_of(st.integers(-20, 20).map(str), st.sampled_from(VARS))
    if depth <= 0:
        return leaf
    sub = _int_expr(depth - 1)
    lst = _list_expr(depth - 1)
    return st.one_of(
        leaf,
        st.tuples(st.sampled_from(["+", "-", "*", "max", "min"]), sub, sub).map(
            lambda t: f"({t[0]} {t[1]} {t[2]})"
        ),
        st.tuples(sub, st.integers(1, 7)).map(lambda t: f"(mod {t[0]} {t[1]})"),
        st.tuples(st.sampled_from(["floor", "truncate"]), sub, st.integers(1, 5)).map(
            lambda t: f"(nth-value 1 ({t[0]} {t[1]} {t[2]}))"
        ),
        st.tuples(sub, sub, sub, sub).map(lambda t: f"(if (< {t[0]} {t[1]}) {t[2]} {t[3]})"),
        st.tuples(sub, sub).map(lambda t: f"(let ((a {t[0]})) (+ a {t[1]}))"),
        lst.map(lambda s: f"(length {s})"),
        lst.map(lambda s: f"(reduce #'+ {s} :initial-value 0)"),
        lst.map(lambda s: f"(loop for x in {s} sum (* x 2))"),
        lst.map(lambda s: f"(count-if #'evenp {s})"),
        st.tuples(sub, sub).map(lambda t: f"(kw {t[0]} :scale {t[1]})"),
        sub.map(lambda s: f"(kw {s})"),
        sub.map(lambda s: f"(flet ((sq (x) (* x x))) (sq {s}))"),
        st.tuples(sub, sub).map(
            lambda t: f"(multiple-value-bind (q r) (floor {t[0]} 3) (+ q r {t[1]}))"
        ),
        st.tuples(sub, sub).map(
            lambda t: f'(handler-case (if (> {t[0]} 0) (error "no") {t[1]}) (error () -1))'
        ),
    )


def _list_expr(depth: int) -> st.SearchStrategy[str]:
    ints = st.lists(st.integers(-9, 9), max_size=5).map(
        lambda xs: "'(" + " ".join(map(str, xs)) + ")"
    )
    if depth <= 0:
        return ints
    sub = _list_expr(depth - 1)
    num = _int_expr(depth - 1)
    return st.one_of(
        ints,
        st.tuples(num, num).map(lambda t: f"(list {t[0]} {t[1]})"),
        st.tuples(sub, sub).map(lambda t: f"(append {t[0]} {t[1]})"),
        sub.map(lambda s: f"(reverse {s})"),
        sub.map(lambda s: f"(remove-if #'oddp {s})"),
        sub.map(lambda s: f"(sort (copy-list {s}) #'<)"),
        sub.map(lambda s: f"(mapcar (lambda (x) (- x 1)) {s})"),
        sub.map(lambda s: f"(loop for x in {s} when (plusp x) collect x)"),
        sub.map(lambda s: f"(remove-duplicates {s})"),
        st.tuples(num, sub).map(lambda t: f"(cons {t[0]} {t[1]})"),
        sub.map(lambda s: f"(cdr {s})"),
    )


GENERATED_PRELUDE = """
(defun kw (x &key (scale 1 scale-p)) (if scale-p (* x scale) (+ x 100)))
"""


@settings(
    derandomize=True,
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    exprs=st.lists(st.one_of(_int_expr(3), _list_expr(3)), min_size=10, max_size=10),
    values=st.tuples(st.integers(-5, 5), st.integers(-5, 5), st.integers(-5, 5)),
)
def test_generated_programs_print_the_same(
    exprs: list[str], values: tuple[int, int, int], tmp_path: Path
) -> None:
    lines = "\n".join(f'    (format t "~a~%" {e})' for e in exprs)
    a, b, c = values
    text = f"{GENERATED_PRELUDE}\n(defun main ()\n  (let ((a {a}) (b {b}) (c {c}))\n{lines}))\n"
    same(text, tmp_path)
