"""Symbolic execution of CPL plans: the concrete interpreter of `seecer.cpl` with
symbolic decision points (`engine`), symbolic values the environment decides
(`values`, `merge`, `knowledge`), externals (`externals`) and the depth-first search
over paths (`search`).

May import: `seecer.errors`, `seecer.source`, `seecer.stopping`, `seecer.cpl` and
itself. Nothing from `seecer.dec`, `seecer.verify`, `seecer.report`, `seecer.api` or
`seecer.cli` (tests/test_layers.py checks it; one edge, `values` -> `seecer.dec.cnf`, is
allowed there until the ConstraintStore refactor removes it).
"""
