; DEC reasoner count: 5
; `A | B -> C` is `(A | B) -> C`: A=B=0 (C free, 2), else C=1 (3).
;
load foundations/Root.e
load foundations/EC.e
fluent A()
fluent B()
fluent C()
[time] HoldsAt(A(),time) | HoldsAt(B(),time) -> HoldsAt(C(),time).
range time 0 1
range offset 1 1
