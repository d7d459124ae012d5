; DEC reasoner count: 3
; Exactly one of A(0), B(0), C(0) (xor clause and the pairwise mutex); each
; one's completion body is the negation of the other two.
;
load foundations/Root.e
load foundations/EC.e
event A()
event B()
event C()
xor A, B, C
completion Happens
range time 0 1
range offset 1 1
