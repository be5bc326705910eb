; Robot at pos1, ball at pos2: approach the ball and dribble it to pos3 (paper Figs. 1, 7, 8).
(define (problem approach-dribble)
  (:domain soccer)
  (:objects pos1 pos2 pos3)
  (:init (robot pos1) (ball pos2) (target pos3))
  (:goal (ball pos3)))
