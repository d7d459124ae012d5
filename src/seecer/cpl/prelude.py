"""The Common Lisp library functions that call functions (`remove-if`, `reduce`, `sort`,
`mapc`, ...) and the keyword-argument forms of the list functions (`:test`, `:key`),
written in Lisp and expanded with the program.

Written in the plan language itself they need nothing of either interpreter: the
symbolic one runs them like plan code (a symbolic element passes through, a test on
it splits or merges as anywhere).  `definitions` adds to a program only what it
mentions, directly or through other prelude definitions, and does not define itself.
"""

from __future__ import annotations

from functools import cache

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, SList, Symbol, head_name
from seecer.cpl.lowering import nargs
from seecer.cpl.reader import read_text
from seecer.cpl.scope import Scope
from seecer.cpl.specials import special
from seecer.cpl.toplevel import DEFUNS, GLOBAL_DEFS

PRELUDE = """
(defconstant pi 3.141592653589793d0)
(defconstant most-positive-fixnum 4611686018427387903)
(defconstant most-negative-fixnum -4611686018427387904)
(defvar *standard-output* t)
(defvar *error-output* t)
(defvar *trace-output* t)

(defun %key (key x) (if key (funcall key x) x))
(defun %test (test test-not a b)
  (cond (test (funcall test a b))
        (test-not (not (funcall test-not a b)))
        (t (eql a b))))
(defun %any-null (lists) (dolist (l lists nil) (when (null l) (return t))))
(defun %map (function lists)
  (let ((acc nil))
    (loop until (%any-null lists)
          do (push (apply function (mapcar #'car lists)) acc)
             (setf lists (mapcar #'cdr lists)))
    (reverse acc)))

(defun mapc (function list &rest more) (%map function (cons list more)) list)
(defun mapcan (function list &rest more) (apply #'append (%map function (cons list more))))
(defun map (result-type function sequence &rest more)
  (coerce (%map function (cons (coerce sequence 'list)
                               (mapcar (lambda (s) (coerce s 'list)) more)))
          (or result-type 'list)))
(defun maplist (function list) (loop for tail on list collect (funcall function tail)))
(defun remove-if (predicate list &key key)
  (loop for x in list unless (funcall predicate (%key key x)) collect x))
(defun remove-if-not (predicate list &key key)
  (loop for x in list when (funcall predicate (%key key x)) collect x))
(defun delete-if (predicate list &key key) (remove-if predicate list :key key))
(defun delete-if-not (predicate list &key key) (remove-if-not predicate list :key key))
(defun find-if (predicate list &key key)
  (dolist (x list nil) (when (funcall predicate (%key key x)) (return x))))
(defun find-if-not (predicate list &key key)
  (dolist (x list nil) (unless (funcall predicate (%key key x)) (return x))))
(defun position-if (predicate list &key key)
  (let ((i 0))
    (dolist (x list nil)
      (when (funcall predicate (%key key x)) (return i))
      (incf i))))
(defun count-if (predicate list &key key)
  (let ((n 0))
    (dolist (x list n) (when (funcall predicate (%key key x)) (incf n)))))
(defun member-if (predicate list &key key)
  (loop for tail on list when (funcall predicate (%key key (car tail))) return tail))
(defun assoc-if (predicate alist &key key)
  (dolist (e alist nil) (when (and e (funcall predicate (%key key (car e)))) (return e))))
(defun some (predicate list &rest more)
  (let ((lists (cons list more)))
    (loop until (%any-null lists)
          do (let ((v (apply predicate (mapcar #'car lists)))) (when v (return-from some v)))
             (setf lists (mapcar #'cdr lists)))
    nil))
(defun every (predicate list &rest more)
  (let ((lists (cons list more)))
    (loop until (%any-null lists)
          do (unless (apply predicate (mapcar #'car lists)) (return-from every nil))
             (setf lists (mapcar #'cdr lists)))
    t))
(defun notany (predicate list &rest more) (not (apply #'some predicate list more)))
(defun notevery (predicate list &rest more) (not (apply #'every predicate list more)))
(defun reduce (function sequence &key key from-end (initial-value nil initial-value-p))
  (let ((items (mapcar (lambda (x) (%key key x)) sequence)))
    (when from-end (setf items (reverse items)))
    (if (and (null items) (not initial-value-p))
        (funcall function)
        (let ((acc (if initial-value-p initial-value (car items))))
          (dolist (x (if initial-value-p items (cdr items)) acc)
            (setf acc (if from-end (funcall function x acc) (funcall function acc x))))))))
(defun %merge-lists (a b predicate key)
  (let ((acc nil))
    (loop while (and a b)
          do (if (funcall predicate (%key key (car b)) (%key key (car a)))
                 (push (pop b) acc)
                 (push (pop a) acc)))
    (append (reverse acc) a b)))
(defun stable-sort (sequence predicate &key key)
  (let ((n (length sequence)))
    (if (< n 2)
        sequence
        (let ((half (floor n 2)))
          (%merge-lists (stable-sort (subseq sequence 0 half) predicate :key key)
                        (stable-sort (subseq sequence half) predicate :key key)
                        predicate key)))))
(defun sort (sequence predicate &key key) (stable-sort sequence predicate :key key))
(defun maphash (function table)
  (dolist (e (%hash-entries table) nil) (funcall function (car e) (cadr e))))
(defun complement (function) (lambda (&rest args) (not (apply function args))))
(defun constantly (value) (lambda (&rest args) (declare (ignore args)) value))
(defun subsetp (a b &key key test test-not)
  (dolist (x a t)
    (unless (%member-keyed (%key key x) b :key key :test test :test-not test-not)
      (return nil))))

(defun %member-keyed (item list &key key test test-not)
  (loop for tail on list when (%test test test-not item (%key key (car tail))) return tail))
(defun %assoc-keyed (item alist &key key test test-not)
  (dolist (e alist nil)
    (when (and e (%test test test-not item (%key key (car e)))) (return e))))
(defun %find-keyed (item list &key key test test-not)
  (dolist (x list nil) (when (%test test test-not item (%key key x)) (return x))))
(defun %position-keyed (item list &key key test test-not)
  (let ((i 0))
    (dolist (x list nil)
      (when (%test test test-not item (%key key x)) (return i))
      (incf i))))
(defun %count-keyed (item list &key key test test-not)
  (let ((n 0))
    (dolist (x list n) (when (%test test test-not item (%key key x)) (incf n)))))
(defun %remove-keyed (item list &key key test test-not)
  (loop for x in list unless (%test test test-not item (%key key x)) collect x))
(defun %remove-duplicates-keyed (list &key key test test-not)
  (loop for tail on list
        unless (%member-keyed (%key key (car tail)) (cdr tail) :key key :test test
                              :test-not test-not)
          collect (car tail)))
(defun %union-keyed (a b &key key test test-not)
  (append a (loop for y in b
                  unless (%member-keyed (%key key y) a :key key :test test :test-not test-not)
                    collect y)))
(defun %intersection-keyed (a b &key key test test-not)
  (loop for x in a
        when (%member-keyed (%key key x) b :key key :test test :test-not test-not)
          collect x))
(defun %set-difference-keyed (a b &key key test test-not)
  (loop for x in a
        unless (%member-keyed (%key key x) b :key key :test test :test-not test-not)
          collect x))
(defun %adjoin-keyed (item list &key key test test-not)
  (if (%member-keyed (%key key item) list :key key :test test :test-not test-not)
      list
      (cons item list)))
"""

