; A disjunctive goal from the Sussman start: A on B with B on the table, or B on A above the
; table. Both disjuncts take 4 steps (C must leave A first either way).
(define (problem either-tower)
  (:domain blocksworld)
  (:requirements :disjunctive-preconditions)
  (:objects a b c - block)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty))
  (:goal (or (and (on a b) (ontable b))
             (and (on b a) (not (ontable b))))))
