; DEC reasoner count: 5
; Drop(0) excludes Push(X,0) and Push(Y,0); the pushes may coincide. Drop true:
; 1; Drop false: 4.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
event Push(agent)
event Drop()
mutex Push, Drop
range time 0 1
range offset 1 1
