; DEC reasoner count: 0
; time 0..0: the only instance mentions HoldsAt at time 1, out of range, and is
; dropped; Red(I1) is in no Theta clause: false, yet asserted.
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
range time 0 0
range offset 1 1
