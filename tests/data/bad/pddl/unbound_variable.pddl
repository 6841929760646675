(define (domain blocksworld)
  (:predicates (on ?x ?y) (holding ?x))
  (:action stack
    :parameters (?x)
    :precondition (holding ?x)
    :effect (on ?x ?y)))
