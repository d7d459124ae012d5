; DEC reasoner count: 2
; `F -> [agent] Go(agent)` grounds to the clauses [!F(0), Go(a,0)]: Go(a,0) =
; F(0); F(0) free. At time 1 the universal over dropped instances is true.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent F()
event Go(agent)
[time] HoldsAt(F(),time) -> [agent] Happens(Go(agent),time).
completion Happens
range time 0 1
range offset 1 1
