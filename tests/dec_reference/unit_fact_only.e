; DEC reasoner count: 2
; Only the unit clause [Happens(E(),0)]: found, no body, no completion clause;
; the event happens. F is untouched by it: free at 0, kept at 1.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
Happens(E(),0).
completion Happens
range time 0 1
range offset 1 1
