# approachBall's failure model as refinement uses it: where may the approach heading and speed
# lie so that goto_pose does not swing the bar into the ball? Refinement picks the headings the
# next action wants (the dribble's), often ones from which the robot must curve around the
# ball, and an optimiser finds exactly the choices a model wrongly accepts. The Table II tree
# (approach_ball.yaml: the paper's 1000 episodes) is too coarse for that: on development seed
# 100, 15 % of the approaches it let refinement choose collided (each heading executed 8 times).
# This model learns the same approaches from far more episodes, with the ball's clearance from
# goto_pose's path as features, by extra trees (there: 0.3 % collided).
defaults:
  - /features@features: goal_frame
  - /classifier@classifier: extra_trees
  - _self_

name: approach_ball_guard
failure_model: true
duration_model: false   # its duration is goto_pose's
skill:
  _target_: hri_pipeline.skills.approach_ball.ApproachBall
  ball_gap_m: 0.01      # = approach_ball's
n_train: 24000
n_test: 2000
features:
  goal_offset_m: 0.386  # = approach_ball's
  target_distance: true
  obstacle: [x_g, y_g]  # the ball itself: its clearance from the path via goto_pose's pre-goal ...
  via_m: [0.8, 1.2]     # ... (robot.actions.goto_pose.skill: front_pre_goal_m, pre_goal_m)
  start_frame: true     # ... and as the robot sees it at the start
sampler:                # = approach_ball's: random starts, balls, headings and speeds
  x: {low: -4.5, high: 4.5}
  y: {low: -2.5, high: 2.5}
  phi: {low: -3.14159, high: 3.14159}
  v: {low: 0.0, high: 0.5}
  x_g: {low: -3.5, high: 3.5}
  y_g: {low: -2.0, high: 2.0}
  phi_g: {low: -3.14159, high: 3.14159}
  v_g: {low: 0.0, high: 0.3}
