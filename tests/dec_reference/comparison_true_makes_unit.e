; DEC reasoner count: 1
; The clause [obj != O1, Red(obj)]: at O1
; `O1 != O1` is false and drops, leaving the unit clause [Red(O1)] (true, no
; body); at O2 the comparison is true and the clause vanishes, so Red(O2) is in no
; clause: false.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1, O2
predicate Red(obj)
Theta: [obj] obj = O1 -> Red(obj).
completion Theta Red
range time 0 1
range offset 1 1
