(define (domain blocksworld)
  (:requirements :strips)
  (:predicates (clear ?x)))
  (:action noop :parameters () :effect ()))
