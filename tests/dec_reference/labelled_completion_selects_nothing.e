; DEC reasoner count: 1
; `completion L P` reads the clauses of sentences labelled L: there are none, so
; P(O1) is false; the unlabelled sentence then forces Q(O1) false: one model.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate P(obj)
predicate Q(obj)
[obj] Q(obj) -> P(obj).
completion L P
range time 0 1
range offset 1 1
