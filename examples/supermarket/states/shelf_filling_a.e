; One initial state of Shelf Filling (for `seecer sequence` cross-checks):
; Dove (assigned Top) on the middle far-left section, Heitmann (Middle) and
; Denkmit (Bottom) on the top far-left and left sections, so Dove has to wait
; until both have left (shelf_filling_mod1 drops it instead).
load ../shelf_filling.e
HoldsAt(At(Dove,MiddleFarLeft),0).
HoldsAt(At(Heitmann,TopFarLeft),0).
HoldsAt(At(Denkmit,TopLeft),0).
HoldsAt(RobotAt(GraspPoseCentral),0).
HoldsAt(Torso(Low),0).
