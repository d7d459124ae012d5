; DEC reasoner count: 3
; Each completion statement adds its own clause: `completion P` gives
; P -> Q | R, `completion L P` gives P -> Q. With Q -> P and R -> P: P = Q and
; R -> Q: (Q,R) in {00, 10, 11}.
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate P(obj)
predicate Q(obj)
predicate R(obj)
L: [obj] Q(obj) -> P(obj).
[obj] R(obj) -> P(obj).
completion P
completion L P
range time 0 1
range offset 1 1
