; Written for the planner tests: a cycle of towers, which no plan reaches. Every goal atom is
; reachable when deletes are ignored, so the search has to explore the whole state space.
(define (problem blocks-4-cycle)
(:domain BLOCKS)
(:objects D B A C - block)
(:INIT (CLEAR C) (CLEAR A) (CLEAR B) (CLEAR D) (ONTABLE C) (ONTABLE A)
 (ONTABLE B) (ONTABLE D) (HANDEMPTY))
(:goal (AND (ON A B) (ON B C) (ON C A)))
)
