; The supermarket world of the seecer paper's evaluation (issue 6): a two-armed
; robot (a PR2) in front of a shelf and a table, after the CRAM Shopping Demo.
;
; This file is shared by all scenarios; it declares no objects.  A scenario file
; (shopping.e, shelf_filling.e, ...) loads it and declares the objects (and, for
; Shelf Filling, their assigned rows).  No `range time`: `seecer sequence` and
; `seecer verify` set the horizon.
;
; Plans see this world through docs/binding.md and binding.toml:
;   (type going) (target (a location (pose P)))        -> Going(robotpose)
;   (type moving-torso) (joint-angle H)                -> MovingTorso(height)
;   (type detecting) (object (an object (type O)))     -> Detecting(object)
;   (type picking-up) (arm A) (object (an object ...)) -> PickingUp(arm,object)
;   (type placing) (arm A) (object ...) (target (a location (pose P)))
;                                                      -> Placing(arm,object,place)
; Detecting returns the place where the object is (ReturnVal), or Nowhere.
; (y P) and (z P) of a place read the coordinate tables Y and Z (centimetres).
;
; The shelf has three rows (Top, Middle, Bottom) of four sections (FarLeft,
; Left, Right, FarRight).  The robot stands at one of five poses: three grasp
; poses in front of the shelf (left, central, right), the detection pose further
; away (the only pose from which the shelf and the table can be seen), and the
; pose in front of the table.  Seen from the central grasp pose, the far-left
; sections are at y >= 0.8 m, the far-right ones at y <= -0.8 m:
;   from GraspPoseLeft    the left arm reaches the far-left sections,
;   from GraspPoseCentral the left arm reaches the left sections (0 <= y < 0.8)
;                         and the right arm the right sections (-0.8 < y < 0),
;   from GraspPoseRight   the right arm reaches the far-right sections,
;   from TablePose        both arms reach every table section,
; and only with the torso at the height of the row (Low: bottom row and table,
; Medium: middle row, High: top row).
;
; Actions have no preconditions.  A wrong action has no effect but raises the
; Error fluent: picking up an object that is not detected, not reachable, or
; with a full gripper; placing what the arm does not hold, or out of reach;
; detecting from anywhere but the detection pose.  Placing on an occupied
; section does put the object there (a collision) and raises Error.

load foundations/Root.e
load foundations/EC.e

; ---------------------------------------------------------------- sorts
sort object                  ; the movable objects (declared by the scenario)
sort location                ; what detecting can return
sort place: location         ; where an object can stand
sort shelfsection: place
sort tablesection: place
sort robotpose
sort arm
sort height                  ; of the torso
sort row                     ; of the shelf

location Nowhere             ; detecting returns it when it sees nothing
shelfsection TopFarLeft, TopLeft, TopRight, TopFarRight
shelfsection MiddleFarLeft, MiddleLeft, MiddleRight, MiddleFarRight
shelfsection BottomFarLeft, BottomLeft, BottomRight, BottomFarRight
tablesection TableA, TableB, TableC, TableD
robotpose DetectionPose, GraspPoseLeft, GraspPoseCentral, GraspPoseRight, TablePose
arm Left, Right
height Low, Medium, High
row Top, Middle, Bottom

; ---------------------------------------------------------------- coordinates
; Lateral coordinate y (shelf: seen from the central grasp pose; table: in the
; map frame) and height z, in centimetres.
function Y(place): integer
function Z(place): integer
Y(TopFarLeft)=110.  Y(TopLeft)=40.  Y(TopRight)=-40.  Y(TopFarRight)=-110.
Y(MiddleFarLeft)=110. Y(MiddleLeft)=40. Y(MiddleRight)=-40. Y(MiddleFarRight)=-110.
Y(BottomFarLeft)=110. Y(BottomLeft)=40. Y(BottomRight)=-40. Y(BottomFarRight)=-110.
Z(TopFarLeft)=130.  Z(TopLeft)=130.  Z(TopRight)=130.  Z(TopFarRight)=130.
Z(MiddleFarLeft)=100. Z(MiddleLeft)=100. Z(MiddleRight)=100. Z(MiddleFarRight)=100.
Z(BottomFarLeft)=70. Z(BottomLeft)=70. Z(BottomRight)=70. Z(BottomFarRight)=70.
Y(TableA)=20. Y(TableB)=35. Y(TableC)=50. Y(TableD)=65.
Z(TableA)=75. Z(TableB)=75. Z(TableC)=75. Z(TableD)=75.

