(define (domain blocksworld)
  (:requirements :strips :typing :conditional-effects)
  (:predicates (clear ?x)))
