(define (domain blocksworld)
  (:requirements :strips)
  (:predicates (clear ?x))
  (:functions (total-cost)))
