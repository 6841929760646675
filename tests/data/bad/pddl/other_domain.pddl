; Against tests/data/pddl/blocksworld_domain.pddl.
(define (problem tour)
  (:domain rooms)
  (:objects kitchen - room)
  (:init (at hall))
  (:goal (visited kitchen)))
