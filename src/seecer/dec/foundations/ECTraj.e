; seecer foundations: ECTraj.e
; Gradual change (Miller and Shanahan 2002). Clipped(t1,f,t2) holds when an
; event terminates f at some t with t1 <= t < t2; Declipped likewise for
; Initiates. Both are computed while grounding, never SAT variables.
; Trajectory and AntiTrajectory are circumscribed like Initiates: each stands
; for the disjunction of the domain's trajectory axioms whose head matches.

predicate Clipped(time,fluent,time)
predicate Declipped(time,fluent,time)

predicate Trajectory(fluent,time,fluent,offset)
predicate AntiTrajectory(fluent,time,fluent,offset)

[event,fluent,fluent2,offset,time]
Happens(event,time) &
Initiates(event,fluent,time) &
0 < offset &
Trajectory(fluent,time,fluent2,offset) &
!Clipped(time,fluent,time+offset) ->
HoldsAt(fluent2,time+offset).

[event,fluent,fluent2,offset,time]
Happens(event,time) &
Terminates(event,fluent,time) &
0 < offset &
AntiTrajectory(fluent,time,fluent2,offset) &
!Declipped(time,fluent,time+offset) ->
HoldsAt(fluent2,time+offset).
