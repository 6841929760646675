(define (domain blocksworld)
  (:predicates (on ?x ?y) (holding ?x))
  (:action stack
    :parameters (?x ?y)
    :precondition (holding ?x)
    :effect (on ?x)))
