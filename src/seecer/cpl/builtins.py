"""The builtin functions a plan may call, with their arities (checked at expand time).

The table says nothing of how a builtin is computed; the concrete interpreter and the
symbolic executor each implement every name listed here.
"""

from __future__ import annotations

ANY = None  # no upper bound

#: name -> (minimum, maximum or None) number of arguments
BUILTINS: dict[str, tuple[int, int | None]] = {
    # lists
    "LIST": (0, ANY),
    "CONS": (2, 2),
    "CAR": (1, 1),
    "CDR": (1, 1),
    "FIRST": (1, 1),
    "SECOND": (1, 1),
    "THIRD": (1, 1),
    "REST": (1, 1),
    "LAST": (1, 1),
    "NTH": (2, 2),
    "APPEND": (0, ANY),
    "REVERSE": (1, 1),
    "LENGTH": (1, 1),
    "MEMBER": (2, 2),
    "REMOVE": (2, 2),
    "ASSOC": (2, 2),
    "NULL": (1, 1),
    "ENDP": (1, 1),
    "LISTP": (1, 1),
    "CONSP": (1, 1),
    # predicates and equality
    "NOT": (1, 1),
    "EQ": (2, 2),
    "EQL": (2, 2),
    "EQUAL": (2, 2),
    "NUMBERP": (1, 1),
    "SYMBOLP": (1, 1),
    "KEYWORDP": (1, 1),
    "STRINGP": (1, 1),
    "ZEROP": (1, 1),
    "PLUSP": (1, 1),
    "MINUSP": (1, 1),
    "IDENTITY": (1, 1),
    # arithmetic
    "+": (0, ANY),
    "-": (1, ANY),
    "*": (0, ANY),
    "/": (1, ANY),
    "<": (1, ANY),
    ">": (1, ANY),
    "<=": (1, ANY),
    ">=": (1, ANY),
    "=": (1, ANY),
    "/=": (1, ANY),
    "MIN": (1, ANY),
    "MAX": (1, ANY),
    "ABS": (1, 1),
    "1+": (1, 1),
    "1-": (1, 1),
    "MOD": (2, 2),
    # designators
    "DESIG-PROP-VALUE": (2, 2),
    "COPY-DESIGNATOR": (1, 3),
    # cl-transforms
    "MAKE-3D-VECTOR": (3, 3),
    "MAKE-QUATERNION": (4, 4),
    "MAKE-IDENTITY-ROTATION": (0, 0),
    "MAKE-POSE": (2, 2),
    "MAKE-IDENTITY-POSE": (0, 0),
    "MAKE-POSE-STAMPED": (4, 4),
    "X": (1, 1),
    "Y": (1, 1),
    "Z": (1, 1),
    "W": (1, 1),
    "TRANSLATION": (1, 1),
    "ORIGIN": (1, 1),
    "ORIENTATION": (1, 1),
    "ROTATION": (1, 1),
    "FRAME-ID": (1, 1),
}


def arity_text(name: str) -> str:
    """`2`, `1 to 3` or `at least 1`, for error messages."""
    low, high = BUILTINS[name]
    if high is None:
        return f"at least {low}"
    return str(low) if low == high else f"{low} to {high}"
