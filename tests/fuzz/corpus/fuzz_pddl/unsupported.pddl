(define (domain d) (:requirements :strips :conditional-effects)
  (:predicates (p ?x) (q))
  (:action a :parameters (?x) :precondition (or (p ?x) (q)) :effect (when (q) (forall (?y) (p ?y)))))
