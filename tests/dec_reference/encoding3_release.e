; DEC reasoner count: 4
; E releases F at 0: ReleasedAt(F,1) and (DEC8, nothing initiates or terminates)
; ReleasedAt(F,2); F(1), F(2) free; F(0) false.
;
option encoding 3
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
[time] Releases(E(),F(),time).
Happens(E(),0).
!HoldsAt(F(),0).
completion Happens
range time 0 2
range offset 1 1
