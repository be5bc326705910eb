# Binding spec of the soccer domain (paper Sec. III, Fig. 8); format: hri_pipeline/planning/bindings.py.
# Objects pos1, pos2, ... are poses with attributes x, y (m), phi (rad), v (m/s).
defaults:                       # attributes no causal link binds or constrains
  x: [-5, 5]
  y: [-3, 3]
  phi: [-pi, pi]
  v: [0, 1.0]

actions:                        # PDDL parameter -> {attribute: skill parameter}; the skill is the one
                                # named like the action (approachball -> approach_ball) unless `skill:` says
  approachball:
    parameters:
      ?from: &start {x: x, y: y, phi: phi, v: v}
      ?to: &goal {x: x_g, y: y_g, phi: phi_g, v: v_g}
  dribbleball:
    parameters:
      ?from: *start
      ?to: *goal

bind:                           # links from the initial state: attribute := belief expression
  robot:
    ?p: {x: robot.x, y: robot.y, phi: robot.phi, v: robot.v}
  ball:
    ?p: {x: ball.x, y: ball.y}  # the belief has no ball orientation or speed
  target:
    ?p: {x: target.x, y: target.y, phi: target.phi, v: target.v}

constrain:                      # any causal link: attribute in [low, high] (composed by intersection)
  atball:
    ?p: {v: [0, 0.3], phi: [-pi, pi]}

ignore: []
