; DEC reasoner count: 2
; Home maps both rooms to L: Likes(K) is in no Theta clause (false), so
; `Likes(K) | Q(K)` needs Q(K); Likes(L) = Q(K) | Q(L) = true; Q(L) free.
;
load foundations/Root.e
load foundations/EC.e
sort room
room K, L
predicate Q(room)
predicate Likes(room)
function Home(room): room
Home(K)=L.
Home(L)=L.
Theta: [room] Q(room) -> Likes(Home(room)).
Likes(K) | Q(K).
completion Theta Likes
range time 0 1
range offset 1 1
