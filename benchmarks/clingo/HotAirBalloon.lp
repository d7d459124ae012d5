% Hot air balloon (benchmarks-ecasp/HotAirBalloon3/15/20/40.e); needs traj.lp
#const t_off = 2.
#const maxheight = 2.
#const maxoffset = 2.
height(0..maxheight).
offset(1..maxoffset).
agent(nathan). balloon(balloon).
fluent(heaterOn(B)) :- balloon(B).
fluent(height(B,H)) :- balloon(B), height(H).
noninertial(height(B,H)) :- balloon(B), height(H).
event(turnOnHeater(A,B); turnOffHeater(A,B)) :- agent(A), balloon(B).
initiates(turnOnHeater(A,B),heaterOn(B),T) :- agent(A), balloon(B), time(T).
terminates(turnOffHeater(A,B),heaterOn(B),T) :- agent(A), balloon(B), time(T).
% completion Delta Happens
happens(turnOnHeater(nathan,balloon),0).
happens(turnOffHeater(nathan,balloon),t_off).
:- holdsAt(height(B,H1),T), holdsAt(height(B,H2),T), H1 < H2.
trajectory(heaterOn(B),T,height(B,H2),O) :- holdsAt(height(B,H1),T), offset(O), H2 = H1+O, height(H2).
antiTrajectory(heaterOn(B),T,height(B,H2),O) :- holdsAt(height(B,H1),T), offset(O), H2 = H1-O, height(H2).
:- not holdsAt(height(balloon,0),0).
:- holdsAt(heaterOn(balloon),0).
