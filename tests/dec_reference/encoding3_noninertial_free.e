; DEC reasoner count: 16
; Encoding 3 loads DEC.e, whose axioms mention every fluent at every time: the
; four HoldsAt(Nf(a),t) atoms are variables, unconstrained (ReleasedAt true).
;
option encoding 3
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
fluent Nf(agent)
noninertial Nf
range time 0 1
range offset 1 1
