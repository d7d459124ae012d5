; DEC reasoner count: 3
; `completion M P` reads only M's clause: P -> R. Constraints R -> P and Q -> P.
; So P = R and Q -> R: (Q,R) in {00, 01, 11}.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate P(obj)
predicate Q(obj)
predicate R(obj)
L: [obj] Q(obj) -> P(obj).
M: [obj] R(obj) -> P(obj).
completion M P
range time 0 1
range offset 1 1
