; DEC reasoner count: 2
; Ab(t) -> F(t) from Theta's clause at each time, and F(t) -> Ab(t): Ab = F. F(0)
; free, F(1) = F(0).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
predicate Ab(time)
Theta: [time] HoldsAt(F(),time) -> Ab(time).
completion Theta Ab
range time 0 1
range offset 1 1
