; DEC reasoner count: 1
; Encoding 2: frame axioms only for inertial fluents; no clause mentions Nf, so
; its atoms are no variables.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent Nf(agent)
noninertial Nf
range time 0 1
range offset 1 1
