; DEC reasoner count: 4
; Clause [!A, P, R]: P -> A & !R. A=0: P=0, R free (2); A=1: R=1 forces P=0
; (P needs !R), R=0 forces P=1 by the sentence (2). Total 4.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate A(obj)
predicate P(obj)
predicate R(obj)
[obj] A(obj) -> P(obj) | R(obj).
completion P
range time 0 1
range offset 1 1
