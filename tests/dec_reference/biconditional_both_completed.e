; DEC reasoner count: 4
; Both sides completed: Ab -> Q (clause [Ab,!Q]) and Q -> Ab (clause [!Ab,Q]),
; which the sentence already says: Ab = Q per object, two objects: 2^2.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1, O2
predicate Q(obj)
predicate Ab(obj)
Theta: [obj] Ab(obj) <-> Q(obj).
completion Theta Ab
completion Theta Q
range time 0 1
range offset 1 1
