% DeadOrAlive (benchmarks-ecasp/DeadOrAlive3.e, DeadOrAlive40.e)
#const t_load = 0.
#const t_sneeze = 1.
#const t_shoot = 2.
event(load; shoot; sneeze).
fluent(loaded; alive; dead).
noninertial(dead).
initiates(load,loaded,T) :- time(T).
terminates(shoot,alive,T) :- holdsAt(loaded,T).
terminates(shoot,loaded,T) :- time(T).
% HoldsAt(Dead(),t) <-> !HoldsAt(Alive(),t)
:- holdsAt(dead,T), holdsAt(alive,T).
:- time(T), not holdsAt(dead,T), not holdsAt(alive,T).
:- not holdsAt(alive,0).
:- holdsAt(loaded,0).
% completion Happens
happens(load,t_load). happens(sneeze,t_sneeze). happens(shoot,t_shoot).
