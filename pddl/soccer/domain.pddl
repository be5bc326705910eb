; Soccer: approaching and dribbling the ball (paper Fig. 4).
; Symbols pos1, pos2, ... are labels of poses; their meaning (x, y, phi, v) comes from the
; belief state through the causal links, see bindings.yaml.
(define (domain soccer)
  (:requirements :strips)
  (:predicates
    (robot ?p)      ; the robot is at pose ?p
    (ball ?p)       ; the ball is at ?p
    (atball ?p)     ; the robot is at ?p with the ball at its dribbling bar
    (target ?p))    ; ?p is where the ball is to be dribbled

  (:action approachball
    :parameters (?from ?to)
    :precondition (and (robot ?from) (ball ?to))
    :effect (and (not (robot ?from)) (atball ?to)))

  (:action dribbleball
    :parameters (?from ?to)
    :precondition (and (atball ?from) (target ?to))
    :effect (and (not (atball ?from)) (not (ball ?from))
                 (atball ?to) (ball ?to) (robot ?to))))
