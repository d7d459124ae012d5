"""Search strategies: which untried part of the path tree the search runs next.

`seecer.symex.search.explore` runs paths by re-execution; a `Strategy` (KLEE's
Searcher, angr's exploration technique) decides the order. The search asks it for
the next prefix of choices to run (`next`), and tells it of every finished run
with the decisions that run took (`finished`), of a path to run once more
(`again`), and, when the search hands its work to others (`--jobs`, `--cluster`),
asks for what is left (`left`).

A prefix is untried when its last choice is an option after the one a run took
at that decision (the first feasible one): options a run skipped as infeasible
are never tried, whatever the order. So every strategy runs the same set of
paths, each once; only the order differs:

- `DepthFirst` (`dfs`, the default): the deepest untried option first. Its order
  is the one `--jobs` and `--cluster` merge in (`seecer.verify.parallel`).
- `BreadthFirst` (`bfs`): the shortest untried prefix first (ties: left first).
- `RandomPath` (`random:SEED`): KLEE's random path: walk down from the root,
  taking a uniformly random branch among those with untried work below, so a
  shallow subtree is as likely as a deep one. Reproducible for a seed; `random`
  alone is `random:0`.

A complete search finds the same verdict and paths in every order; where a
search stops early (a counterexample, a limit), what it found may differ.
"""

from __future__ import annotations

import heapq
import random
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from functools import partial
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from seecer.symex.search import Decision, PathRecord


class Strategy(ABC):
    """The order of a path search: one instance per exploration (`begin` resets it)."""

    name = ""

    @abstractmethod
    def begin(self, first: Sequence[int], floor: int, rest: bool = False) -> None:
        """A new exploration: run `first` first; the choices before `floor` are fixed
        (the task's root). With `rest`, `first` is a whole path and the search goes on
        through the paths after it (depth-first: its untried siblings at every level)."""

    @abstractmethod
    def next(self) -> list[int] | None:
        """The prefix of the next run (None: nothing is left)."""

    @abstractmethod
    def finished(self, taken: list[Decision], record: PathRecord | None) -> None:
        """A run ended with decisions `taken`: a path (`record`), or a subtree left to a
        task at its split point (None)."""

    @abstractmethod
    def again(self, taken: list[Decision], record: PathRecord) -> None:
        """The path just run is run once more, next (followed past its violation)."""

    @abstractmethod
    def pending(self) -> bool:
        """Is some run left?"""

    @abstractmethod
    def left(self) -> list[list[int]]:
        """The untried prefixes, in the order this strategy would run them (the tasks
        a search hands back)."""


StrategyFactory = Callable[[], Strategy]
StrategyLike = Strategy | StrategyFactory | str


def untried(taken: Sequence[Decision], floor: int = 0) -> list[list[int]]:
    """The roots of the subtrees a depth-first search has left after a run with
    decisions `taken` (at or below `floor`), in the order it would explore them:
    the untried options of the deepest decision first, each as a prefix."""
    out: list[list[int]] = []
    for k in range(len(taken) - 1, floor - 1, -1):
        d = taken[k]
        base = [x.chosen for x in taken[:k]]
        out.extend(base + [i] for i in range(d.chosen + 1, d.options))
    return out


def backtrack(taken: Sequence[Decision], floor: int = 0) -> list[int] | None:
    """The prefix of the next depth-first run: the deepest decision (at or below
    `floor`) with an untried option, moved on to that option."""
    for k in range(len(taken) - 1, floor - 1, -1):
        d = taken[k]
        if d.chosen + 1 < d.options:
            return [x.chosen for x in taken[:k]] + [d.chosen + 1]
    return None


class DepthFirst(Strategy):
    """The deepest untried option first: the search's historical order, kept exactly
    (it needs no frontier: the next prefix follows from the last run alone)."""

    name = "dfs"

    def begin(self, first: Sequence[int], floor: int, rest: bool = False) -> None:
        self.floor = floor
        self._next: list[int] | None = list(first)
        self._last: list[Decision] = []

    def next(self) -> list[int] | None:
        prefix, self._next = self._next, None
        return prefix

    def finished(self, taken: list[Decision], record: PathRecord | None) -> None:
        self._last = taken
        self._next = backtrack(taken, self.floor)

    def again(self, taken: list[Decision], record: PathRecord) -> None:
        self._next = [d.chosen for d in taken]

    def pending(self) -> bool:
        return self._next is not None

    def left(self) -> list[list[int]]:
        return untried(self._last, self.floor) if self._next is not None else []


