"""Reports of results, one module per output format: `text`, `json`, `html`, `sarif`.

Each format module has one function per kind of result (`dec`, `sequence`,
`plan`, `check`, ...) and a `render(out)` that the CLI calls, found by the
format's name in `seecer.report.formats`. `seecer.report.view` reads the result
of `verify`, `sequence` or `dec` into one neutral view, which `html` and `sarif`
write out.

On top of the layers: it may import `seecer.verify`, `seecer.dec` and everything below
them, nothing from `seecer.api` or `seecer.cli`; nothing below imports it
(tests/test_layers.py checks it).
"""
