% Kitchen sink (benchmarks-ecasp/KitchenSink_M5/25/40.e); needs traj.lp
#const t_tapon = 0.
#const h_overflow = 3.
#const maxheight = 4.
#const maxoffset = 4.
height(0..maxheight).
offset(1..maxoffset).
event(tapOn; tapOff; overflow).
fluent(filling; spilling).
fluent(height(H)) :- height(H).
initiates(tapOn,filling,T)  :- time(T).
terminates(tapOff,filling,T) :- time(T).
releases(tapOn,height(H),T) :- height(H), time(T).
initiates(tapOff,height(H),T) :- holdsAt(height(H),T).
terminates(overflow,filling,T) :- time(T).
initiates(overflow,height(H),T) :- holdsAt(height(H),T).
initiates(overflow,spilling,T) :- time(T).
trajectory(filling,T,height(H2),O) :- holdsAt(height(H1),T), offset(O), H2 = H1+O, height(H2).
% uniqueness of height
:- holdsAt(height(H1),T), holdsAt(height(H2),T), H1 < H2.
% completion Happens: trigger + narrative
happens(overflow,T) :- holdsAt(height(h_overflow),T), holdsAt(filling,T).
happens(tapOn,t_tapon).
:- not holdsAt(height(0),0).
:- holdsAt(filling,0).
:- holdsAt(spilling,0).
