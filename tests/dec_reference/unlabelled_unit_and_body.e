; DEC reasoner count: 1
; Unlabelled completion of Red: unit clause [Red(D1)] and [!Q(D1), Red(D1)]:
; Red(D1) -> Q(D1), Red(D1) true, so Q(D1) true.
;
load foundations/Root.e
load foundations/EC.e
sort door
door D1
predicate Red(door)
predicate Q(door)
[door] Red(door).
[door] Q(door) -> Red(door).
completion Red
range time 0 1
range offset 1 1
