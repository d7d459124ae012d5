; DEC reasoner count: 4
; At time 1 every instance of the existential mentions Happens at the last
; timepoint and is dropped: the existential is false, so Fails(H,1) is false, and
; Fails(H,0) too (inertia). At 0, Mount(H,a) is positive only in the clauses of
; `!Fails(H,0) | {animal}(...)`, bodies with Fails(H,0): false. Moves free for two
; animals: 4.
;
load foundations/Root.e
load foundations/EC.e
sort human
sort animal
human H
animal A1, A2
fluent Fails(human)
fluent Moves(animal)
event Mount(human,animal)
[human,time] HoldsAt(Fails(human),time) <->
  ({animal} Happens(Mount(human,animal),time) & HoldsAt(Moves(animal),time)).
completion Happens
range time 0 1
range offset 1 1
