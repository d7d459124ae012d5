; A delivery robot in a two-room flat (an example for `seecer dec`).
;
; The robot may start in either room, holding the parcel or not; the parcel
; starts in the hall. The narrative says what the robot did; the reasoner
; finds every world (initial state and timeline) consistent with it.

load foundations/Root.e
load foundations/EC.e

sort room
sort object
room Hall, Kitchen
object Parcel

fluent RobotIn(room)
fluent In(object,room)
fluent Holding(object)

event Go(room)
event PickUp(object)
event PutDown(object)

; Going to a room puts the robot there and nowhere else.
[room,time] Initiates(Go(room),RobotIn(room),time).
[room1,room2,time] room1!=room2 -> Terminates(Go(room1),RobotIn(room2),time).

; Picking up works only in the object's room; the object then moves with the robot.
[object,room,time]
HoldsAt(RobotIn(room),time) & HoldsAt(In(object,room),time) ->
Initiates(PickUp(object),Holding(object),time).

[object,room1,room2,time]
HoldsAt(Holding(object),time) & room1!=room2 ->
Terminates(Go(room1),In(object,room2),time).

[object,room,time]
HoldsAt(Holding(object),time) ->
Initiates(Go(room),In(object,room),time).

[object,time] Terminates(PutDown(object),Holding(object),time).

; State constraints: one room for the robot, one for each object.
[room1,room2,time] HoldsAt(RobotIn(room1),time) & HoldsAt(RobotIn(room2),time) -> room1=room2.
[time] {room} HoldsAt(RobotIn(room),time).
[object,room1,room2,time] HoldsAt(In(object,room1),time) & HoldsAt(In(object,room2),time) -> room1=room2.

; Observations and narrative.
HoldsAt(In(Parcel,Hall),0).
!HoldsAt(Holding(Parcel),0).
Happens(PickUp(Parcel),0).
Happens(Go(Kitchen),1).
Happens(PutDown(Parcel),2).

; The parcel ends up in the kitchen: so the pick-up must have worked, which
; tells us where the robot started (postdiction).
HoldsAt(In(Parcel,Kitchen),3).

completion Happens

range time 0 3
range offset 1 1
