; DEC reasoner count: 1
; `completion Gamma Red` reads only Gamma's clause: Red(D1) -> Q(D1). Theta's
; (unread) sentence still asserts Red(D1), so Q(D1) holds.
;
load foundations/Root.e
load foundations/EC.e
sort door
door D1
predicate Red(door)
predicate Q(door)
Theta: [door] Red(door).
Gamma: [door] Q(door) -> Red(door).
completion Gamma Red
range time 0 1
range offset 1 1
