; One initial state of the Shopping Demo (for `seecer sequence` cross-checks):
; Dove on the bottom left section, Heitmann on the top far-left one; the robot
; at the central grasp pose with its torso low.  shopping_demo_mod1 grasps both
; with the wrong pose/arm, shopping_demo_mod2 detects from the grasp pose.
load ../shopping.e
HoldsAt(At(Dove,BottomLeft),0).
HoldsAt(At(Heitmann,TopFarLeft),0).
HoldsAt(RobotAt(GraspPoseCentral),0).
HoldsAt(Torso(Low),0).
