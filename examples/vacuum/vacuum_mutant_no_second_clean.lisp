;;; Mutant: never cleans the second room. Unsafe: AllClean fails when room 2
;;; starts dirty.

(defun main ()
  (exe:perform (desig:an action (type left)))
  (when (exe:perform (desig:a motion (type detect)))
    (exe:perform (desig:an action (type clean))))
  (exe:perform (desig:an action (type right)))
  (exe:perform (desig:a motion (type detect))))
