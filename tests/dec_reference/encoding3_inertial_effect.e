; DEC reasoner count: 2
; The same in both encodings: E at 0 initiates F, F(1) true, F(0) free.
;
option encoding 3
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
[time] Initiates(E(),F(),time).
Happens(E(),0).
completion Happens
range time 0 1
range offset 1 1
