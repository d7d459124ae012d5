; DEC reasoner count: 2
; `F -> E & D` has the clauses [!F(0), E(0)] and [!F(0), D(0)] (the instance at
; the last timepoint is out of range): E(0) -> F(0), D(0) -> F(0); with F(0) ->
; both, the events are F(0). F(0) free, F(1) = F(0).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
event D()
[time] HoldsAt(F(),time) -> Happens(E(),time) & Happens(D(),time).
completion Happens
range time 0 1
range offset 1 1
