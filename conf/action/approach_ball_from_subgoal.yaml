# approachBall practised from where asserted subgoals lie: the robot at rest (goto_pose stops
# there) facing the approach heading (the subgoal is aligned with it, within goto_pose's
# 0.15 rad tolerance), anywhere within 2 m of the ball (the subgoal's `near` box). The 1000
# random approaches of Table II hold almost no such starts (random headings and speeds), so
# their tree cannot tell a subgoal beside the ball (about 95 % success) from one behind it
# (100 %); this model, learned from such starts, guards the approach from a subgoal together
# with that tree (scenario soccer_ball_approach, subgoal.approach_failure_model).
defaults:
  - /features@features: goal_frame
  - /classifier@classifier: random_forest
  - _self_

name: approach_ball_from_subgoal
failure_model: true
duration_model: false   # its duration is goto_pose's
skill:
  _target_: hri_pipeline.skills.approach_ball.ApproachBall
  ball_gap_m: 0.01      # = approach_ball's
n_train: 3000
n_test: 1000
features:
  goal_offset_m: 0.386  # = approach_ball's
  target_distance: true
plot:
  regions:              # predicted Fail/Success by start position at rest facing +x, ball at the origin
    vary: [x, y]
    low: [-2.0, -2.0]
    high: [2.0, 2.0]
    fixed: {phi: 0.0, v: 0.0, x_g: 0.0, y_g: 0.0, phi_g: 0.0, v_g: 0.15}
    panels: {v_g: [0.0, 0.3]}
    markers: [[0.0, 0.0, "o"]]
sampler:
  x_g: {low: -3.5, high: 3.5}
  y_g: {low: -2.0, high: 2.0}
  phi_g: {low: -3.14159, high: 3.14159}
  v_g: {low: 0.0, high: 0.3}
  x: {plus: x_g, low: -2.0, high: 2.0}
  y: {plus: y_g, low: -2.0, high: 2.0}
  phi: {plus: phi_g, low: -0.15, high: 0.15}
  v: {low: 0.0, high: 0.05}
