% Falling object with events (benchmarks-ecasp/FallingObjectWithEvents5/20/25/40.e); needs traj.lp
#const t_drop = 0.
#const t_obs = 0.       % time of the HoldsAt(Height(Apple,h0),t_obs) observation
#const h0 = 3.
#const maxheight = 3.
#const maxoffset = 3.
height(0..maxheight).
offset(1..maxoffset).
agent(nathan). object(apple).
fluent(falling(O)) :- object(O).
fluent(height(O,H)) :- object(O), height(H).
event(drop(A,O)) :- agent(A), object(O).
event(hitGround(O)) :- object(O).
initiates(drop(A,O),falling(O),T) :- agent(A), object(O), time(T).
releases(drop(A,O),height(O,H),T) :- agent(A), object(O), height(H), time(T).
terminates(hitGround(O),falling(O),T) :- object(O), time(T).
initiates(hitGround(O),height(O,H),T) :- holdsAt(height(O,H),T).
% completion Delta Happens
happens(hitGround(O),T) :- holdsAt(falling(O),T), holdsAt(height(O,0),T).
happens(drop(nathan,apple),t_drop).
:- holdsAt(height(O,H1),T), holdsAt(height(O,H2),T), H1 < H2.
trajectory(falling(O),T,height(O,H2),Off) :- holdsAt(height(O,H1),T), offset(Off), H2 = H1-Off, height(H2).
:- holdsAt(falling(apple),0).
:- not holdsAt(height(apple,h0),t_obs).
