; Against tests/data/pddl/rooms_domain.pddl: lit takes a room, the hall is a corridor.
(define (problem tour)
  (:domain rooms)
  (:objects kitchen - room)
  (:init (at hall) (door hall kitchen) (lit hall))
  (:goal (visited kitchen)))
