; DEC reasoner count: 2
; Happens(E(),0) is asserted by its unit clause (no completion clause); E
; initiates G, so G(1) is true; G(0) is free.
;
load foundations/Root.e
load foundations/EC.e
fluent G()
event E()
[time] Initiates(E(),G(),time).
Happens(E(),0).
completion Happens
range time 0 1
range offset 1 1
