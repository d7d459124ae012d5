; DEC reasoner count: 1
; Theta's one clause [!Red(I2), Red(I1)]: Red(I1) -> Red(I2); Red(I2) is in no
; Theta clause: false. So Red(I1) is false too. (Red(I1) is completed first, and
; its body mentions Red(I2) before Red(I2) is found false.)
;
load foundations/Root.e
load foundations/EC.e
sort item
item I1, I2
predicate Red(item)
Theta: Red(I2) -> Red(I1).
completion Theta Red
range time 0 1
range offset 1 1
