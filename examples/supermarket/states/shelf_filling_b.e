; One initial state of Shelf Filling (for `seecer sequence` cross-checks):
; Dove (assigned Top) on the table, Heitmann (Middle) on the top far-left
; section, Denkmit (Bottom) already in its row.  shelf_filling_mod2 forgets that
; TopFarLeft is occupied and puts Dove onto Heitmann.
load ../shelf_filling.e
HoldsAt(At(Dove,TableA),0).
HoldsAt(At(Heitmann,TopFarLeft),0).
HoldsAt(At(Denkmit,BottomRight),0).
HoldsAt(RobotAt(GraspPoseCentral),0).
HoldsAt(Torso(Low),0).
