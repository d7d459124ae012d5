; DEC reasoner count: 2
; With agent1 = agent2 the clause's two Go atoms are one literal: [!F(0), Go(a,0)]
; (body F(0)); with them distinct, [!F(0), Go(X,0), Go(Y,0)]. So Go(a,0) -> F(0)
; and F(0) -> Go(a,0): both equal F(0), F(0) free.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent F()
event Go(agent)
[agent1,agent2,time] HoldsAt(F(),time) -> Happens(Go(agent1),time) | Happens(Go(agent2),time).
completion Happens
range time 0 1
range offset 1 1
