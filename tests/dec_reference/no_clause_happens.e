; DEC reasoner count: 8
; Happens is positive in no clause (the switches only have a fluent), so every
; Happens atom gets the unit clause !p. The three On(switch) fluents are free at 0
; and kept by inertia at 1: 2^3.
;
load foundations/Root.e
load foundations/EC.e
sort switch
switch S1, S2, S3
fluent On(switch)
event Flip(switch)
completion Happens
range time 0 1
range offset 1 1
