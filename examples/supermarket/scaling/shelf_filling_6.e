; Shelf Filling scaling point: 6 objects anywhere (see ../shelf_filling.e).
; Plan: shelf_filling_6.lisp; binding: binding.toml (this directory).

load ../supermarket.e

object Dove, Heitmann, Denkmit, Milk, Cereal, Juice

AssignedRow(Dove,Top).
AssignedRow(Heitmann,Middle).
AssignedRow(Denkmit,Bottom).
AssignedRow(Milk,Top).
AssignedRow(Cereal,Middle).
AssignedRow(Juice,Bottom).
completion AssignedRow

; Goal of Shelf Filling: at the end every object is in its assigned shelf row.
goal AllInAssignedRow: [object,row] AssignedRow(object,row) ->
  {place} InRow(place,row) & HoldsAt(At(object,place),End).
