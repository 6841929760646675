; The stack action lacks the ')' that closes its precondition.
(define (domain blocksworld)
  (:requirements :strips)
  (:predicates (on ?x ?y) (clear ?x) (holding ?x))
  (:action stack
    :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y)
    :effect (and (not (holding ?x)) (on ?x ?y))))
