; One cup from table A to table B. The robot starts at pose start; base_a and base_b are
; where it stands at the tables (free within a range, see bindings.yaml).
(define (problem one-cup)
  (:domain kitchen)
  (:objects start base_a base_b - location
            table_a table_b - table
            spot_a1 spot_b1 - spot
            cup1 - cup)
  (:init (robotat start) (handempty)
         (near base_a table_a) (near base_b table_b)
         (reaches base_a spot_a1) (reaches base_b spot_b1)
         (spoton spot_a1 table_a) (spoton spot_b1 table_b)
         (at cup1 spot_a1) (clear spot_b1))
  (:goal (at cup1 spot_b1)))
