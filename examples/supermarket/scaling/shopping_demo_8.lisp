;;; The CRAM Shopping Demo with 8 articles (generated from ../shopping_demo.lisp).
;;;
;;; The PR2 goes to the detection pose and detects every article, then carries
;;; them one by one from the shelf to the table: it goes to the central grasp
;;; pose, chooses the arm from the article's y coordinate (going to the left or
;;; right grasp pose for articles far to the side), moves the torso to the
;;; article's height, picks it up, goes to the table and places it on the next
;;; free table section (y = 0.2, 0.35, ...).
;;;
;;; Verify against supermarket.e (shopping.e):
;;;   seecer verify shopping_demo_8.lisp --env shopping_8.e --binding binding.toml \
;;;     --only NoError --only IntendedEffects --only NoCollision --only AllOnTable
;;; Entry: MAIN, no arguments.  Expected: Safe.

(in-package :shopping-demo)

(defparameter *articles* '(:dove :heitmann :denkmit :milk :cereal :juice :coffee :tea))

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

(defun try-detecting (articles)
  "Detect every article from the detection pose; returns (article place) pairs, reversed."
  (let ((?detection-pose (map-pose -1.5 1.0 0 *facing-shelf*))
        (detected nil))
    (go-to ?detection-pose)
    (dolist (?article articles)
      (let ((?position (exe:perform (desig:a motion
                                             (type detecting)
                                             (object (desig:an object (type ?article)))))))
        (unless (eq ?position :nowhere)
          (push (list ?article ?position) detected))))
    detected))

(defun move-object (?article ?position ?destination)
  "Carry ?ARTICLE from shelf place ?POSITION to the table pose ?DESTINATION."
  (let ((?grasping-arm nil)
        (?grasp-pose (map-pose -1.5 -0.3 0 *facing-shelf*))
        (?grasp-pose-left (map-pose -1.0 -0.35 0 *facing-shelf*))
        (?grasp-pose-right (map-pose -2.0 -0.35 0 *facing-shelf*))
        (?table-pose (map-pose -2.45 0.5 0 *facing-table*)))
    (go-to ?grasp-pose)
    ;; the arm on the article's side; far to the side: the side grasp pose
    (if (< (y ?position) 0)
        (setf ?grasping-arm :right)
        (setf ?grasping-arm :left))
    (when (>= (y ?position) 0.8)
      (setf ?grasping-arm :left)
      (go-to ?grasp-pose-left))
    (when (<= (y ?position) -0.8)
      (setf ?grasping-arm :right)
      (go-to ?grasp-pose-right))
    (move-torso (torso-height (z ?position)))
    (exe:perform (desig:an action
                           (type picking-up)
                           (arm ?grasping-arm)
                           (grasp left-side)
                           (object (desig:an object (type ?article)))))
    (go-to ?table-pose)
    (move-torso (torso-height (cl-transforms:z (cl-transforms:origin ?destination))))
    (exe:perform (desig:an action
                           (type placing)
                           (arm ?grasping-arm)
                           (object (desig:an object (type ?article)))
                           (target (desig:a location (pose ?destination)))))))

(defun collect-articles (articles)
  (let ((detected (try-detecting articles))
        (y 0.2))
    (dolist (entry detected)
      (move-object (first entry) (second entry) (map-pose -3.1 y 0.75 *facing-shelf*))
      ;; the next free table section
      (setf y (+ y 0.15)))))

(defun main ()
  (collect-articles *articles*))
