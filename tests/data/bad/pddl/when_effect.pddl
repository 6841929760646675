(define (domain blocksworld)
  (:predicates (clear ?x) (holding ?x))
  (:action drop
    :parameters (?x)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (when (clear ?x) (holding ?x)))))
