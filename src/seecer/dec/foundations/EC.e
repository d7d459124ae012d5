; seecer foundations: EC.e
; The event calculus vocabulary. Loading this file (or DEC.e) switches on
; seecer's built-in encoding of the discrete event calculus axioms DEC5-DEC12
; (see DEC.e for their statement): they are applied to every fluent and
; timepoint with Initiates/Terminates/Releases replaced by the completion of the
; domain's effect axioms, so no ground Initiates atom is ever created.

sort time: integer
sort offset: integer

reified sort fluent
reified sort event

predicate Happens(event,time)
predicate HoldsAt(fluent,time)
predicate ReleasedAt(fluent,time)
predicate Initiates(event,fluent,time)
predicate Terminates(event,fluent,time)
predicate Releases(event,fluent,time)
predicate Trajectory(fluent,time,fluent,offset)
