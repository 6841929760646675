; Reverse a tower of four: A on B on C on D to D on C on B on A (optimal: 8 steps).
(define (problem reverse4)
  (:domain BlocksWorld)        ; names are case-insensitive
  (:objects A B C D - block)
  (:init (CLEAR a) (on a b) (on b c) (on c d) (ontable d) (handempty))
  (:goal (and (on d c) (on c b) (on b a))))
