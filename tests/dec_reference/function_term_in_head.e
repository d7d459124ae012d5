; DEC reasoner count: 4
; Home swaps K and L: Likes(L) has the body Q(K), Likes(K) the body Q(L), so
; Likes is Q composed with Home; Q free on two rooms.
;
load foundations/Root.e
load foundations/EC.e
sort room
room K, L
predicate Q(room)
predicate Likes(room)
function Home(room): room
Home(K)=L.
Home(L)=K.
Theta: [room] Q(room) -> Likes(Home(room)).
completion Theta Likes
range time 0 1
range offset 1 1