#: list function -> (arguments of its builtin form, its keyword-argument prelude function)
KEYED = {
    "MEMBER": (2, "%MEMBER-KEYED"),
    "ASSOC": (2, "%ASSOC-KEYED"),
    "FIND": (2, "%FIND-KEYED"),
    "POSITION": (2, "%POSITION-KEYED"),
    "COUNT": (2, "%COUNT-KEYED"),
    "REMOVE": (2, "%REMOVE-KEYED"),
    "DELETE": (2, "%REMOVE-KEYED"),
    "REMOVE-DUPLICATES": (1, "%REMOVE-DUPLICATES-KEYED"),
    "DELETE-DUPLICATES": (1, "%REMOVE-DUPLICATES-KEYED"),
    "UNION": (2, "%UNION-KEYED"),
    "INTERSECTION": (2, "%INTERSECTION-KEYED"),
    "SET-DIFFERENCE": (2, "%SET-DIFFERENCE-KEYED"),
    "ADJOIN": (2, "%ADJOIN-KEYED"),
    "PUSHNEW": (2, "%ADJOIN-KEYED"),
}
_BASE = {"DELETE": "REMOVE", "DELETE-DUPLICATES": "REMOVE-DUPLICATES"}


@cache
def _definitions() -> dict[str, Form]:
    out: dict[str, Form] = {}
    for form in read_text(PRELUDE, "<prelude>"):
        assert isinstance(form, SList) and isinstance(form.items[1], Symbol)
        out[form.items[1].name] = form
    return out


def _symbols(form: Form, out: set[str]) -> None:
    if isinstance(form, Symbol):
        out.add(form.name)
    elif isinstance(form, SList):
        for item in form.items:
            _symbols(item, out)


def _defined(forms: list[Form]) -> set[str]:
    names = set()
    for form in forms:
        if isinstance(form, SList) and len(form.items) > 1 and isinstance(form.items[1], Symbol):
            if head_name(form) in DEFUNS + GLOBAL_DEFS:
                names.add(form.items[1].name)
    return names


def definitions(forms: list[Form]) -> list[Form]:
    """The prelude definitions `forms` need, in prelude order."""
    table = _definitions()
    own = _defined(forms)
    wanted: set[str] = set()
    todo: set[str] = set()
    for form in forms:
        _symbols(form, todo)
    while todo:
        name = todo.pop()
        keyed = KEYED.get(name)
        if keyed is not None and keyed[1] not in wanted:
            todo.add(keyed[1])
        if name in wanted or name not in table or name in own:
            continue
        wanted.add(name)
        _symbols(table[name], todo)
    return [form for name, form in table.items() if name in wanted]


@special(*(name for name in KEYED if name != "PUSHNEW"))
def _keyed(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """`(member x list)` is the builtin; with `:test` / `:key` the prelude function."""
    name = head_name(form)
    assert name is not None
    arity, keyed = KEYED[name]
    args = nargs(form, arity, None)
    target = _BASE.get(name, name) if len(args) == arity else keyed
    return ex.call(Symbol(target, None, form.items[0].span), args, scope, form)
