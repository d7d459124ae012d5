; DEC reasoner count: 8
; CNF: [!A,P,R] and [!A,P,S], so P -> A & (!R | !S). A=0: P=0, R,S free (4).
; A=1 and R=S=1: P must be 0 (1). A=1, otherwise (3): the sentence needs P=1,
; allowed. Total 8.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate A(obj)
predicate P(obj)
predicate R(obj)
predicate S(obj)
[obj] A(obj) -> P(obj) | (R(obj) & S(obj)).
completion P
range time 0 1
range offset 1 1
