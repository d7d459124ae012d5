; DEC reasoner count: 4
; `(A -> B) -> P` is `(A & !B) | P`, the clauses [A, P] and [!B, P]: P -> !A | B;
; with the sentence, P = (A -> B): 4 (A,B) pairs.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate A(obj)
predicate B(obj)
predicate P(obj)
[obj] (A(obj) -> B(obj)) -> P(obj).
completion P
range time 0 1
range offset 1 1
