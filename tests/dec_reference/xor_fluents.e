; DEC reasoner count: 2
; Exactly one of F, G at time 0, kept at 1 by inertia.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
fluent G()
xor F, G
range time 0 1
range offset 1 1
