"""Lexical scope used while expanding: variables, blocks, handler and retry-counter context."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType


@dataclass(frozen=True)
class Scope:
    """What is visible at a point of the source; every change returns a new scope."""

    #: source name -> core name
    vars: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    #: block names in scope (None: the implicit block that `return` leaves)
    blocks: frozenset[str | None] = frozenset()
    #: inside a failure-handler clause, where `(retry)` is allowed
    in_handler: bool = False
    #: retry counter -> core variable
    counters: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    #: local function (flet / labels) -> core variable holding its closure
    functions: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))

    def with_var(self, source: str, core: str) -> Scope:
        """`source` now refers to the core variable `core`."""
        return replace(self, vars=MappingProxyType({**self.vars, source: core}))

    def with_block(self, name: str | None) -> Scope:
        """Inside a block called `name` (None: the implicit block of loops)."""
        return replace(self, blocks=self.blocks | {name})

    def with_counter(self, source: str, core: str) -> Scope:
        """Inside `with-retry-counters` declaring `source`."""
        return replace(self, counters=MappingProxyType({**self.counters, source: core}))

    def with_function(self, source: str, core: str) -> Scope:
        """Inside `flet` / `labels` defining the local function `source`."""
        return replace(self, functions=MappingProxyType({**self.functions, source: core}))

    def handler(self) -> Scope:
        """Inside a failure-handler clause."""
        return replace(self, in_handler=True)
