; DEC reasoner count: 1
; Encoding 2: only HoldsAt(Nf(X),0) is mentioned (true); time 1's is no variable.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X
fluent Nf(agent)
noninertial Nf
HoldsAt(Nf(X),0).
range time 0 1
range offset 1 1
