; DEC reasoner count: 1
; Go(K) at 0 initiates At(Home(K)) = At(L); both fluents false at 0: one model.
;
load foundations/Root.e
load foundations/EC.e
sort room
room K, L
fluent At(room)
event Go(room)
function Home(room): room
Home(K)=L.
Home(L)=K.
[room,time] Initiates(Go(room),At(Home(room)),time).
Happens(Go(K),0).
!HoldsAt(At(K),0).
!HoldsAt(At(L),0).
completion Happens
range time 0 1
range offset 1 1
