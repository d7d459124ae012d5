; Shopping Demo scaling point: 8 articles on the shelf (see ../shopping.e).
; Plan: shopping_demo_8.lisp; binding: binding.toml (this directory).

load ../supermarket.e

object Dove, Heitmann, Denkmit, Milk, Cereal, Juice, Coffee, Tea

; more table sections for more articles
tablesection TableE, TableF, TableG, TableH
Y(TableE)=80. Z(TableE)=75.
Y(TableF)=95. Z(TableF)=75.
Y(TableG)=110. Z(TableG)=75.
Y(TableH)=125. Z(TableH)=75.

[object,place] HoldsAt(At(object,place),0) -> !IsTable(place).
[object,row] !AssignedRow(object,row).

; Goal of the Shopping Demo: at the end every object is on the table.
goal AllOnTable: [object] {tablesection} HoldsAt(At(object,tablesection),End).
