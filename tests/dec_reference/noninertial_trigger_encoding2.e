; DEC reasoner count: 2
; The trigger's instance at 1 (the last timepoint) is dropped, so only N(0) is
; mentioned: E(0) = N(0), N(0) free.
;
load foundations/Root.e
load foundations/EC.e
fluent N()
noninertial N
event E()
[time] HoldsAt(N(),time) -> Happens(E(),time).
completion Happens
range time 0 1
range offset 1 1
