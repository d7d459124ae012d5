;;; The vacuum plan of the paper's Figure 6: go left, look, clean if dirty;
;;; go right, look, clean if dirty. Safe for AllClean and NoCleanWhenClean.

(defun clean-if-dirty ()
  (when (exe:perform (desig:a motion (type detect)))
    (exe:perform (desig:an action (type clean)))))

(defun main ()
  (exe:perform (desig:an action (type left)))
  (clean-if-dirty)
  (exe:perform (desig:an action (type right)))
  (clean-if-dirty))
