; DEC reasoner count: 2
; `time = 5` is false at every timepoint: every instance is satisfied and no
; clause remains, so Happens(E(),0) is in no clause: false. F(0) free.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
[time] time = 5 -> Happens(E(),time).
completion Happens
range time 0 1
range offset 1 1
