; DEC reasoner count: 0
; obj has no constants: Theta's sentence grounds to nothing, Red(I1) is in no
; Theta clause: false; `[item] Red(item)` asserts it.
;
load foundations/Root.e
load foundations/EC.e
sort obj
sort item
item I1
predicate Q(obj)
predicate Red(item)
Theta: [item,obj] Q(obj) & Red(item) -> Red(item).
[item] Red(item).
completion Theta Red
range time 0 1
range offset 1 1
