# goToPose: drive from a start pose (x, y, phi, speed v) to a goal pose with speed v_g.
defaults:
  - /features@features: pose
  - _self_

name: goto_pose
skill:
  _target_: hri_pipeline.skills.goto_pose.GotoPose
  timeout_s: 30.0
n_train: 750            # paper Table I (Pioneer, simulated): 750 episodes
sampler:                # random task contexts on the field (metres, radians, m/s)
  x: {low: -4.5, high: 4.5}
  y: {low: -2.5, high: 2.5}
  phi: {low: -3.14159, high: 3.14159}
  v: {low: 0.0, high: 0.5}
  x_g: {like: x}
  y_g: {like: y}
  phi_g: {like: phi}
  v_g: {low: 0.0, high: 0.3}
plot:                   # paper Fig. 5: predicted time over angle_at in a fixed situation
  vary: phi_g           # with the goal straight ahead, angle_at = phi_g
  label: angle_at
  low: -3.14159
  high: 3.14159
  fixed: {x: 0.0, y: 0.0, phi: 0.0, v: 0.0, x_g: 1.5, y_g: 0.0, v_g: 0.0}   # dist 1.5 m, angle_to 0
