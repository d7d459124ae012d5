% Coin toss (benchmarks-ecasp/CoinToss4.e, CoinToss40.e)
#const t_toss1 = 1.
#const t_toss2 = 2.
#const t_toss3 = 3.
event(toss).
fluent(itsHeads; heads).
noninertial(itsHeads).
initiates(toss,heads,T) :- holdsAt(itsHeads,T).
terminates(toss,heads,T) :- time(T), not holdsAt(itsHeads,T).
:- not holdsAt(heads,0).
% completion Happens
happens(toss,t_toss1). happens(toss,t_toss2). happens(toss,t_toss3).
:- not holdsAt(itsHeads,0).
:- not holdsAt(itsHeads,maxtime).
