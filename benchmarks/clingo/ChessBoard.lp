% Chess board (benchmarks-ecasp/ChessBoard2.e, ChessBoard40.e)
#const t_throw = 1.
event(throw).
fluent(itsBlack; itsWhite; onBlack; onWhite).
noninertial(itsBlack; itsWhite).
initiates(throw,onWhite,T) :- holdsAt(itsWhite,T).
initiates(throw,onBlack,T) :- holdsAt(itsBlack,T).
% [time] HoldsAt(ItsWhite(),time) | HoldsAt(ItsBlack(),time).
:- time(T), not holdsAt(itsWhite,T), not holdsAt(itsBlack,T).
:- holdsAt(onWhite,0).
:- holdsAt(onBlack,0).
% completion Happens
happens(throw,t_throw).
:- not holdsAt(itsWhite,0).
:- not holdsAt(itsBlack,0).
:- not holdsAt(itsWhite,maxtime).
:- not holdsAt(itsBlack,maxtime).
