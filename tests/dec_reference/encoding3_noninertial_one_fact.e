; DEC reasoner count: 2
; Encoding 3: HoldsAt(Nf(X),0) true; HoldsAt(Nf(X),1) a free variable.
;
option encoding 3
load foundations/Root.e
load foundations/EC.e
sort agent
agent X
fluent Nf(agent)
noninertial Nf
HoldsAt(Nf(X),0).
range time 0 1
range offset 1 1
