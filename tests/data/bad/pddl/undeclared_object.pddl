; Against tests/data/pddl/blocksworld_domain.pddl: block d is not among the objects.
(define (problem sussman)
  (:domain blocksworld)
  (:objects a b c - block)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty))
  (:goal (and (on a b) (on b d))))
