; DEC reasoner count: 3
; Clauses [!Q, Ab] and [!Q, R]: Ab -> Q. With Q -> Ab & R: Q=1 forces Ab=R=1;
; Q=0 forces Ab=0 and leaves R free: 3.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate Q(obj)
predicate Ab(obj)
predicate R(obj)
Theta: [obj] Q(obj) -> Ab(obj) & R(obj).
completion Theta Ab
range time 0 1
range offset 1 1
