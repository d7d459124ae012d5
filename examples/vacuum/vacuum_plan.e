; The vacuum world with sensing, for `seecer verify` (paper Example 5, Figure 6).
;
; Detect tells the plan whether the robot's room is dirty: after Detect at t,
; the 0-ary fluent ReturnVal holds at t+1 exactly when the room was dirty at t.

load vacuum.e

event Detect
fluent ReturnVal()

[room,time]
HoldsAt(RobotInRoom(room),time) & HoldsAt(Dirty(room),time) ->
Initiates(Detect,ReturnVal(),time).

[room,time]
HoldsAt(RobotInRoom(room),time) & !HoldsAt(Dirty(room),time) ->
Terminates(Detect,ReturnVal(),time).
