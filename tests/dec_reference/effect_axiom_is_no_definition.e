; DEC reasoner count: 2
; The effect axiom is an original/transformed effect axiom (sourcecodes 1-2),
; which an unlabelled completion skips, and the transformed one has Happens only
; negatively: Happens(E(),0) is in no clause and is false. F(0) free, F(1)=F(0).
;
load foundations/Root.e
load foundations/EC.e
fluent F()
event E()
[time] Initiates(E(),F(),time).
completion Happens
range time 0 1
range offset 1 1
