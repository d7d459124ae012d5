% Discrete Event Calculus (Mueller), DEC5-DEC12, as an ASP program (ECASP style).
%
% A domain file supplies:
%   fluent(F), event(E), noninertial(F) (optional),
%   initiates(E,F,T), terminates(E,F,T), releases(E,F,T)  (rules),
%   happens(E,T)  (narrative facts / trigger rules under completion of Happens,
%                  or a choice rule when Happens is not completed),
%   state constraints and observations as integrity constraints.
% The horizon is the constant maxtime (set with -c maxtime=N).

#const maxtime = 1.
time(0..maxtime).

#defined noninertial/1.
#defined initiates/3.
#defined terminates/3.
#defined releases/3.
#defined happens/2.

% ---------------------------------------------------------------- events
initiatedEv(F,T)  :- happens(E,T), initiates(E,F,T).
terminatedEv(F,T) :- happens(E,T), terminates(E,F,T).
releasedEv(F,T)   :- happens(E,T), releases(E,F,T).

% Happens at the last timepoint is ruled out.
:- happens(E,maxtime).

% ---------------------------------------------------------------- ReleasedAt
% noninertial fluents are released at every timepoint; all other fluents are
% not released at time 0 (the DEC reasoner's automatic !ReleasedAt(f,0)).
releasedAt(F,T) :- noninertial(F), time(T).
% DEC11
releasedAt(F,T+1) :- releasedEv(F,T), time(T), T < maxtime.
% DEC8
releasedAt(F,T+1) :- releasedAt(F,T), not initiatedEv(F,T), not terminatedEv(F,T),
                     T < maxtime.
% DEC7 (holds by minimality; stated for clarity)
:- releasedAt(F,T+1), not releasedAt(F,T), not releasedEv(F,T), time(T), T < maxtime.
% DEC9/DEC10, ReleasedAt part
:- releasedAt(F,T+1), initiatedEv(F,T).
:- releasedAt(F,T+1), terminatedEv(F,T).

% ---------------------------------------------------------------- HoldsAt
% initial state is open; released fluents are open
{ holdsAt(F,0) } :- fluent(F).
{ holdsAt(F,T) } :- releasedAt(F,T), T > 0.
% DEC9
holdsAt(F,T+1) :- initiatedEv(F,T), T < maxtime.
% DEC10
:- holdsAt(F,T+1), terminatedEv(F,T).
% DEC5 (inertia, positive)
holdsAt(F,T+1) :- holdsAt(F,T), not releasedAt(F,T+1), not terminatedEv(F,T),
                  T < maxtime.
% DEC6 (inertia, negative).  Holds by minimality unless some other rule
% (e.g. a trajectory axiom) derives holdsAt; then it must be checked.
:- holdsAt(F,T+1), not holdsAt(F,T), not releasedAt(F,T+1), not initiatedEv(F,T),
   time(T), T < maxtime.

#show holdsAt/2.
#show happens/2.
