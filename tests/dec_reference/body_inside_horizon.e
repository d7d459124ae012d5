; DEC reasoner count: 1
; time 0..1: the instance at time 0 is [!F(1), !Red(I1), Red(I1)]: Red(I1) ->
; F(1) & Red(I1); Red(I1) asserted, so F(1), and F(0) by inertia. (The instance at
; 1 is out of range.)
;
load foundations/Root.e
load foundations/EC.e
fluent F()
sort item
item I1
predicate Red(item)
Theta: [item,time] HoldsAt(F(),time+1) & Red(item) -> Red(item).
[item] Red(item).
completion Theta Red
range time 0 1
range offset 1 1
