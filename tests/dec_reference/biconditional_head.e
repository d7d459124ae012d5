; DEC reasoner count: 2
; `Ab <-> Q` has the clauses [!Ab, Q] and [Ab, !Q]; the second gives Ab the body
; Q: Ab -> Q, and the sentence is Ab = Q. Q free.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate Q(obj)
predicate Ab(obj)
Theta: [obj] Ab(obj) <-> Q(obj).
completion Theta Ab
range time 0 1
range offset 1 1