; ---------------------------------------------------------------- geometry
predicate IsTable(place)
predicate InRow(place,row)
predicate TorsoFits(height,place)
predicate Reach(arm,robotpose,place)

[place] IsTable(place) <-> {tablesection} place=tablesection.

[place,row] InRow(place,row) <->
  !IsTable(place) &
  ((row=Bottom & Z(place)<85) |
   (row=Middle & Z(place)>=85 & Z(place)<115) |
   (row=Top & Z(place)>=115)).

[height,place] TorsoFits(height,place) <->
  (height=Low & Z(place)<85) |
  (height=Medium & Z(place)>=85 & Z(place)<115) |
  (height=High & Z(place)>=115).

[arm,robotpose,place] Reach(arm,robotpose,place) <->
  (IsTable(place) & robotpose=TablePose) |
  (!IsTable(place) &
   ((robotpose=GraspPoseLeft & arm=Left & Y(place)>=80) |
    (robotpose=GraspPoseCentral & arm=Left & Y(place)>=0 & Y(place)<80) |
    (robotpose=GraspPoseCentral & arm=Right & Y(place)<0 & Y(place)>-80) |
    (robotpose=GraspPoseRight & arm=Right & Y(place)<=-80))).

; ---------------------------------------------------------------- fluents and events
fluent At(object,place)          ; the object stands at the place
fluent Holding(arm,object)       ; the arm's gripper holds the object
fluent RobotAt(robotpose)
fluent Torso(height)
fluent Detected(object)          ; the robot has seen the object (and tracks it)
fluent Error()                   ; a failed action happened (stays)
fluent ReturnVal(location)       ; the result of the last detecting

event Going(robotpose)
event MovingTorso(height)
event Detecting(object)
event PickingUp(arm,object)
event Placing(arm,object,place)

; ---------------------------------------------------------------- initial state
; Open apart from: every object stands at exactly one place, no two at the same
; place, nothing is held or detected yet, no error, the robot at exactly one pose
; with its torso at exactly one height, ReturnVal is Nowhere.
[object] {place} HoldsAt(At(object,place),0).
[object,place1,place2] HoldsAt(At(object,place1),0) & HoldsAt(At(object,place2),0) -> place1=place2.
[object1,object2,place] HoldsAt(At(object1,place),0) & HoldsAt(At(object2,place),0) -> object1=object2.
[arm,object] !HoldsAt(Holding(arm,object),0).
[object] !HoldsAt(Detected(object),0).
!HoldsAt(Error(),0).
{robotpose} HoldsAt(RobotAt(robotpose),0).
[robotpose1,robotpose2] HoldsAt(RobotAt(robotpose1),0) & HoldsAt(RobotAt(robotpose2),0) -> robotpose1=robotpose2.
{height} HoldsAt(Torso(height),0).
[height1,height2] HoldsAt(Torso(height1),0) & HoldsAt(Torso(height2),0) -> height1=height2.
[location] HoldsAt(ReturnVal(location),0) <-> location=Nowhere.

; ---------------------------------------------------------------- going, moving the torso
[robotpose,time] Initiates(Going(robotpose),RobotAt(robotpose),time).
[robotpose1,robotpose2,time] robotpose1!=robotpose2 -> Terminates(Going(robotpose1),RobotAt(robotpose2),time).

[height,time] Initiates(MovingTorso(height),Torso(height),time).
[height1,height2,time] height1!=height2 -> Terminates(MovingTorso(height1),Torso(height2),time).

; ---------------------------------------------------------------- detecting
; From the detection pose the robot sees every object that stands somewhere:
; it is detected and ReturnVal becomes its place; otherwise ReturnVal becomes
; Nowhere.  Detecting from any other pose is an error.
[object,place,time] HoldsAt(RobotAt(DetectionPose),time) & HoldsAt(At(object,place),time) ->
  Initiates(Detecting(object),Detected(object),time).
