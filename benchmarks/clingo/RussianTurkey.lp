% Russian turkey (benchmarks-ecasp/RussianTurkey4.e, RussianTurkey40.e)
#const t_load = 1.
#const t_spin = 2.
#const t_shoot = 3.
event(load; shoot; spin).
fluent(loaded; alive).
initiates(load,loaded,T) :- time(T).
terminates(shoot,alive,T) :- holdsAt(loaded,T).
releases(spin,loaded,T) :- time(T).
terminates(shoot,loaded,T) :- time(T).
:- not holdsAt(alive,0).
:- holdsAt(loaded,0).
% completion Happens
happens(load,t_load). happens(spin,t_spin). happens(shoot,t_shoot).
