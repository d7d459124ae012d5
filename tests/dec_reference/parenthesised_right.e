; DEC reasoner count: 7
; `A -> (B -> C)`: false only for A=B=1, C=0: 7.
;
load foundations/Root.e
load foundations/EC.e
fluent A()
fluent B()
fluent C()
[time] HoldsAt(A(),time) -> (HoldsAt(B(),time) -> HoldsAt(C(),time)).
range time 0 1
range offset 1 1
