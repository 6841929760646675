(define (domain blocksworld)
  (:requirements :strips)
  (:predicates (clear ?x) (holding ?x))
  (:action clear-all
    :parameters ()
    :precondition (forall (?x) (clear ?x))
    :effect ()))
