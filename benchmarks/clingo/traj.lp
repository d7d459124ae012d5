% ECTraj axioms (foundations/ECTraj.e) for the DEC.
% Domain supplies trajectory(F,T,F2,O) / antiTrajectory(F,T,F2,O) rules and offset(O).
#defined trajectory/4.
#defined antiTrajectory/4.

% Clipped(t1,f,t2)   <-> exists e,t: Happens(e,t) & t1 <= t < t2 & Terminates(e,f,t)
% Declipped(t1,f,t2) <-> exists e,t: Happens(e,t) & t1 <= t < t2 & Initiates(e,f,t)
% (only the t1 needed by the trajectory axioms are grounded)
trajStart(F,T)     :- initiatedEv(F,T),  trajectory(F,T,_,_).
antiTrajStart(F,T) :- terminatedEv(F,T), antiTrajectory(F,T,_,_).
clipped(T1,F,T2)   :- trajStart(F,T1), terminatedEv(F,T), T1 <= T, T < T2, time(T2).
declipped(T1,F,T2) :- antiTrajStart(F,T1), initiatedEv(F,T), T1 <= T, T < T2, time(T2).

% Happens(e,t) & Initiates(e,f,t) & 0<offset & Trajectory(f,t,f2,offset)
%   & !Clipped(t,f,t+offset) -> HoldsAt(f2,t+offset)
holdsAt(F2,T+O) :- happens(E,T), initiates(E,F,T), trajectory(F,T,F2,O), O > 0,
                   time(T+O), not clipped(T,F,T+O).
% Happens(e,t) & Terminates(e,f,t) & 0<offset & AntiTrajectory(f,t,f2,offset)
%   & !Declipped(t,f,t+offset) -> HoldsAt(f2,t+offset)
holdsAt(F2,T+O) :- happens(E,T), terminates(E,F,T), antiTrajectory(F,T,F2,O), O > 0,
                   time(T+O), not declipped(T,F,T+O).
