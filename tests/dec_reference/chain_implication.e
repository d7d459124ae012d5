; DEC reasoner count: 5
; `A -> B -> C` is `(A -> B) -> C`: A->B false (A=1,B=0) leaves C free (2); the
; other three (A,B) need C (3). The state at 0 is kept at 1.
;
load foundations/Root.e
load foundations/EC.e
fluent A()
fluent B()
fluent C()
[time] HoldsAt(A(),time) -> HoldsAt(B(),time) -> HoldsAt(C(),time).
range time 0 1
range offset 1 1
