; DEC reasoner count: 2
; Mutex as above plus `[agent,time] Happens(Push(agent),time) |
; Happens(Drop(),time)`: exactly one of the two atoms.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X
event Push(agent)
event Drop()
xor Push, Drop
range time 0 1
range offset 1 1
