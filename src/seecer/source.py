"""Reading source files (`.e`, `.lisp`, binding `.toml`) safely and with located errors.

Every input file goes through `read_source`: what is not a regular file (`/dev/zero`,
a FIFO, a directory) or is larger than `MAX_SOURCE_BYTES` is refused before it is
read, so a bad path cannot exhaust memory; bytes that are not UTF-8 are reported at
the line and column of the first bad byte (`decode_source`), so the user can find a
stray Latin-1 character in a comment.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from seecer.errors import SeecerError, Span

MAX_SOURCE_BYTES = 64 * 1024 * 1024
"""The largest source file read (64 MiB: far above any hand-written or generated model)."""


class SourceError(SeecerError):
    """A source file that cannot be read or decoded; `reason` says why, without the file."""

    def __init__(self, message: str, span: Span | None, reason: str) -> None:
        super().__init__(message, span)
        self.reason = reason


def decode_source(data: bytes, path: str) -> str:
    """`data` decoded as UTF-8 (a leading byte-order mark dropped); an invalid byte is
    a `SourceError` at its line and column (columns count characters, from 1)."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        bad = exc.start
        line_start = data.rfind(b"\n", 0, bad) + 1
        line = data.count(b"\n", 0, bad) + 1
        prefix = data[line_start:bad].decode("utf-8")
        if line_start == 0:
            prefix = prefix.removeprefix("\ufeff")
        where = Span(path, line, len(prefix) + 1)
        reason = f"invalid UTF-8 (byte 0x{data[bad]:02x}); save the file as UTF-8"
        raise SourceError(reason, where, f"{where}: {reason}") from None
    return text.removeprefix("\ufeff")


def read_source(path: str | Path, what: str = "file") -> str:
    """The text of the source file `path`, read as UTF-8.

    `what` names the file in messages ("the plan", "the binding file", ...). A file that
    cannot be read is an unlocated `SourceError` naming it; invalid UTF-8 is located.
    """
    shown = str(path)

    def cannot(why: str) -> SourceError:
        return SourceError(f"cannot read {what} '{shown}': {why}", None, why)

    try:
        info = os.stat(path)
    except OSError as exc:
        raise cannot(exc.strerror or str(exc)) from None
    if not stat.S_ISREG(info.st_mode):
        raise cannot("not a regular file")
    if info.st_size > MAX_SOURCE_BYTES:
        raise cannot(_too_large(info.st_size))
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_SOURCE_BYTES + 1)
    except OSError as exc:
        raise cannot(exc.strerror or str(exc)) from None
    if len(data) > MAX_SOURCE_BYTES:  # it grew after the check
        raise cannot(_too_large(len(data)))
    return decode_source(data, shown)


def _too_large(size: int) -> str:
    return f"{size} bytes, over the limit of {MAX_SOURCE_BYTES} bytes"
