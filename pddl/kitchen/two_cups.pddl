; Two cups from table A to table B, one at a time (one gripper). The base has a stand pose
; of its own for each cup it picks up or puts down (free within a range, see bindings.yaml).
(define (problem two-cups)
  (:domain kitchen)
  (:objects start base_a1 base_a2 base_b1 base_b2 - location
            table_a table_b - table
            spot_a1 spot_a2 spot_b1 spot_b2 - spot
            cup1 cup2 - cup)
  (:init (robotat start) (handempty)
         (near base_a1 table_a) (near base_a2 table_a)
         (near base_b1 table_b) (near base_b2 table_b)
         (reaches base_a1 spot_a1) (reaches base_a2 spot_a2)
         (reaches base_b1 spot_b1) (reaches base_b2 spot_b2)
         (spoton spot_a1 table_a) (spoton spot_a2 table_a)
         (spoton spot_b1 table_b) (spoton spot_b2 table_b)
         (at cup1 spot_a1) (at cup2 spot_a2) (clear spot_b1) (clear spot_b2))
  (:goal (and (at cup1 spot_b1) (at cup2 spot_b2))))
