; DEC reasoner count: 1
; As existential_head with F inertial: the instance at time 1 makes F(1) false
; (the existential over dropped instances is false), inertia makes F(0) false,
; and then no Go may happen.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent F()
event Go(agent)
[time] HoldsAt(F(),time) -> {agent} Happens(Go(agent),time).
completion Happens
range time 0 1
range offset 1 1
