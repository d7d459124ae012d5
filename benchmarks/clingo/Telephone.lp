% Telephone (benchmarks-ecasp/Telephone3.e = Mueller2006/Chapter3/Telephone1.e, Telephone40.e)
#const t_pickup1 = 0.
#const t_dial = 1.
#const t_pickup2 = 2.
agent(agent1; agent2).
phone(phone1; phone2).
fluent(ringing(P1,P2)) :- phone(P1), phone(P2).
fluent(dialTone(P); busySignal(P); idle(P); disconnected(P)) :- phone(P).
fluent(connected(P1,P2)) :- phone(P1), phone(P2).
event(pickUp(A,P); setDown(A,P)) :- agent(A), phone(P).
event(dial(A,P1,P2)) :- agent(A), phone(P1), phone(P2).

initiates(pickUp(A,P),dialTone(P),T)  :- agent(A), holdsAt(idle(P),T).
terminates(pickUp(A,P),idle(P),T)     :- agent(A), holdsAt(idle(P),T).
initiates(setDown(A,P),idle(P),T)     :- agent(A), holdsAt(dialTone(P),T).
terminates(setDown(A,P),dialTone(P),T):- agent(A), holdsAt(dialTone(P),T).
initiates(dial(A,P1,P2),ringing(P1,P2),T) :- agent(A), holdsAt(dialTone(P1),T), holdsAt(idle(P2),T).
terminates(dial(A,P1,P2),dialTone(P1),T)  :- agent(A), holdsAt(dialTone(P1),T), holdsAt(idle(P2),T).
terminates(dial(A,P1,P2),idle(P2),T)      :- agent(A), holdsAt(dialTone(P1),T), holdsAt(idle(P2),T).
initiates(dial(A,P1,P2),busySignal(P1),T) :- agent(A), phone(P2), holdsAt(dialTone(P1),T), not holdsAt(idle(P2),T).
terminates(dial(A,P1,P2),dialTone(P1),T)  :- agent(A), phone(P2), holdsAt(dialTone(P1),T), not holdsAt(idle(P2),T).
initiates(setDown(A,P),idle(P),T)         :- agent(A), holdsAt(busySignal(P),T).
terminates(setDown(A,P),busySignal(P),T)  :- agent(A), holdsAt(busySignal(P),T).
initiates(setDown(A,P1),idle(P1),T)       :- agent(A), holdsAt(ringing(P1,P2),T).
initiates(setDown(A,P1),idle(P2),T)       :- agent(A), holdsAt(ringing(P1,P2),T).
terminates(setDown(A,P1),ringing(P1,P2),T):- agent(A), holdsAt(ringing(P1,P2),T).
initiates(pickUp(A,P2),connected(P1,P2),T):- agent(A), holdsAt(ringing(P1,P2),T).
terminates(pickUp(A,P2),ringing(P1,P2),T) :- agent(A), holdsAt(ringing(P1,P2),T).
initiates(setDown(A,P1),idle(P1),T)           :- agent(A), holdsAt(connected(P1,P2),T).
initiates(setDown(A,P1),disconnected(P2),T)   :- agent(A), holdsAt(connected(P1,P2),T).
terminates(setDown(A,P1),connected(P1,P2),T)  :- agent(A), holdsAt(connected(P1,P2),T).
initiates(setDown(A,P2),idle(P2),T)           :- agent(A), holdsAt(connected(P1,P2),T).
initiates(setDown(A,P2),disconnected(P1),T)   :- agent(A), holdsAt(connected(P1,P2),T).
terminates(setDown(A,P2),connected(P1,P2),T)  :- agent(A), holdsAt(connected(P1,P2),T).
initiates(setDown(A,P),idle(P),T)             :- agent(A), holdsAt(disconnected(P),T).
terminates(setDown(A,P),disconnected(P),T)    :- agent(A), holdsAt(disconnected(P),T).

% completion Delta Happens
happens(pickUp(agent1,phone1),t_pickup1).
happens(dial(agent1,phone1,phone2),t_dial).
happens(pickUp(agent2,phone2),t_pickup2).

:- phone(P), not holdsAt(idle(P),0).
:- holdsAt(dialTone(P),0).
:- holdsAt(busySignal(P),0).
:- holdsAt(ringing(P1,P2),0).
:- holdsAt(connected(P1,P2),0).
:- holdsAt(disconnected(P),0).
