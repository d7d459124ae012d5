; DEC reasoner count: 4
; An unlabelled completion (label '*') skips only sourcecodes 1-4, so it reads
; the labelled sentence: P(o) -> Q(o), and the sentence gives Q(o) -> P(o). Q free
; for two objects: 2^2.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1, O2
predicate P(obj)
predicate Q(obj)
L: [obj] Q(obj) -> P(obj).
completion P
range time 0 1
range offset 1 1
