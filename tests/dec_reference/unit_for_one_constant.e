; DEC reasoner count: 1
; Red(D1) is in Theta's unit clause (true, no completion clause); Red(D2) is in
; no Theta clause: false. The unlabelled `Red(D2) | Blue(D2)` then needs Blue(D2).
;
load foundations/Root.e
load foundations/EC.e
sort door
door D1, D2
predicate Red(door)
predicate Blue(door)
Theta: Red(D1).
Red(D2) | Blue(D2).
completion Theta Red
range time 0 1
range offset 1 1
