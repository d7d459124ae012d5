; DEC reasoner count: 4
; As in encoding 3: F released from 1 on, F(1), F(2) free.
;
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
