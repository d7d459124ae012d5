; DEC reasoner count: 3
; The xor clause [A(0), B(0)] takes part in the completion: A(0) -> !B(0) | F(0)
; (with the trigger), B(0) -> !A(0). Exactly one of A(0), B(0). F(0)=1 forces
; A(0) (1 model); F(0)=0 allows either (2).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event A()
event B()
xor A, B
[time] HoldsAt(F(),time) -> Happens(A(),time).
completion Happens
range time 0 1
range offset 1 1
