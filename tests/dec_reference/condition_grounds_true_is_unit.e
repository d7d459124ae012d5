; DEC reasoner count: 1
; At time 0 the clause [time!=0, Happens(E(),0)] loses its false comparison and
; becomes the unit clause [Happens(E(),0)] (no body); at 1 the comparison is true
; and the clause vanishes. The trigger adds bodies G(0) and G(1) (time 2 is the
; last timepoint: Happens there is out of range). So Happens(E(),0) is true and
; implies G(0); G is inertial without effects, so G holds throughout, and
; Happens(E(),1) <-> G(1) is true.
;
load foundations/Root.e
load foundations/EC.e
fluent G()
event E()
[time] time = 0 -> Happens(E(),time).
[time] HoldsAt(G(),time) -> Happens(E(),time).
completion Happens
range time 0 2
range offset 1 1
