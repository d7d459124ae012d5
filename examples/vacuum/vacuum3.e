; The vacuum world with three rooms: vacuum.e with `range room 1 3`
; (ranges are last-wins, so this one overrides vacuum.e's `range room 1 2`).

load vacuum.e

range room 1 3
