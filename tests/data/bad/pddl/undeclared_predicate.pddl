(define (domain blocksworld)
  (:predicates (clear ?x) (holding ?x))
  (:action pick
    :parameters (?x)
    :precondition (and (clear ?x) (ontable ?x))
    :effect (holding ?x)))
