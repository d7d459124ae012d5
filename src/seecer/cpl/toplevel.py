"""The forms allowed only at top level: one list, so every pass agrees on it.

`language.normalize` translates or drops them, `expand.Expander.program` declares the
definitions, and `specials.py` registers every one of them as a special form that
raises the same located error wherever else it appears (`DEFVAR is only allowed at top
level`, `DEFCONSTANT is only allowed at top level`, ...).
"""

from __future__ import annotations

#: definitions of functions, declared by the expander
DEFUNS = ("DEFUN", "DEF-CRAM-FUNCTION", "DEF-TOP-LEVEL-CRAM-FUNCTION")
#: definitions of global (special) variables, declared by the expander
GLOBAL_DEFS = ("DEFPARAMETER", "DEFVAR", "DEFCONSTANT")
#: definitions `language.normalize` translates into defuns and globals
TRANSLATED = ("DEFMACRO", "DEFCLASS", "DEFGENERIC", "DEFMETHOD", "DEFSTRUCT", "DEFINE-CONDITION")
#: read for their effect on names (`packages.py`) or not at all, and then dropped
IGNORED = ("IN-PACKAGE", "DEFPACKAGE", "DECLAIM", "DEFTYPE", "PROCLAIM")

TOP_LEVEL_ONLY = DEFUNS + GLOBAL_DEFS + TRANSLATED + IGNORED
