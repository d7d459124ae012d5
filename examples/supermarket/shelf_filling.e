; Shelf Filling scenario: three objects standing anywhere (on the table or on
; the shelf; where exactly is open), each with an assigned shelf row; the robot
; is to put every object somewhere in its row.
; Check: --only NoError --only IntendedEffects --only NoCollision --only AllInAssignedRow

load supermarket.e

object Dove, Heitmann, Denkmit

AssignedRow(Dove,Top).
AssignedRow(Heitmann,Middle).
AssignedRow(Denkmit,Bottom).
completion AssignedRow

; Goal of Shelf Filling: at the end every object is in its assigned shelf row.
goal AllInAssignedRow: [object,row] AssignedRow(object,row) ->
  {place} InRow(place,row) & HoldsAt(At(object,place),End).
