# Binding spec of the kitchen domain; format: hri_pipeline/planning/bindings.py.
# Locations are base poses (x, y in m, phi in rad, v in m/s); spots are points on a table
# top (x, y, z in m). Belief fields: robot.{x,y,phi,v}; <table>.{x,y,z} (z: height of the
# top); <cup>.{x,y,z}. The robot works at a table from its -y side, facing +y.
defaults:
  x: [-5, 5]
  y: [-5, 5]
  phi: [-pi, pi]
  v: [0, 0.5]

actions:
  gotopose:                     # a drive around the tables (it stops at ?to: near makes v 0)
    skill: navigate
    parameters:
      ?from: {x: x, y: y, phi: phi, v: v}
      ?to: {x: x_g, y: y_g, phi: phi_g}
    context:                    # the tables it must go around, from the belief
      table_a_x: table_a.x
      table_a_y: table_a.y
      table_b_x: table_b.x
      table_b_y: table_b.y
  pickup:
    parameters:
      ?l: &base {x: x, y: y, phi: phi}
      ?s: &object {x: obj_x, y: obj_y, z: obj_z}
  putdown:
    parameters:
      ?l: *base
      ?s: *object

bind:
  robotat:                      # where the robot starts
    ?l: {x: robot.x, y: robot.y, phi: robot.phi, v: robot.v}
  at:                           # a spot a cup stands on initially is where the cup is
    ?s: {x: "{c}.x", y: "{c}.y"}
  clear:                        # a free spot to deliver to is where the belief says (spot_b1.x, ...)
    ?s: {x: "{s}.x", y: "{s}.y"}

constrain:
  near:                         # base pose along the table's -y side, stopped, turned towards it;
    ?l:                         # which of these poses reach the cup is the reachability model's call
      x: ["{t}.x - 0.8", "{t}.x + 0.8"]
      y: ["{t}.y - 1.1", "{t}.y - 0.6"]
      phi: [0.5 * pi - 1.0, 0.5 * pi + 1.0]
      v: [0, 0]
  spoton:                       # a spot is on the table top
    ?s:
      x: ["{t}.x - 0.3", "{t}.x + 0.3"]
      y: ["{t}.y - 0.25", "{t}.y + 0.1"]
      z: ["{t}.z", "{t}.z"]

ignore: [holding, handempty, reaches]
