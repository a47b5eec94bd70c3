(define (domain BLOCKS) (:requirements :strips :typing) (:types block)
 (:action pick-up :parameters (?x - block) :precondition (and (clear ?x) (ontable ?x)) :effect (holding ?x)))