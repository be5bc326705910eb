; Kitchen: a B21 robot with one gripper moves cups between tables.
; Locations are base poses (x, y, phi, v) the robot drives between; spots are places on a
; table top (x, y, z) where a cup stands. Their continuous meaning comes from the belief
; state and the constraint predicates near/spoton, see bindings.yaml.
(define (domain kitchen)
  (:requirements :strips :typing)
  (:types location table spot cup)
  (:predicates
    (robotat ?l - location)            ; the base stands at pose ?l
    (near ?l - location ?t - table)    ; from pose ?l the arm reaches table ?t
    (spoton ?s - spot ?t - table)      ; spot ?s is on the top of table ?t
    (at ?c - cup ?s - spot)            ; cup ?c stands on spot ?s
    (clear ?s - spot)                  ; nothing stands on spot ?s
    (reaches ?l - location ?s - spot)  ; the arm works on spot ?s from pose ?l
    (holding ?c - cup)                 ; the gripper holds cup ?c
    (handempty))                       ; the gripper is empty

  (:action gotopose
    :parameters (?from ?to - location)
    :precondition (robotat ?from)
    :effect (and (not (robotat ?from)) (robotat ?to)))

  (:action pickup
    :parameters (?c - cup ?s - spot ?t - table ?l - location)
    :precondition (and (robotat ?l) (near ?l ?t) (reaches ?l ?s) (spoton ?s ?t) (at ?c ?s) (handempty))
    :effect (and (holding ?c) (clear ?s) (not (at ?c ?s)) (not (handempty))))

  (:action putdown
    :parameters (?c - cup ?s - spot ?t - table ?l - location)
    :precondition (and (robotat ?l) (near ?l ?t) (reaches ?l ?s) (spoton ?s ?t) (holding ?c) (clear ?s))
    :effect (and (at ?c ?s) (handempty) (not (holding ?c)) (not (clear ?s)))))
