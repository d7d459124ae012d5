; DEC reasoner count: 0
; `completion L Happens` reads no clause (the fact is unlabelled): Happens(E(),0)
; gets !p, and the fact asserts it: no model.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
Happens(E(),0).
completion L Happens
range time 0 1
range offset 1 1
