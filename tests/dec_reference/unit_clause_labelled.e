; DEC reasoner count: 1
; Theta's clauses are the unit clauses [Red(D1)], [Red(D2)]: both found, no body,
; so no completion clause; the sentence makes both true.
;
load foundations/Root.e
load foundations/EC.e
sort door
door D1, D2
predicate Red(door)
Theta: [door] Red(door).
completion Theta Red
range time 0 1
range offset 1 1
