; DEC reasoner count: 2
; At time 0: clauses [!D(0), E(0)] and [D(0), !E(0)], so E(0) -> D(0) and E(0) =
; D(0). The instance at time 1 mentions Happens at the last timepoint and is
; dropped. D(0) free, D(1) = D(0).
;
load foundations/Root.e
load foundations/EC.e
fluent D()
event E()
[time] HoldsAt(D(),time) <-> Happens(E(),time).
completion Happens
range time 0 1
range offset 1 1
