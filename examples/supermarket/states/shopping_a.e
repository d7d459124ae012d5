; One initial state of the Shopping Demo (for `seecer sequence` cross-checks):
; Dove on the bottom far-right section, Heitmann on the top left one; the robot
; at the central grasp pose with its torso low.
load ../shopping.e
HoldsAt(At(Dove,BottomFarRight),0).
HoldsAt(At(Heitmann,TopLeft),0).
HoldsAt(RobotAt(GraspPoseCentral),0).
HoldsAt(Torso(Low),0).
