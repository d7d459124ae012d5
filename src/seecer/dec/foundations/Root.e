; seecer foundations: Root.e
; The root sorts every domain starts from: truth values, integers, and the
; reified sorts of predicate and function symbols.

sort boolean
sort integer
reified sort predicate
reified sort function
