; DEC reasoner count: 0
; The fact is a unit clause; the trigger's clause gives the body F(0) & G(0),
; and G(0) is false: Happens(E(),0) -> false, but the fact asserts it.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
fluent G()
event E()
Happens(E(),0).
[time] HoldsAt(F(),time) & HoldsAt(G(),time) -> Happens(E(),time).
!HoldsAt(G(),0).
completion Happens
range time 0 1
range offset 1 1
