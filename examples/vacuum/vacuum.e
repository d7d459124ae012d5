; The vacuum world (Examples 2-4 of the seecer paper), for `seecer sequence`.
;
; A robot vacuum moves between rooms 1..n laid out in a row (n = 2 here; see
; vacuum3.e for n = 3). Left moves it to the room on its left (no effect in
; room 1), Right to the room on its right (no effect in room n), Clean makes
; its room not dirty. The initial state is open: the robot may start in any
; room, and any room may start dirty or clean.
;
; No `range time` here: `seecer sequence` sets the horizon from the actions.

load foundations/Root.e
load foundations/EC.e

sort room: integer
range room 1 2

fluent RobotInRoom(room)
fluent Dirty(room)

event Left
event Right
event Clean

; The robot is in exactly one room at every timepoint.
[room1,room2,time] HoldsAt(RobotInRoom(room1),time) & HoldsAt(RobotInRoom(room2),time) -> room1=room2.
[time] {room} HoldsAt(RobotInRoom(room),time).

; Left: from room r > 1 to room r-1.
[room1,room2,time] HoldsAt(RobotInRoom(room1),time) & room2=room1-1 -> Initiates(Left,RobotInRoom(room2),time).
[room,time] HoldsAt(RobotInRoom(room),time) & room>1 -> Terminates(Left,RobotInRoom(room),time).

; Right: from room r < n to room r+1 (RobotInRoom(r+1) exists only when r < n).
[room1,room2,time] HoldsAt(RobotInRoom(room1),time) & room2=room1+1 -> Initiates(Right,RobotInRoom(room2),time).
[room1,room2,time] HoldsAt(RobotInRoom(room1),time) & room2=room1+1 -> Terminates(Right,RobotInRoom(room1),time).

; Clean: the robot's room is no longer dirty.
[room,time] HoldsAt(RobotInRoom(room),time) -> Terminates(Clean,Dirty(room),time).

; Properties.
; Every room is clean when the sequence ends.
goal AllClean: [room] !HoldsAt(Dirty(room),End).
; Never clean a room that is already clean.
safety NoCleanWhenClean: [room,time] Happens(Clean,time) & HoldsAt(RobotInRoom(room),time) -> HoldsAt(Dirty(room),time).
