"""Common Lisp packages: `defpackage`, `in-package`, and per-package symbol resolution.

The reader keeps a symbol's prefix as written; this pass decides, as Common Lisp does,
which package each symbol belongs to (its home): a qualified `pkg:sym` / `pkg::sym` in
the package `pkg` names, an unqualified one in the current package, where it is found
among the package's own symbols (interned, imported, shadowing), then among the
exported symbols of the packages it uses, and is otherwise interned there.

`MODELLED` is the one table of the CRAM (and CL) packages seecer knows: their names,
nicknames and the symbols of theirs that seecer implements.  A package named by
`in-package` or a prefix but never defined in the files read is *open*: it uses CL and
every modelled package (so plans written without their `package.lisp` still mean what
their author meant).  `cl-user`, where every file starts, is open too.

The expander works on names, so each symbol gets a canonical name: its bare name, unless
it is a symbol of a package of the plan that is *defined* there (a function, macro or
global) while another symbol of the same name exists (in another package of the plan,
or as one of seecer's built-ins): then it is `PKG::NAME`.  So a plan's own `make-pose`
and `cl-transforms:make-pose` are different functions, and `(defun park-arms ()
(pp-plans::park-arms))` calls the other package's function, not itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from seecer.cpl.errors import CplError
from seecer.cpl.forms import UNINTERNED, Form, Keyword, SList, String, Symbol, head_name, show

_CL_NAMES = """
&allow-other-keys &aux &body &environment &key &optional &rest &whole * + - / /= 1+ 1- < <= = > >=
abs acons adjoin and append apply aref array arrayp ash assert assoc assoc-if atom boole
block boundp break butlast caar cadr car case catch ccase cdar cddr cdr ceiling char char=
character characterp check-type class class-of coerce complement cond condition conjugate
cons consp constantly copy-list copy-seq copy-tree count count-if cos ctypecase decf declaim
declare defclass defconstant defgeneric define-condition defmacro defmethod defpackage
defparameter defsetf defstruct deftype defun defvar delete delete-if destructuring-bind do
do* documentation dolist dotimes double-float dynamic-extent ecase elt endp eq eql equal
equalp error etypecase eval eval-when evenp every exp export expt fboundp fdefinition
find find-if find-if-not first flet float floatp floor fmakunbound format fourth funcall
function functionp gensym get getf gethash go handler-bind handler-case hash-table
identity if ignorable ignore ignore-errors import in-package incf inline integer integerp
intern intersection keyword keywordp labels lambda last ldiff length let let* list list*
listp load locally log logand logior loop macrolet make-array make-condition
make-hash-table make-instance make-list make-string mapc mapcan mapcar mapcon maphash
mapl maplist max member member-if merge min minusp mismatch mod multiple-value-bind
multiple-value-call multiple-value-list multiple-value-prog1 nconc nil not notany notevery
nreverse nth nth-value nthcdr null number numberp oddp optimize or otherwise package pi
plusp pop position position-if prin1 princ print prog prog1 prog2 progn progv psetf psetq
push pushnew quote random rassoc rational rationalp read real realp reduce rem remf remhash
remove remove-duplicates remove-if remove-if-not rest return return-from reverse round
rplaca rplacd search second sequence set set-difference setf setq signal sin single-float
sixth slot-boundp slot-value some sort special sqrt stable-sort step string string-downcase
string-equal string-upcase string= stringp sublis subseq subsetp subst substitute
symbol symbol-function symbol-name symbol-value symbolp t tagbody tan terpri the third throw
time truncate type type-of typecase typep union unless unwind-protect values vector
vector-push-extend warn when with-accessors with-open-file with-output-to-string
with-slots write write-string write-line y-or-n-p zerop fifth seventh eighth ninth tenth
standard-object structure-object call-next-method next-method-p initialize-instance
slot-exists-p make-symbol symbol-package string-trim concatenate char-code code-char
parse-integer read-from-string write-to-string prin1-to-string princ-to-string every
serious-condition simple-error type-error warning condition-type simple-condition
""".split()

#: name -> (nicknames, the symbols seecer implements in it, the packages it uses)
MODELLED: dict[str, tuple[tuple[str, ...], frozenset[str], tuple[str, ...]]] = {
    "COMMON-LISP": (("CL",), frozenset(n.upper() for n in _CL_NAMES), ()),
    "KEYWORD": ((), frozenset(), ()),
    "CRAM-LANGUAGE": (
        ("CPL", "CRAM-LANGUAGE-IMPLEMENTATION", "CPL-IMPL"),
        frozenset(
            "PAR SEQ PURSUE TRY-IN-ORDER TRY-ALL WITH-FAILURE-HANDLING RETRY FAIL "
            "WITH-RETRY-COUNTERS DO-RETRY RESET-COUNTER GET-COUNTER TOP-LEVEL WITH-TAGS "
            "MAKE-FLUENT VALUE WAIT-FOR WHENEVER PULSED FL-FUNCALL SLEEP DEF-CRAM-FUNCTION "
            "DEF-TOP-LEVEL-CRAM-FUNCTION DEF-PLAN PLAN-FAILURE SIMPLE-PLAN-FAILURE "
            "COMPOSITE-FAILURE COMPOSITE-FAILURES PAR-LOOP PARTIAL-ORDER ON-FAIL "
            "WITH-TASK-SUSPENDED FL-AND FL-OR FL-NOT FL< FL> FL= FL+ FL- FL* FL/ FL-EQ "
            "FL-EQL FL-MEMBER FL-APPLY FL-PULSED FL-VALUE-CHANGED".split()
        ),
        ("COMMON-LISP",),
    ),
    "CRAM-DESIGNATORS": (
        ("DESIG",),
        frozenset(
            "A AN THE ALL WHEN DESIG-PROP-VALUE COPY-DESIGNATOR DESIGNATOR REFERENCE "
            "RESOLVE-DESIGNATOR MAKE-DESIGNATOR CURRENT-DESIG NEXT-SOLUTION EQUATE "
            "DESIG-EQUAL PROPERTIES DESIGNATOR-ERROR".split()
        ),
        ("COMMON-LISP",),
    ),
    "CRAM-EXECUTIVE": (("EXE",), frozenset({"PERFORM"}), ("COMMON-LISP",)),
    "CL-TRANSFORMS": (
        ("CL-TF", "TF-TRANSFORMS"),
        frozenset(
            "MAKE-3D-VECTOR MAKE-QUATERNION MAKE-IDENTITY-ROTATION MAKE-POSE "
            "MAKE-IDENTITY-POSE X Y Z W TRANSLATION ORIGIN ORIENTATION ROTATION".split()
        ),
        ("COMMON-LISP",),
    ),
    "CL-TRANSFORMS-STAMPED": (
        ("CL-TF2",),
        frozenset({"MAKE-POSE-STAMPED", "FRAME-ID", "STAMP"}),
        ("COMMON-LISP", "CL-TRANSFORMS"),
    ),
    "CRAM-TF": ((), frozenset(), ("COMMON-LISP",)),
    "ROSLISP": (("ROS",), frozenset({"WITH-FIELDS"}), ("COMMON-LISP",)),
    "ROSLISP-UTILITIES": (("RUTILS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PROLOG": (("PROLOG",), frozenset({"DEF-FACT-GROUP", "<-"}), ("COMMON-LISP",)),
    "CRAM-BULLET-REASONING": (("BTR",), frozenset(), ("COMMON-LISP",)),
    "CRAM-BULLET-REASONING-UTILITIES": (("BTR-UTILS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-BULLET-REASONING-BELIEF-STATE": (("BTR-BELIEF",), frozenset(), ("COMMON-LISP",)),
    "CRAM-ROBOT-INTERFACES": (("ROB-INT",), frozenset(), ("COMMON-LISP",)),
    "CRAM-MANIPULATION-INTERFACES": (("MAN-INT",), frozenset(), ("COMMON-LISP",)),
    "CRAM-OBJECT-INTERFACES": (("OBJ-INT",), frozenset(), ("COMMON-LISP",)),
    "CRAM-COMMON-FAILURES": (("COMMON-FAIL",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PROJECTION": (("PROJ",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PROJECTION-REASONING": (("PROJ-REASONING",), frozenset(), ("COMMON-LISP",)),
    "CRAM-URDF-PROJECTION": (("URDF-PROJ",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PROCESS-MODULES": (("CPM",), frozenset(), ("COMMON-LISP",)),
    "CRAM-OCCASIONS-EVENTS": (("COE",), frozenset(), ("COMMON-LISP",)),
    "CRAM-UTILITIES": (("CUT",), frozenset(), ("COMMON-LISP",)),
    "CRAM-LOCATION-COSTMAP": (("LOCATION-COSTMAP", "COSTMAP"), frozenset(), ("COMMON-LISP",)),
    "CRAM-OBJECT-KNOWLEDGE": (("OBJECTS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-MOBILE-PICK-PLACE-PLANS": (("PP-PLANS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-FETCH-DELIVER-PLANS": (("FD-PLANS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PR2-PROCESS-MODULES": (("PR2-PMS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-COMMON-DESIGNATORS": (("COMMON-DESIG",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PHYSICS-UTILS": (("PHYSICS-UTILS",), frozenset(), ("COMMON-LISP",)),
    "CRAM-PR2-DESCRIPTION": (("PR2-DESCR",), frozenset(), ("COMMON-LISP",)),
}

#: Every modelled package that an open package uses.
_OPEN_USES = tuple(name for name in MODELLED if name != "KEYWORD")

#: Forms that define the name in their second position.
DEFINERS = frozenset(
    "DEFUN DEFMACRO DEF-CRAM-FUNCTION DEF-TOP-LEVEL-CRAM-FUNCTION DEFGENERIC DEFMETHOD "
    "DEFVAR DEFPARAMETER DEFCONSTANT DEFSTRUCT DEFCLASS DEF-FACT-GROUP".split()
)


@dataclass
class Package:
    """One package: its names, the packages it uses, its own symbols and exports."""

    name: str
    nicknames: tuple[str, ...] = ()
    uses: list[str] = field(default_factory=list)
    own: dict[str, str] = field(default_factory=dict)  # symbol name -> home package
    exports: set[str] = field(default_factory=set)
    modelled: bool = False
    defined: bool = False  # by a defpackage in the files read


class Packages:
    """The package system of one program (the modelled packages plus the plan's)."""

    def __init__(self) -> None:
        self.packages: dict[str, Package] = {}
        self.names: dict[str, str] = {}  # name or nickname -> canonical name
        for name, (nicks, exports, uses) in MODELLED.items():
            self._add(Package(name, nicks, list(uses), {}, set(exports), modelled=True))
        self._add(Package("COMMON-LISP-USER", ("CL-USER",), list(_OPEN_USES)))

    def _add(self, package: Package) -> None:
        self.packages[package.name] = package
        for n in (package.name, *package.nicknames):
            self.names[n] = package.name

    def find(self, name: str) -> Package | None:
        canonical = self.names.get(name.upper())
        return self.packages[canonical] if canonical else None

    def ensure(self, name: str) -> Package:
        """The package `name`, made open if the files read never define it."""
        found = self.find(name)
        if found is not None:
            return found
        package = Package(name.upper(), (), list(_OPEN_USES))
        self._add(package)
        return package

    def home(self, package: Package, name: str, qualified: bool = False) -> str:
        """The home package of the symbol `name` as read in `package`."""
        if name in package.own:
            return package.own[name]
        for used in package.uses:
            other = self.packages.get(used)
            if other is not None and name in other.exports:
                return self.home(other, name)
        if package.modelled and not qualified:
            return package.name
        package.own[name] = package.name
        return package.name

    # ------------------------------------------------------------ defpackage

    def defpackage(self, form: SList) -> None:
        """Register a `defpackage` form (options as CL defines them)."""
        if len(form.items) < 2:
            raise CplError("DEFPACKAGE needs a package name", form.span)
        name = designator_name(form.items[1])
        existing = self.find(name)
        if existing is not None and existing.modelled and existing.exports:
            return  # seecer's model of that package stands
        package = existing or Package(name)
        package.uses = []
        package.defined = True
        package.modelled = False
        if existing is None:
            self._add(package)
        used: list[str] = []
        for option in form.items[2:]:
            if not isinstance(option, SList) or not option.items:
                raise CplError("a DEFPACKAGE option must be a list", option.span)
            key = option.items[0]
            kind = key.name if isinstance(key, Keyword) else ""
            args = option.items[1:]
            if kind == "USE":
                used.extend(designator_name(a) for a in args)
            elif kind == "NICKNAMES":
                nicks = tuple(designator_name(a) for a in args)
                package.nicknames += nicks
                for n in nicks:
                    self.names[n] = package.name
            elif kind == "EXPORT":
                package.exports.update(designator_name(a) for a in args)
            elif kind == "SHADOW":
                for a in args:
                    package.own[designator_name(a)] = package.name
            elif kind in ("IMPORT-FROM", "SHADOWING-IMPORT-FROM"):
                if not args:
                    raise CplError(f":{kind.lower()} needs a package name", option.span)
                source = self.ensure(designator_name(args[0]))
                for a in args[1:]:
                    sym = designator_name(a)
                    package.own[sym] = self.home(source, sym, qualified=True)
            elif kind in ("DOCUMENTATION", "SIZE", "LOCAL-NICKNAMES", "INTERN", "LOCK"):
                continue
            else:
                shown = f":{kind}" if kind else show(key)
                raise CplError(f"unsupported DEFPACKAGE option {shown}", option.span)
        for u in used or ["COMMON-LISP"]:
            package.uses.append(self.ensure(u).name)


def designator_name(form: Form) -> str:
    """The name a string designator (`:foo`, `#:foo`, `"FOO"`, `foo`) stands for."""
    if isinstance(form, Keyword):
        return form.name
    if isinstance(form, Symbol):
        return form.name
    if isinstance(form, String):
        return form.value
    raise CplError("expected a package or symbol name", form.span)


@dataclass
class Resolved:
    """The forms of every file with symbols resolved, and how to name entry functions."""

    forms: list[Form]
    packages: Packages
    current: str  # the package of the last file read, after its last in-package
    canonical: dict[tuple[str, str], str]  # (home, name) -> canonical name, when qualified

    def function_name(self, text: str) -> str:
        """The canonical name of `--entry TEXT` (`pkg::name`, or in the last package)."""
        upper = text.upper()
        pkg_name, sep, name = upper.partition(":")
        if sep:
            name = name.lstrip(":")
            package = self.packages.find(pkg_name)
            if package is None:
                return upper
        else:
            name = upper
            package = self.packages.packages[self.current]
        home = self._lookup(package, name)
        return self.canonical.get((home, name), name)

    def _lookup(self, package: Package, name: str) -> str:
        if name in package.own:
            return package.own[name]
        for used in package.uses:
            other = self.packages.packages.get(used)
            if other is not None and name in other.exports:
                return self._lookup(other, name)
        return package.name


def resolve(files: Sequence[Sequence[Form]], implemented: frozenset[str]) -> Resolved:
    """Resolve the symbols of every file's forms (in order); `implemented` are the names
    seecer implements itself (built-ins and special forms)."""
    packages = Packages()
    homes: dict[int, str] = {}  # id of a symbol read -> its home package
    by_name: dict[str, set[str]] = {}  # symbol name -> the homes it occurs with
    defined: set[tuple[str, str]] = set()
    _shadow_definitions(files, packages)
    current = "COMMON-LISP-USER"
    for forms in files:
        current = "COMMON-LISP-USER"  # `load` rebinds *package* for each file
        for form in forms:
            head = head_name(form)
            if head == "DEFPACKAGE":
                assert isinstance(form, SList)
                packages.defpackage(form)
                continue
            if head == "IN-PACKAGE":
                assert isinstance(form, SList)
                if len(form.items) != 2:
                    raise CplError("IN-PACKAGE takes one package name", form.span)
                current = packages.ensure(designator_name(form.items[1])).name
                continue
            _homes(form, packages, packages.packages[current], homes, by_name)
            target = _defined_name(form)
            if target is not None and id(target) in homes:
                defined.add((homes[id(target)], target.name))
    canonical: dict[tuple[str, str], str] = {}
    for home, name in defined:
        if packages.packages[home].modelled:
            continue
        if name in implemented or len(by_name.get(name, ())) > 1:
            canonical[(home, name)] = f"{home}::{name}"
    flat = [_rename(f, homes, canonical) for forms in files for f in forms]
    return Resolved(flat, packages, current, canonical)


def _shadow_definitions(files: Sequence[Sequence[Form]], packages: Packages) -> None:
    """In an open package, a name the files define (unqualified, not a CL symbol) is the
    package's own symbol, as its real `defpackage` would make it: an open package uses
    every modelled one only to find what the plan does not define itself."""
    cl = packages.packages["COMMON-LISP"].exports
    for forms in files:
        current = "COMMON-LISP-USER"
        for form in forms:
            head = head_name(form)
            if head == "IN-PACKAGE" and isinstance(form, SList) and len(form.items) == 2:
                name = designator_name(form.items[1])
                known = packages.find(name)
                current = known.name if known is not None else name.upper()
                continue
            target = _defined_name(form)
            if target is None or target.package is not None or target.name in cl:
                continue
            known = packages.find(current)
            if known is not None and (known.defined or known.modelled):
                continue
            package = packages.ensure(current)
            package.own.setdefault(target.name, package.name)


def _defined_name(form: Form) -> Symbol | None:
    """The symbol a top-level definition defines, if `form` is one."""
    if head_name(form) not in DEFINERS or not isinstance(form, SList) or len(form.items) < 2:
        return None
    target = form.items[1]
    if isinstance(target, SList) and target.items:  # (defstruct (name options...))
        target = target.items[0]
    return target if isinstance(target, Symbol) else None


def _homes(
    form: Form,
    packages: Packages,
    package: Package,
    homes: dict[int, str],
    by_name: dict[str, set[str]],
) -> None:
    """Record the home package of every symbol in `form`, read in `package`."""
    if isinstance(form, Symbol):
        if form.package == UNINTERNED or form.name in ("NIL", "T"):
            return
        if form.package is None:
            home = packages.home(package, form.name)
        else:
            home = packages.home(packages.ensure(form.package), form.name, qualified=True)
        homes[id(form)] = home
        by_name.setdefault(form.name, set()).add(home)
    elif isinstance(form, SList):
        for item in form.items:
            _homes(item, packages, package, homes, by_name)
        if form.tail is not None:
            _homes(form.tail, packages, package, homes, by_name)


def _rename(form: Form, homes: dict[int, str], canonical: dict[tuple[str, str], str]) -> Form:
    """`form` with the qualified canonical names in place; other symbols as read."""
    if isinstance(form, Symbol):
        home = homes.get(id(form))
        qualified = canonical.get((home, form.name)) if home is not None else None
        return form if qualified is None else Symbol(qualified, None, form.span)
    if isinstance(form, SList):
        items = tuple(_rename(i, homes, canonical) for i in form.items)
        tail = None if form.tail is None else _rename(form.tail, homes, canonical)
        if tail is form.tail and all(a is b for a, b in zip(items, form.items, strict=True)):
            return form
        return SList(items, form.span, tail)
    return form
