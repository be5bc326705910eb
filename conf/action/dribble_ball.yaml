# dribbleBall: move with the ball at the bar from one ball position to another.
defaults:
  - /features@features: turn_drive_turn   # pose features + the plan's nominal time, at the skill's rates
  - _self_

name: dribble_ball
failure_model: true       # also learn when it fails (ball lost, timeout): refinement prices the dribble's risk
skill:
  _target_: hri_pipeline.skills.dribble_ball.DribbleBall
  arcs: false             # turn-drive-turn: pivot to face the goal, straight, pivot into its heading
  v_max_mps: 0.8
  a_max_mps2: 0.5
  pivot_omega_radps: 0.3  # slow pivots keep the ball at the bar (turning with the ball is costly)
  pivot_alpha_radps2: 1.5
  timeout_s: 60.0
n_train: 750            # paper Table I (Pioneer, simulated): 750 episodes
sampler:
  x: {low: -4.0, high: 4.0}
  y: {low: -2.2, high: 2.2}
  phi: {low: -3.14159, high: 3.14159}
  v: {low: 0.0, high: 0.3}
  x_g: {like: x}
  y_g: {like: y}
  phi_g: {like: phi}
  v_g: {value: 0.0}
plot:                   # predicted time over the heading the robot starts dribbling with
  vary: phi             # target straight along +x: angle_to = -phi
  label: start heading phi
  low: -3.14159
  high: 3.14159
  fixed: {x: 0.0, y: 0.0, v: 0.0, x_g: 3.0, y_g: 0.0, phi_g: 0.0, v_g: 0.0}
