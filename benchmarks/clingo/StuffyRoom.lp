% Stuffy room (benchmarks-ecasp/StuffyRoom2.e, StuffyRoom40.e)
#const t_start = 0.
#const t_close2 = 1.
event(close1; close2; start).
fluent(blocked1; blocked2; stuffy).
noninertial(stuffy).
initiates(close1,blocked1,T) :- time(T).
initiates(close2,blocked2,T) :- time(T).
% HoldsAt(Stuffy(),t) <-> HoldsAt(Blocked1(),t) & HoldsAt(Blocked2(),t)
:- holdsAt(stuffy,T), not holdsAt(blocked1,T).
:- holdsAt(stuffy,T), not holdsAt(blocked2,T).
:- holdsAt(blocked1,T), holdsAt(blocked2,T), not holdsAt(stuffy,T).
initiates(start,blocked1,T) :- time(T).
terminates(start,blocked2,T) :- time(T).
:- holdsAt(blocked1,0).
:- holdsAt(blocked2,0).
% completion Happens
happens(start,t_start). happens(close2,t_close2).
