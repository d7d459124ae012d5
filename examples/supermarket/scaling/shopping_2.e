; Shopping Demo scaling point: 2 articles on the shelf (see ../shopping.e).
; Plan: shopping_demo_2.lisp; binding: binding.toml (this directory).

load ../supermarket.e

object Dove, Heitmann

[object,place] HoldsAt(At(object,place),0) -> !IsTable(place).
[object,row] !AssignedRow(object,row).

; Goal of the Shopping Demo: at the end every object is on the table.
goal AllOnTable: [object] {tablesection} HoldsAt(At(object,tablesection),End).
