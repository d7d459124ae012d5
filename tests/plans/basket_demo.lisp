;;; A plan written for seecer's tests in the style of the 2019 CRAM Shopping Demo: read
;;; without its package.lisp, poses as globals, a simulated-robot wrapper, detecting's
;;; result stored with setf, a joint-state list as data, bullet-world calls (externals),
;;; and a designator that is built but never performed.
(in-package :basket-demo)

(defparameter *shelf-spot-a* (cl-transforms-stamped:make-pose-stamped
                              "map" 0 (cl-transforms:make-3d-vector -1 1 1.2)
                              (cl-transforms:make-identity-rotation)))

(defparameter *drop-base* (cl-transforms-stamped:make-pose-stamped
                           "map" 0 (cl-transforms:make-3d-vector 1 -0.5 0)
                           (cl-transforms:make-quaternion 0 0 1 1)))

(defun shelve (?kind ?where)
  (let ((?item (desig:an object (type ?kind))))
    (exe:perform (desig:an action (type transporting) (object ?item)
                           (location (desig:a location (pose *shelf-spot-a*)))
                           (target (desig:a location (pose ?where)))))))

(defun into-basket (?kind)
  (let ((?seen (desig:an object (type ?kind)))
        (?base *drop-base*))
    (exe:perform (desig:an action (type going) (target (desig:a location (pose ?base)))))
    (desig:an action (type looking)
              (target (desig:a location
                                (pose (cl-transforms-stamped:make-pose-stamped
                                       "map" 0 (cl-transforms:make-3d-vector 1 0 1)
                                       (cl-transforms:make-quaternion))))))
    (setf ?seen (exe:perform (desig:a motion (type detecting) (object ?seen))))
    (exe:perform (desig:an action (type positioning-arm)
                           (left-joint-states ((l_elbow_flex_joint -1.0)))
                           (right-configuration park)))
    (exe:perform (desig:an action (type fetching) (object ?seen) (arm :right)))
    (setf (btr:joint-state (btr:get-robot-object) "l_elbow_flex_joint") -1.0)
    (let ((?drop (cl-transforms-stamped:pose->pose-stamped
                  "map" 0 (cl-transforms:transform->pose
                           (btr:pose (btr:object btr:*current-bullet-world* :basket))))))
      (btr:add-vis-axis-object ?drop)
      (exe:perform (desig:an action (type placing) (object ?seen) (arm :right)
                             (target (desig:a location (pose ?drop))))))))

(defun demo ()
  (urdf-proj:with-simulated-robot
    (shelve :heitmann *shelf-spot-a*)
    (into-basket :dove)))
