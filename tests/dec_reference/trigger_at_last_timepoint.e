; DEC reasoner count: 4
; Happens at time 2 (the last) is out of range: its trigger instance is dropped.
; E(0)=F(0), E(1)=F(1); F constant by inertia. F=0: G(0) free, G kept (2). F=1:
; G(1)=G(2)=true, G(0) free (2).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
fluent G()
event E()
[time] HoldsAt(F(),time) -> Happens(E(),time).
[time] Initiates(E(),G(),time).
completion Happens
range time 0 2
range offset 1 1
