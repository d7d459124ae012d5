% ECCausal axioms (foundations/ECCausal.e).
% Started(f,t)    <-> HoldsAt(f,t) | exists e: Happens(e,t) & Initiates(e,f,t)
% Stopped(f,t)    <-> !HoldsAt(f,t) | exists e: Happens(e,t) & Terminates(e,f,t)
% Initiated(f,t)  <-> Started(f,t) & !exists e: Happens(e,t) & Terminates(e,f,t)
% Terminated(f,t) <-> Stopped(f,t) & !exists e: Happens(e,t) & Initiates(e,f,t)
started(F,T) :- holdsAt(F,T).
started(F,T) :- initiatedEv(F,T).
stopped(F,T) :- fluent(F), time(T), not holdsAt(F,T).
stopped(F,T) :- terminatedEv(F,T).
initiated(F,T)  :- started(F,T), not terminatedEv(F,T).
terminated(F,T) :- stopped(F,T), not initiatedEv(F,T).
