; DEC reasoner count: 6
; `A <-> B -> C` is `(A <-> B) -> C`: A=B (2 pairs) needs C (2); A!=B leaves C
; free (4).
;
load foundations/Root.e
load foundations/EC.e
fluent A()
fluent B()
fluent C()
[time] HoldsAt(A(),time) <-> HoldsAt(B(),time) -> HoldsAt(C(),time).
range time 0 1
range offset 1 1
