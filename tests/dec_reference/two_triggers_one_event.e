; DEC reasoner count: 4
; Clauses [!F(0), E(0)] and [!G(0), E(0)]: E(0) = F(0) | G(0); F, G free at 0 and
; kept at 1.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
fluent G()
event E()
[time] HoldsAt(F(),time) -> Happens(E(),time).
[time] HoldsAt(G(),time) -> Happens(E(),time).
completion Happens
range time 0 1
range offset 1 1
