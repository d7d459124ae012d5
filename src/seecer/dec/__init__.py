"""The DEC reasoner: `.e` files parsed (`parser`, `loader`), checked into a typed
`Domain` (`check.build_domain` over `domain`), grounded and encoded to clauses
(`ground`, `encode`, `cnf`) and solved for models (`solve`, `session`, `reasoner`).

May import: `seecer.errors`, `seecer.source`, `seecer.stopping` and itself. Nothing
from `seecer.cpl`, `seecer.symex`, `seecer.verify`, `seecer.report`, `seecer.api` or
`seecer.cli` (tests/test_layers.py checks it).
"""
