;;; Mutant: the detection test is inverted (cleans the clean rooms). Unsafe.

(defun clean-if-dirty ()
  (unless (exe:perform (desig:a motion (type detect)))
    (exe:perform (desig:an action (type clean)))))

(defun main ()
  (exe:perform (desig:an action (type left)))
  (clean-if-dirty)
  (exe:perform (desig:an action (type right)))
  (clean-if-dirty))
