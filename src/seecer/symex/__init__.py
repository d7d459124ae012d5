"""Symbolic execution of CPL plans: the concrete interpreter of `seecer.cpl` with
symbolic decision points (`engine`), symbolic values the environment decides
(`values`, `merge`, `knowledge`), externals (`externals`), the state of one path
(`path`), its branch decisions (`decide`), the environment they ask, as a protocol
(`store.ConstraintStore`), and the search over paths (`search`).

May import: `seecer.errors`, `seecer.source`, `seecer.stopping`, `seecer.cpl` and
itself. Nothing from `seecer.dec`, `seecer.verify`, `seecer.report`, `seecer.api` or
`seecer.cli` (tests/test_layers.py checks it): the environment is reached only
through `ConstraintStore`, which `seecer.verify` implements over a DEC session.
"""
