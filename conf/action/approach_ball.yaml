# approachBall: goto_pose towards the pose behind the ball (x_g, y_g is the BALL position,
# phi_g / v_g the heading and speed of arrival). goto_pose knows nothing of the ball: touching
# it before the goal pose is reached is a failure (collision), predicted by a failure model.
defaults:
  - /features@features: goal_frame
  - _self_

name: approach_ball
failure_model: true     # a classifier of success is learned for it ...
duration_model: false   # ... its duration is predicted by goto_pose's model (see the scenarios)
skill:
  _target_: hri_pipeline.skills.approach_ball.ApproachBall
  ball_gap_m: 0.01      # ball-bar gap at the goal pose (1 cm: a late swing-in touches the ball)
n_train: 1000           # paper Table II: 1000 training episodes ...
n_test: 1000            # ... and another 1000 to test
features:
  goal_offset_m: 0.386  # pocket distance (0.376 m) + ball_gap_m: the robot's target behind the ball
  target_distance: true # + distance of the start from the ball
plot:
  regions:              # paper Fig. 6: predicted Fail/Success by start position, ball at the origin
    vary: [x, y]        # approached heading +x; one panel per start heading
    low: [-3.0, -3.0]
    high: [3.0, 3.0]
    fixed: {v: 0.0, x_g: 0.0, y_g: 0.0, phi_g: 0.0, v_g: 0.0}
    panels: {phi: [0.0, 1.5708, 3.14159, -1.5708]}
    markers: [[0.0, 0.0, "o"]]
sampler:
  x: {low: -4.5, high: 4.5}
  y: {low: -2.5, high: 2.5}
  phi: {low: -3.14159, high: 3.14159}
  v: {low: 0.0, high: 0.5}
  x_g: {low: -3.5, high: 3.5}
  y_g: {low: -2.0, high: 2.0}
  phi_g: {low: -3.14159, high: 3.14159}
  v_g: {low: 0.0, high: 0.3}
