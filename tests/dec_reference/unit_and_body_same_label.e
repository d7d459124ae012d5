; DEC reasoner count: 1
; Theta's clauses for Red(D1): the unit clause [Red(D1)] (no body) and
; [!Q(D1), Red(D1)] (body Q(D1)): Red(D1) -> Q(D1); Red(D1) is true, so Q(D1) is.
;
load foundations/Root.e
load foundations/EC.e
sort door
door D1
predicate Red(door)
predicate Q(door)
Theta: Red(D1).
Theta: [door] Q(door) -> Red(door).
completion Theta Red
range time 0 1
range offset 1 1
