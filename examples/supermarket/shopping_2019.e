; The 2019 CRAM Shopping Demo (cram_pr2_shopping_demo/src/plans.lisp, master, December
; 2019) in the supermarket world.  The plan puts two articles from the table into the
; top row of the shelf (transporting), then takes two from the shelf into a basket:
; it goes to its placing pose, detects the article, positions its arms, fetches it and
; places it at a pose computed from the basket's (an external).  The events the plan
; performs that supermarket.e lacks are declared here; see binding_2019.toml.
; Check: seecer verify PLANS.lisp --env shopping_2019.e --binding binding_2019.toml
;          --entry cram-pr2-shopping-demo::demo

load supermarket.e

object Dove, Heitmann, Denkmit

; Where the plan expects the articles: Denkmit and Heitmann on the table (where its
; transporting looks for them), Dove on the shelf but not in the top row (whose left
; sections the plan fills).  Where exactly is open.
[place] HoldsAt(At(Denkmit,place),0) -> IsTable(place).
[place] HoldsAt(At(Heitmann,place),0) -> IsTable(place).
[place] HoldsAt(At(Dove,place),0) -> !IsTable(place) & !InRow(place,Top).

; No shelf rows are assigned here (AllInAssignedRow is for Shelf Filling).
[object,row] !AssignedRow(object,row).

; ---------------------------------------------------------------- positioning the arms
; (type positioning-arm) with joint states or a named configuration: the arms' posture
; is not modelled, so it changes nothing (and cannot fail).
event PositioningArm()

; ---------------------------------------------------------------- fetching
; (type fetching) (arm A) (object O): CRAM's fetching finds its own pose to pick from.
; The plan's object is the value its detecting returned, the place where the article
; was seen (ReturnVal); fetching takes the article standing there into the empty
; gripper.  Fetching from Nowhere, a place where nothing stands, or with a full gripper
; is an error and changes nothing.
event Fetching(arm,location)

predicate CanFetch(arm,object,location,time)
[arm,object,location,time] CanFetch(arm,object,location,time) <->
  {place} place=location & HoldsAt(At(object,place),time) &
  !{object2} HoldsAt(Holding(arm,object2),time).

[arm,object,location,time] CanFetch(arm,object,location,time) ->
  Initiates(Fetching(arm,location),Holding(arm,object),time).
[arm,object,location,time] CanFetch(arm,object,location,time) ->
  Terminates(Fetching(arm,location),At(object,location),time).
[arm,location,time] (!{object} CanFetch(arm,object,location,time)) ->
  Initiates(Fetching(arm,location),Error(),time).

; ---------------------------------------------------------------- placing what the arm holds
; (type placing) (arm A) (object O) (target (a location (pose P))), as the 2019 plan
; writes it: O is the place detecting returned, so the event reads the arm and the
; target and places what the arm holds, under the rules of Placing (reach, collision).
event PlacingHeld(arm,place)

[arm,object,place,time] HoldsAt(Holding(arm,object),time) & CanReach(arm,place,time) ->
  Initiates(PlacingHeld(arm,place),At(object,place),time).
[arm,object,place,time] HoldsAt(Holding(arm,object),time) & CanReach(arm,place,time) ->
  Terminates(PlacingHeld(arm,place),Holding(arm,object),time).
[arm,place,time] !({object} HoldsAt(Holding(arm,object),time)) | !CanReach(arm,place,time) |
  ({object2,object} HoldsAt(Holding(arm,object),time) & object2!=object &
                    HoldsAt(At(object2,place),time)) ->
  Initiates(PlacingHeld(arm,place),Error(),time).

; ---------------------------------------------------------------- transporting
; (type transporting) (object O) (location L) (target (a location (pose P))): CRAM's
; transporting searches O near L, fetches and delivers it to P on its own (it finds its
; own poses).  So it succeeds when O stands somewhere and no gripper holds anything: O
; is then at P.  Otherwise it is an error and changes nothing.  Delivering to an
; occupied place puts O there (a collision) and is an error.
event Transporting(object,place)

predicate CanTransport(object,time)
[object,time] CanTransport(object,time) <->
  ({place} HoldsAt(At(object,place),time)) & !{arm,object2} HoldsAt(Holding(arm,object2),time).

[object,place,time] CanTransport(object,time) ->
  Initiates(Transporting(object,place),At(object,place),time).
[object,place1,place2,time] CanTransport(object,time) & place1!=place2 ->
  Terminates(Transporting(object,place1),At(object,place2),time).
[object,place,time] !CanTransport(object,time) |
  ({object2} object2!=object & HoldsAt(At(object2,place),time)) ->
  Initiates(Transporting(object,place),Error(),time).
