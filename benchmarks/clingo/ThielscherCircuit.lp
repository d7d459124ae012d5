% Thielscher's circuit (benchmarks-ecasp/ThielscherCircuit1/20/40.e); needs causal.lp
#const t_close1 = 0.
event(lightOn; close1; open2; closeRelay).
fluent(light; switch1; switch2; switch3; relay).
% completion Happens: triggers + narrative
happens(lightOn,T)    :- stopped(light,T), initiated(switch1,T), initiated(switch2,T).
happens(open2,T)      :- started(switch2,T), initiated(relay,T).
happens(closeRelay,T) :- stopped(relay,T), initiated(switch1,T), initiated(switch3,T).
happens(close1,t_close1).
initiates(lightOn,light,T)    :- time(T).
terminates(open2,switch2,T)   :- time(T).
initiates(closeRelay,relay,T) :- time(T).
initiates(close1,switch1,T)   :- time(T).
:- holdsAt(switch1,0).
:- not holdsAt(switch2,0).
:- not holdsAt(switch3,0).
:- holdsAt(relay,0).
:- holdsAt(light,0).
