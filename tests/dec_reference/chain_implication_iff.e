; DEC reasoner count: 4
; `A -> B <-> C` is `(A -> B) <-> C`: C = (A -> B): 4 (A,B) pairs, C determined.
;
load foundations/Root.e
load foundations/EC.e
fluent A()
fluent B()
fluent C()
[time] HoldsAt(A(),time) -> HoldsAt(B(),time) <-> HoldsAt(C(),time).
range time 0 1
range offset 1 1
