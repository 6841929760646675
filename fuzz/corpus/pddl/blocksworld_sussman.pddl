; The Sussman anomaly: C sits on A; the goal is the tower A on B on C. Achieving either goal
; atom first and then the other fails, so a planner must interleave them (6 steps).
(define (problem sussman)
  (:domain blocksworld)
  (:objects a b c - block)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty))
  (:goal (and (on a b) (on b c))))
