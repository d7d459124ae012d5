; DEC reasoner count: 3
; No time variable: !P(O1) | !R(O1); 3 of 4.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate P(obj)
predicate R(obj)
mutex P, R
range time 0 1
range offset 1 1
