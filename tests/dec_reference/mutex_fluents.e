; DEC reasoner count: 6
; !F(t) | !G(t) at both timepoints; no events, so the state at 0 is kept at 1:
; (F,G) in {00, 10, 01}, and H free: 3 * 2.
;
load foundations/Root.e
load foundations/EC.e
fluent F()
fluent G()
fluent H()
mutex F, G
range time 0 1
range offset 1 1
