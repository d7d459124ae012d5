; DEC reasoner count: 3
; `!(Q & !P)` is the clause [!Q, P]: P -> Q, and the clause itself Q -> P: P = Q.
; `R | !P` has P only negatively (no body) and says P -> R. P=Q=1 forces R (1);
; P=Q=0 leaves R free (2).
;
load foundations/Root.e
load foundations/EC.e
sort obj
obj O1
predicate P(obj)
predicate Q(obj)
predicate R(obj)
[obj] !(Q(obj) & !P(obj)).
[obj] R(obj) | !P(obj).
completion P
range time 0 1
range offset 1 1
