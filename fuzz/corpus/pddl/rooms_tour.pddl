; Hall with three rooms off it (kitchen, study, attic off the study); visit the attic, and end
; either back in the hall or in a lit kitchen.
(define (problem tour)
  (:domain rooms)
  (:objects kitchen study attic - room)
  (:init (at hall)
         (door hall kitchen) (door kitchen hall)
         (door hall study) (door study hall)
         (door study attic) (door attic study)
         (door attic attic))   ; a door onto itself: equality keeps 'move attic attic' out
  (:goal (and (visited attic)
              (or (at hall) (and (at kitchen) (lit kitchen))))))
