; DEC reasoner count: 3
; Ground clause at 0: [!F(0), Go(X,0), Go(Y,0)]: Go(X,0) -> F(0) & !Go(Y,0) and
; vice versa. F(0)=0: no Go (1); F(0)=1: exactly one (2). At time 1 every
; instance of the existential mentions Happens at the last timepoint and is
; dropped, so the existential is false and F(1) too (F is noninertial: no
; frame axiom carries F(0) over).
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent F()
noninertial F
event Go(agent)
[time] HoldsAt(F(),time) -> {agent} Happens(Go(agent),time).
completion Happens
range time 0 1
range offset 1 1
