;;; Shelf Filling with 6 objects (generated from ../shelf_filling.lisp).
;;;
;;; The objects stand anywhere, on the table or on the shelf.  The PR2 detects them
;;; all from the detection pose and keeps a belief state: where each object is and
;;; which places are occupied.  Objects already in their row stay.  The others are
;;; carried one by one to a free section of their row that the grasping arm can
;;; reach: an object on the shelf must be grasped with the arm on its side (left
;;; for y >= 0, right for y < 0) and so can only go to that side of its row; an
;;; object on the table can be grasped with either arm, so any free section of its
;;; row will do.  An object whose row has no such free section yet is postponed to
;;; the end of the list and retried once other objects have left.
;;;
;;; Verify against supermarket.e (shelf_filling.e):
;;;   seecer verify shelf_filling_6.lisp --env shelf_filling_6.e --binding binding.toml \
;;;     --only NoError --only IntendedEffects --only NoCollision --only AllInAssignedRow
;;; Entry: MAIN, no arguments.  Expected: UNSAFE (AllInAssignedRow): the deadlock
;;; of 5 objects, with Denkmit and Juice (Bottom) in their row: Dove MiddleLeft,
;;; Heitmann TableD, Denkmit BottomFarRight, Milk (Top) MiddleFarLeft, Cereal (Middle)
;;; TopFarLeft, Juice BottomRight.  Dove goes to TopLeft, Heitmann to MiddleLeft; then
;;; Milk waits for the top row's left half (Dove, Cereal) and Cereal for the middle
;;; row's (Heitmann, Milk), whatever *max-rounds*.  Checked concretely from that state
;;; (tests/test_scaling_instances.py): Milk and Cereal end out of their rows.

(in-package :shelf-filling)

(defparameter *objects* '(:dove :heitmann :denkmit :milk :cereal :juice))
(defparameter *assigned-rows*
  '((:dove :top)
    (:heitmann :middle)
    (:denkmit :bottom)
    (:milk :top)
    (:cereal :middle)
    (:juice :bottom)))

(defparameter *shelf-sections*
  '(:top-far-left :top-left :top-right :top-far-right
    :middle-far-left :middle-left :middle-right :middle-far-right
    :bottom-far-left :bottom-left :bottom-right :bottom-far-right))
(defparameter *table-sections* '(:table-a :table-b :table-c :table-d))

;; rounds of the main loop: every object moves at most once (straight into its
;; row) and waits only for others to move; two rounds per object suffice (with
;; three objects every initial state needs at most four)
(defparameter *max-rounds* (* 2 (length *objects*)))

;; orientations: facing the shelf (-pi/2 about z) and facing the table (pi)
(defparameter *facing-shelf* (cl-transforms:make-quaternion 0 0 -0.7071068 0.7071068))
(defparameter *facing-table* (cl-transforms:make-quaternion 0 0 1 0))

(defun map-pose (x y z orientation)
  (cl-transforms-stamped:make-pose-stamped
   "map" 0.0 (cl-transforms:make-3d-vector x y z) orientation))

(defun go-to (?pose)
  (exe:perform (desig:an action
                         (type going)
                         (target (desig:a location (pose ?pose))))))

(defun torso-height (z)
  "The torso height from which the arms reach things at height Z (metres)."
  (cond ((< z 0.85) :low)
        ((< z 1.15) :medium)
        (t :high)))

(defun move-torso (?height)
  (exe:perform (desig:an action (type moving-torso) (joint-angle ?height))))

(defun on-table-p (place)
  (member place *table-sections*))

(defun row-of (section)
  (cond ((< (z section) 0.85) :bottom)
        ((< (z section) 1.15) :middle)
        (t :top)))

(defun arm-for (section)
  "The arm on the side of a shelf section."
  (if (< (y section) 0) :right :left))

(defun grasp-pose (place)
  "Where to stand to reach PLACE."
  (cond ((on-table-p place) (map-pose -2.45 0.5 0 *facing-table*))
        ((>= (y place) 0.8) (map-pose -1.0 -0.35 0 *facing-shelf*))
        ((<= (y place) -0.8) (map-pose -2.0 -0.35 0 *facing-shelf*))
        (t (map-pose -1.5 -0.3 0 *facing-shelf*))))

(defun assigned-row (object)
  (second (assoc object *assigned-rows*)))

(defun free-section (row arm occupied)
  "A section of ROW not in OCCUPIED that ARM reaches (any arm when ARM is NIL), or NIL."
  (loop for section in *shelf-sections*
        when (and (eq (row-of section) row)
                  (not (member section occupied))
                  (or (null arm) (eq (arm-for section) arm)))
          return section))

(defun move-object (?object place ?target ?arm)
  "Carry ?OBJECT from PLACE to the shelf section ?TARGET with ?ARM."
  (go-to (grasp-pose place))
  (move-torso (torso-height (z place)))
  (exe:perform (desig:an action
                         (type picking-up)
                         (arm ?arm)
                         (grasp left-side)
                         (object (desig:an object (type ?object)))))
  (go-to (grasp-pose ?target))
  (move-torso (torso-height (z ?target)))
  (exe:perform (desig:an action
                         (type placing)
                         (arm ?arm)
                         (object (desig:an object (type ?object)))
                         (target (desig:a location (pose ?target))))))

(defun detect-objects (objects)
  "Detect every object from the detection pose; returns (object place) pairs in order."
  (let ((?detection-pose (map-pose -1.5 1.0 0 *facing-shelf*))
        (detected nil))
    (go-to ?detection-pose)
    (dolist (?object objects)
      (let ((?position (exe:perform (desig:a motion
                                             (type detecting)
                                             (object (desig:an object (type ?object)))))))
        (unless (eq ?position :nowhere)
          (push (list ?object ?position) detected))))
    (reverse detected)))

(defun fill-shelf (objects)
  (let* ((detected (detect-objects objects))
         (occupied (mapcar #'second detected))
         (todo nil))
    ;; what is not yet in its row
    (dolist (entry detected)
      (let ((place (second entry)))
        (unless (and (not (on-table-p place))
                     (eq (row-of place) (assigned-row (first entry))))
          (setf todo (append todo (list entry))))))
    (loop repeat *max-rounds*
          while todo
          do (let* ((entry (pop todo))
                    (object (first entry))
                    (place (second entry))
                    (arm (if (on-table-p place) nil (arm-for place)))
                    (target (free-section (assigned-row object) arm occupied)))
               (if target
                   (progn
                     (move-object object place target (if arm arm (arm-for target)))
                     (setf occupied (cons target (remove place occupied))))
                   ;; no free section yet: retry after the others
                   (setf todo (append todo (list entry))))))
    todo))

(defun main ()
  (fill-shelf *objects*))
