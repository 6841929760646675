; A robot moves between rooms through doors; it may only enter a lit room or the hall, and
; lights a neighbouring dark room from where it stands. Exercises typing with a hierarchy,
; constants, negative preconditions, equality and a disjunctive precondition.
(define (domain rooms)
  (:requirements :strips :typing :negative-preconditions :equality :disjunctive-preconditions)
  (:types place - object
          room corridor - place)
  (:constants hall - corridor)
  (:predicates
    (at ?p - place)
    (door ?a - place ?b - place)
    (lit ?r - room)
    (visited ?p - place))

  (:action move
    :parameters (?from - place ?to - place)
    :precondition (and (at ?from) (door ?from ?to) (not (= ?from ?to))
                       (or (= ?to hall) (lit ?to)))
    :effect (and (not (at ?from)) (at ?to) (visited ?to)))

  (:action light
    :parameters (?here - place ?r - room)
    :precondition (and (at ?here) (door ?here ?r) (not (lit ?r)))
    :effect (lit ?r)))