[object,place,time] HoldsAt(RobotAt(DetectionPose),time) & HoldsAt(At(object,place),time) ->
  Initiates(Detecting(object),ReturnVal(place),time).
[object,place,time] !(HoldsAt(RobotAt(DetectionPose),time) & HoldsAt(At(object,place),time)) ->
  Terminates(Detecting(object),ReturnVal(place),time).
[object,time] !(HoldsAt(RobotAt(DetectionPose),time) & {place} HoldsAt(At(object,place),time)) ->
  Initiates(Detecting(object),ReturnVal(Nowhere),time).
[object,place,time] HoldsAt(RobotAt(DetectionPose),time) & HoldsAt(At(object,place),time) ->
  Terminates(Detecting(object),ReturnVal(Nowhere),time).
[object,time] !HoldsAt(RobotAt(DetectionPose),time) -> Initiates(Detecting(object),Error(),time).

; ---------------------------------------------------------------- reaching
; The arm can reach the place from where the robot stands, at its torso height.
predicate CanReach(arm,place,time)
[arm,place,time] CanReach(arm,place,time) <->
  {robotpose,height} HoldsAt(RobotAt(robotpose),time) & Reach(arm,robotpose,place) &
                     HoldsAt(Torso(height),time) & TorsoFits(height,place).

; ---------------------------------------------------------------- picking up
; Succeeds when the object is detected, stands at a reachable place and the
; gripper is empty; otherwise it is an error.
predicate CanPick(arm,object,place,time)
[arm,object,place,time] CanPick(arm,object,place,time) <->
  HoldsAt(At(object,place),time) & HoldsAt(Detected(object),time) & CanReach(arm,place,time) &
  !{object2} HoldsAt(Holding(arm,object2),time).

[arm,object,place,time] CanPick(arm,object,place,time) -> Initiates(PickingUp(arm,object),Holding(arm,object),time).
[arm,object,place,time] CanPick(arm,object,place,time) -> Terminates(PickingUp(arm,object),At(object,place),time).
[arm,object,time] (!{place} CanPick(arm,object,place,time)) -> Initiates(PickingUp(arm,object),Error(),time).

; ---------------------------------------------------------------- placing
; Succeeds when the arm holds the object and reaches the place; otherwise it is
; an error.  Placing on an occupied place collides (and is an error).
[arm,object,place,time] HoldsAt(Holding(arm,object),time) & CanReach(arm,place,time) ->
  Initiates(Placing(arm,object,place),At(object,place),time).
[arm,object,place,time] HoldsAt(Holding(arm,object),time) & CanReach(arm,place,time) ->
  Terminates(Placing(arm,object,place),Holding(arm,object),time).
[arm,object,place,time] !(HoldsAt(Holding(arm,object),time) & CanReach(arm,place,time)) |
  ({object2} object2!=object & HoldsAt(At(object2,place),time)) ->
  Initiates(Placing(arm,object,place),Error(),time).

; ---------------------------------------------------------------- properties
; Check a plan with --only: the Shopping Demo with NoError, IntendedEffects,
; NoCollision, AllOnTable; Shelf Filling with NoError, IntendedEffects,
; NoCollision, AllInAssignedRow (its scenario defines AssignedRow).
predicate AssignedRow(object,row)

safety NoError: [time] !HoldsAt(Error(),time).

safety IntendedEffects:
  ([robotpose,time] Happens(Going(robotpose),time) -> HoldsAt(RobotAt(robotpose),time+1)) &
  ([height,time] Happens(MovingTorso(height),time) -> HoldsAt(Torso(height),time+1)) &
  ([object,time] Happens(Detecting(object),time) -> HoldsAt(Detected(object),time+1)) &
  ([arm,object,time] Happens(PickingUp(arm,object),time) -> HoldsAt(Holding(arm,object),time+1)) &
  ([arm,object,place,time] Happens(Placing(arm,object,place),time) -> HoldsAt(At(object,place),time+1)).

safety NoCollision: [object1,object2,place,time]
  HoldsAt(At(object1,place),time) & HoldsAt(At(object2,place),time) -> object1=object2.

; The goals differ per scenario: shopping.e (every object on the table) and
; shelf_filling.e (every object in its assigned row) declare their own.
