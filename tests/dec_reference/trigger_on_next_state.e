; DEC reasoner count: 3
; Clause at 0: [!F(1), E(0)] (the instance at 1 is out of range): E(0) -> F(1),
; F(1) -> E(0). E initiates F: F(1) = F(0) | E(0). F(0)=1: F(1)=1, E(0)=1 (1).
; F(0)=0: E(0)=F(1), both 0 or both 1 (2).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
[time] HoldsAt(F(),time+1) -> Happens(E(),time).
[time] Initiates(E(),F(),time).
completion Happens
range time 0 1
range offset 1 1
