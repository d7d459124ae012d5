; DEC reasoner count: 2
; xor: Push(a) | Drop for each agent; mutex: not Push(a) and Drop. Drop true: no
; push (1); Drop false: both push (1).
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
event Push(agent)
event Drop()
xor Push, Drop
range time 0 1
range offset 1 1
