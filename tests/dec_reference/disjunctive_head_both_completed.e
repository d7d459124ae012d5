; DEC reasoner count: 3
; P -> A & !R and R -> A & !P: A=0 makes both false (1); A=1 needs exactly one
; of P, R (2).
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
completion R
range time 0 1
range offset 1 1
