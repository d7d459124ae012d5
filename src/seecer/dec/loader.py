"""Expands `load` statements into one flat statement list.

`load X` is resolved relative to the including file's directory, then each
include directory, then the current working directory, then the built-in
foundations shipped in `seecer/dec/foundations/`.  A file loaded twice is
included once (as the DEC reasoner does); a load cycle is an error.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from seecer.dec.errors import LoadError
from seecer.dec.parser import parse_text
from seecer.dec.syntax import LoadDecl, Span, Statement
from seecer.source import SourceError, read_source

__all__ = ["LoadedProgram", "load_program", "FOUNDATIONS_DIR"]

FOUNDATIONS_DIR = Path(__file__).parent / "foundations"
_FOUNDATIONS_PREFIX = "foundations/"


@dataclass
class LoadedProgram:
    """The statements of a program with its loads expanded, and the files read, in order."""

    statements: list[Statement] = field(default_factory=list)
    files: list[str] = field(default_factory=list)


def load_program(path: str, include_dirs: Sequence[str] = ()) -> LoadedProgram:
    """Parse `path` and recursively replace each `load` by the loaded file's statements."""
    loader = _Loader(tuple(include_dirs))
    loader.load(Path(path), str(path), None)
    return loader.program


def candidates(target: str, including_dir: Path | None, include_dirs: Sequence[str]) -> list[Path]:
    """The places where `load target` is looked for, in order."""
    if Path(target).is_absolute():
        return [Path(target)]
    places: list[Path] = []
    if including_dir is not None:
        places.append(including_dir / target)
    places.extend(Path(d) / target for d in include_dirs)
    places.append(Path(target))  # relative to the current working directory
    builtin = (
        target[len(_FOUNDATIONS_PREFIX) :] if target.startswith(_FOUNDATIONS_PREFIX) else target
    )
    places.append(FOUNDATIONS_DIR / builtin)
    return places


class _Loader:
    """Depth-first expansion state: files done, files in progress, output."""

    def __init__(self, include_dirs: tuple[str, ...]) -> None:
        self.include_dirs = include_dirs
        self.program = LoadedProgram()
        self.done: set[str] = set()
        self.active: list[str] = []

    def load(self, path: Path, shown: str, at: Span | None) -> None:
        """Append the statements of `path` (shown as `shown` in spans), expanding its loads."""
        key = _key(path)
        if key in self.active:
            chain = " -> ".join([*self.active[self.active.index(key) :], key])
            raise LoadError(f"load cycle: {chain}", at)
        if key in self.done:
            return
        try:
            text = read_source(path)
        except SourceError as exc:
            if at is None and exc.span is not None:  # the main file: show the bad byte
                raise LoadError(exc.message, exc.span) from None
            raise LoadError(f"cannot load '{shown}': {exc.reason}", at) from None
        self.done.add(key)
        self.active.append(key)
        self.program.files.append(shown)
        for stmt in parse_text(text, shown).statements:
            if isinstance(stmt, LoadDecl):
                self._load_decl(stmt, path.parent)
            else:
                self.program.statements.append(stmt)
        self.active.pop()

    def _load_decl(self, stmt: LoadDecl, here: Path) -> None:
        """Resolve and load the target of one `load` statement."""
        places = candidates(stmt.path, here, self.include_dirs)
        for place in places:
            try:
                found = place.is_file()
            except OSError as exc:  # a name too long, a permission problem
                raise LoadError(f"cannot load '{stmt.path}': {exc.strerror}", stmt.span) from None
            if found:
                self.load(place, str(place), stmt.span)
                return
        tried = ", ".join(str(p) for p in places)
        raise LoadError(f"cannot load '{stmt.path}': not found in {tried}", stmt.span)


def _key(path: Path) -> str:
    """Identity of a file, so that two spellings of one file are loaded once."""
    return os.path.realpath(path)