class _Frontier(Strategy):
    """A strategy that keeps its untried prefixes: each run adds the untried
    siblings of the decisions it made beyond its prefix."""

    def begin(self, first: Sequence[int], floor: int, rest: bool = False) -> None:
        self.floor = floor
        self._first: list[int] | None = list(first)
        self._again: list[int] | None = None
        # decisions of the coming run from this index on are new (their siblings untried)
        self._new_from = floor if rest else len(first)
        self._reset()

    def next(self) -> list[int] | None:
        if self._again is not None:
            prefix, self._again = self._again, None
        elif self._first is not None:
            return self._take_first()
        elif self._size():
            prefix = self._pop()
        else:
            return None
        self._new_from = len(prefix)
        return prefix

    def _take_first(self) -> list[int]:
        prefix, self._first = self._first, None
        assert prefix is not None
        return prefix

    def finished(self, taken: list[Decision], record: PathRecord | None) -> None:
        for k in range(max(self._new_from, self.floor), len(taken)):
            d = taken[k]
            if d.chosen + 1 < d.options:
                base = [x.chosen for x in taken[:k]]
                for i in range(d.chosen + 1, d.options):
                    self._push(base + [i])
        self._new_from = len(taken)

    def again(self, taken: list[Decision], record: PathRecord) -> None:
        self.finished(taken, record)
        self._again = [d.chosen for d in taken]

    def pending(self) -> bool:
        return self._again is not None or self._first is not None or self._size() > 0

    @abstractmethod
    def _reset(self) -> None: ...

    @abstractmethod
    def _push(self, prefix: list[int]) -> None: ...

    @abstractmethod
    def _pop(self) -> list[int]: ...

    @abstractmethod
    def _size(self) -> int: ...


class BreadthFirst(_Frontier):
    """The shortest untried prefix first; among equally long ones, the leftmost."""

    name = "bfs"

    def _reset(self) -> None:
        self._heap: list[tuple[int, tuple[int, ...]]] = []

    def _push(self, prefix: list[int]) -> None:
        heapq.heappush(self._heap, (len(prefix), tuple(prefix)))

    def _pop(self) -> list[int]:
        return list(heapq.heappop(self._heap)[1])

    def _size(self) -> int:
        return len(self._heap)

    def left(self) -> list[list[int]]:
        return [list(p) for _, p in sorted(self._heap)]


class _Node:
    """A node of the untried-prefix trie: `count` untried prefixes at or below it."""

    __slots__ = ("kids", "count", "untried")

    def __init__(self) -> None:
        self.kids: dict[int, _Node] = {}
        self.count = 0
        self.untried = False


class RandomPath(_Frontier):
    """KLEE's random-path search: from the root, a uniformly random branch among
    those with untried prefixes below, down to an untried prefix. Seeded: the same
    seed gives the same order on the same tree."""

    def __init__(self, seed: int = 0) -> None:
        self.seed = seed
        self.name = f"random:{seed}"

    def _reset(self) -> None:
        self._rng = random.Random(self.seed)
        self._root = _Node()

    def _push(self, prefix: list[int]) -> None:
        node = self._root
        node.count += 1
        for i in prefix:
            node = node.kids.setdefault(i, _Node())
            node.count += 1
        node.untried = True

    def _pop(self) -> list[int]:
        node, trail, prefix = self._root, [self._root], []
        while not node.untried:
            i = self._rng.choice(sorted(node.kids))
            prefix.append(i)
            node = node.kids[i]
            trail.append(node)
        node.untried = False
        for depth, n in enumerate(trail):
            n.count -= 1
            if depth and n.count == 0:
                del trail[depth - 1].kids[prefix[depth - 1]]
                break  # the subtree below is gone with it
        return prefix

    def _size(self) -> int:
        return self._root.count

    def left(self) -> list[list[int]]:
        out: list[list[int]] = []

        def walk(node: _Node, prefix: list[int]) -> None:
            if node.untried:
                out.append(prefix)
            for i in sorted(node.kids):
                walk(node.kids[i], [*prefix, i])

        walk(self._root, [])
        return out


SEARCH_FORMS = "dfs, bfs, random or random:SEED (SEED an integer; random is random:0)"


def parse_search(text: str) -> StrategyFactory:
    """The strategy factory a `--search` value names: `dfs`, `bfs`, `random`
    (seed 0) or `random:SEED`. Raises ValueError naming the accepted forms."""
    name, sep, seed = text.strip().lower().partition(":")
    if not sep and name == "dfs":
        return DepthFirst
    if not sep and name == "bfs":
        return BreadthFirst
    if name == "random":
        if not sep:
            return partial(RandomPath, 0)
        try:
            return partial(RandomPath, int(seed))
        except ValueError:
            pass
    raise ValueError(f"--search {text!r}: give {SEARCH_FORMS}")


def is_depth_first(text: str) -> bool:
    """Does the `--search` value name the depth-first order?"""
    return text.strip().lower() == "dfs"


def make(strategy: StrategyLike) -> Strategy:
    """A fresh strategy from a `--search` value, a factory, or an instance (reused:
    `begin` resets it)."""
    if isinstance(strategy, Strategy):
        return strategy
    if isinstance(strategy, str):
        return parse_search(strategy)()
    return strategy()
