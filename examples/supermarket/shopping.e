; Shopping Demo scenario: two objects standing somewhere on the shelf (where
; exactly is open); the robot is to bring them to the table.
; Check: --only NoError --only IntendedEffects --only NoCollision --only AllOnTable

load supermarket.e

object Dove, Heitmann

; The articles start on the shelf (the table is empty).
[object,place] HoldsAt(At(object,place),0) -> !IsTable(place).

; No shelf rows are assigned here (AllInAssignedRow is for Shelf Filling).
[object,row] !AssignedRow(object,row).

; Goal of the Shopping Demo: at the end every object is on the table.
goal AllOnTable: [object] {tablesection} HoldsAt(At(object,tablesection),End).
