; DEC reasoner count: 1
; No clause has P positive: P(O1), P(O2) false; nothing else is a variable.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1, O2
predicate P(obj)
completion P
range time 0 1
range offset 1 1
