; DEC reasoner count: 2
; Mixed: `[time] P() | HoldsAt(F(),time)` and `[time] !P() | !HoldsAt(F(),time)`:
; P = !F(0) = !F(1); F(0) free.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
predicate P()
xor P, F
range time 0 1
range offset 1 1
