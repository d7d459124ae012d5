; seecer foundations: DEC.e
; The discrete event calculus (Mueller 2004, "Event calculus reasoning through
; satisfiability"). Same vocabulary as EC.e; the axioms below are built into
; seecer's encoder, which instantiates them per fluent and timepoint (the
; explanation-closure frame axioms), with Initiates, Terminates and Releases
; circumscribed: each stands for the disjunction of the effect axioms whose
; head matches.
;
; DEC5  HoldsAt(f,t) & !ReleasedAt(f,t+1) & !{e}(Happens(e,t) & Terminates(e,f,t))
;         -> HoldsAt(f,t+1)
; DEC6  !HoldsAt(f,t) & !ReleasedAt(f,t+1) & !{e}(Happens(e,t) & Initiates(e,f,t))
;         -> !HoldsAt(f,t+1)
; DEC7  !ReleasedAt(f,t) & !{e}(Happens(e,t) & Releases(e,f,t)) -> !ReleasedAt(f,t+1)
; DEC8  ReleasedAt(f,t) & !{e}(Happens(e,t) & (Initiates(e,f,t) | Terminates(e,f,t)))
;         -> ReleasedAt(f,t+1)
; DEC9  Happens(e,t) & Initiates(e,f,t) -> HoldsAt(f,t+1) & !ReleasedAt(f,t+1)
; DEC10 Happens(e,t) & Terminates(e,f,t) -> !HoldsAt(f,t+1) & !ReleasedAt(f,t+1)
; DEC11 Happens(e,t) & Releases(e,f,t) -> ReleasedAt(f,t+1)
;
; Every inertial fluent also gets !ReleasedAt(f,0) (unless `option manualrelease
; on` or `manualrelease F`), every noninertial fluent ReleasedAt(f,t) for all t,
; and Happens at the last timepoint is ruled out.

load EC.e
