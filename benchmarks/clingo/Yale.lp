% Yale shooting (benchmarks-ecasp/Yale3.e, Yale40.e)
#const t_load = 0.
#const t_sneeze = 1.
#const t_shoot = 2.
event(load; shoot; sneeze).
fluent(loaded; alive).
initiates(load,loaded,T) :- time(T).
terminates(shoot,alive,T) :- holdsAt(loaded,T).
terminates(shoot,loaded,T) :- time(T).
:- not holdsAt(alive,0).
:- holdsAt(loaded,0).
% completion Happens
happens(load,t_load). happens(sneeze,t_sneeze). happens(shoot,t_shoot).
