% Stolen car (benchmarks-ecasp/StolenCar2.e, StolenCar40.e)
% No completion of Happens: events are abduced (open), except at maxtime.
#const t_park = 0.
#const extra = 0.     % 1 for StolenCar40.e, which adds two narrative axioms
event(park; steal).
fluent(carParked).
initiates(park,carParked,T) :- time(T).
terminates(steal,carParked,T) :- time(T).
{ happens(E,T) } :- event(E), time(T), T < maxtime.
:- holdsAt(carParked,0).
:- not happens(park,t_park).
:- holdsAt(carParked,maxtime).
% StolenCar40.e only:
% [time] Happens(Steal(),time) -> HoldsAt(CarParked(),time).
:- extra = 1, happens(steal,T), not holdsAt(carParked,T).
% [time1,time2] Happens(Steal(),time1) & time1<time2 -> !Happens(Park(),time2).
:- extra = 1, happens(steal,T1), happens(park,T2), T1 < T2.
