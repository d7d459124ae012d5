; DEC reasoner count: 2
; xor clause [P(O1), R(O1)] gives P -> !R; exactly one of P, R: 2.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate P(obj)
predicate R(obj)
xor P, R
completion P
range time 0 1
range offset 1 1
