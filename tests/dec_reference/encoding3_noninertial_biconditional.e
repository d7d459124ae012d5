; DEC reasoner count: 2
; N(a,t) = G(t) for both agents; G inertial, free at 0 and kept.
;
option encoding 3
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent N(agent)
noninertial N
fluent G()
[agent,time] HoldsAt(N(agent),time) <-> HoldsAt(G(),time).
range time 0 1
range offset 1 1
