% Happy (benchmarks-ecasp/Happy2.e, Happy40.e)
#const t_feed = 1.
person(fred).
event(feed(P); clothe(P)) :- person(P).
fluent(happy(P); hungry(P); cold(P)) :- person(P).
noninertial(happy(P)) :- person(P).
% HoldsAt(Happy(p),t) <-> !HoldsAt(Hungry(p),t) & !HoldsAt(Cold(p),t)
:- holdsAt(happy(P),T), holdsAt(hungry(P),T).
:- holdsAt(happy(P),T), holdsAt(cold(P),T).
:- person(P), time(T), not holdsAt(happy(P),T), not holdsAt(hungry(P),T), not holdsAt(cold(P),T).
terminates(feed(P),hungry(P),T) :- person(P), time(T).
terminates(clothe(P),cold(P),T) :- person(P), time(T).
:- not holdsAt(hungry(fred),0).
:- holdsAt(cold(fred),0).
% completion Happens
happens(feed(fred),t_feed).
