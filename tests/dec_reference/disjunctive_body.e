; DEC reasoner count: 4
; `A | B -> P` has the clauses [!A, P] and [!B, P]: P -> A | B, so P = A | B; A, B
; free.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate A(obj)
predicate B(obj)
predicate P(obj)
[obj] A(obj) | B(obj) -> P(obj).
completion P
range time 0 1
range offset 1 1
