; DEC reasoner count: 2
; The xor names A's argument `agent` and B's `agent1`, `agent2` (two of one sort):
; A(a) | B(a1,a2) for all a, a1, a2, so all A or all B hold; the mutex shares
; agent1: A(a1) -> !B(a1,a2). All A true and all B false, or all B true and all
; A false.
;
load foundations/Root.e
load foundations/EC.e
sort agent
agent X, Y
event A(agent)
event B(agent,agent)
xor A, B
range time 0 1
range offset 1 1
