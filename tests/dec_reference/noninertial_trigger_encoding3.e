; DEC reasoner count: 4
; Encoding 3 adds N(1) as a free variable: 2 * 2.
;
option encoding 3
load foundations/Root.e
load foundations/EC.e
fluent N()
noninertial N
event E()
[time] HoldsAt(N(),time) -> Happens(E(),time).
completion Happens
range time 0 1
range offset 1 1
