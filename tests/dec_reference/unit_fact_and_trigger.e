; DEC reasoner count: 1
; Happens(E(),0) is in the unit clause of the fact (no body) and in the trigger's
; clause [!HoldsAt(F(),0), Happens(E(),0)] (body HoldsAt(F(),0)): Happens(E(),0) ->
; HoldsAt(F(),0), and the fact makes it true, so F holds at 0 and (inertia) at 1.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
[time] HoldsAt(F(),time) -> Happens(E(),time).
Happens(E(),0).
completion Happens
range time 0 1
range offset 1 1
