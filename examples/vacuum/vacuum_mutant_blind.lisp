;;; Mutant: cleans without looking first. Unsafe: NoCleanWhenClean fails when a
;;; room starts clean.

(defun main ()
  (exe:perform (desig:an action (type left)))
  (exe:perform (desig:an action (type clean)))
  (exe:perform (desig:an action (type right)))
  (exe:perform (desig:an action (type clean))))
