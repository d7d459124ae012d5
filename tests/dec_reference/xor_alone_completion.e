; DEC reasoner count: 4
; xor clause [A(0),B(0)]: A(0) -> !B(0), B(0) -> !A(0); exactly one (2); F(0)
; free (2).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event A()
event B()
xor A, B
completion Happens
range time 0 1
range offset 1 1
