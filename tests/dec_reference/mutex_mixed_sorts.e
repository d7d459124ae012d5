; DEC reasoner count: 3
; `[agent1,time] !Happens(Push(agent1),time) | !Happens(Drop(),time)`: of the
; two free atoms at time 0, not both: 3.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X
event Push(agent)
event Drop()
mutex Push, Drop
range time 0 1
range offset 1 1
