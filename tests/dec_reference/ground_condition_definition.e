; DEC reasoner count: 2
; Theta's clause [!Q(O1), Red(O1)]: Red(O1) = Q(O1), Q(O1) free; Red(O2) in no
; clause: false; Q(O2) is mentioned nowhere.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1, O2
predicate Q(obj)
predicate Red(obj)
Theta: Q(O1) -> Red(O1).
completion Theta Red
range time 0 1
range offset 1 1
