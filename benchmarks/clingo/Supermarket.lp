% Supermarket trolley (benchmarks-ecasp/Supermarket12.e, Supermarket40.e)
#const t_a = 5.    % Push and Pull together
#const t_b = 10.   % Pull and Push together
event(push; pull).
fluent(forwards; backwards; spinning).
initiates(push,forwards,T)   :- time(T), not happens(pull,T).
terminates(push,backwards,T) :- time(T), not happens(pull,T).
initiates(pull,backwards,T)  :- time(T), not happens(push,T).
terminates(pull,forwards,T)  :- time(T), not happens(push,T).
initiates(pull,spinning,T)   :- happens(push,T).
terminates(pull,forwards,T)  :- happens(push,T).
terminates(pull,backwards,T) :- happens(push,T).
terminates(push,spinning,T)  :- time(T), not happens(pull,T).
terminates(pull,spinning,T)  :- time(T), not happens(push,T).
:- holdsAt(forwards,0).
:- holdsAt(backwards,0).
:- holdsAt(spinning,0).
% completion Happens
happens(push,t_a). happens(pull,t_a).
happens(pull,t_b). happens(push,t_b).
