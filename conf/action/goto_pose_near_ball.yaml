# goToPose with the ball lying on the field (not at the goal): the same ball-unaware
# controller; touching the ball is a failure (collision). Its failure model predicts which
# drives pass the ball cleanly: the leg to an asserted subgoal near the ball (scenario
# soccer_ball_approach) must not push the ball it is about to approach.
defaults:
  - /features@features: goal_frame
  - /classifier@classifier: random_forest   # its own classifier: the run's `classifier` is the approach's tree
  - _self_

name: goto_pose_near_ball
failure_model: true     # a classifier of success is learned for it ...
duration_model: false   # ... its duration is goto_pose's (the same controller)
skill:
  _target_: hri_pipeline.skills.approach_ball.GotoPoseNearBall
n_train: 3000          # held-out accuracy 88.4 % with 1000, 90.6 % with 3000 (a ball near the path is a fine-grained concept)
n_test: 1000
features:
  obstacle: [ball_x, ball_y]
  via_m: [0.8, 1.2]     # goto_pose's pre-goal distances (robot.actions.goto_pose.skill)
  start_frame: true     # the ball as seen from the start: a start right next to it
plot:
  regions:              # predicted Fail/Success by start position; goal 1.5 m along +x, ball at the origin
    vary: [x, y]
    low: [-3.0, -3.0]
    high: [3.0, 3.0]
    fixed: {v: 0.0, x_g: 1.5, y_g: 0.0, phi_g: 0.0, v_g: 0.0, ball_x: 0.0, ball_y: 0.0}
    panels: {phi: [0.0, 1.5708, 3.14159, -1.5708]}
    markers: [[0.0, 0.0, "o"], [1.5, 0.0, "x"]]
sampler:                # goals near the ball, as an asserted subgoal is
  x: {low: -4.5, high: 4.5}
  y: {low: -2.5, high: 2.5}
  phi: {low: -3.14159, high: 3.14159}
  v: {low: 0.0, high: 0.5}
  ball_x: {low: -3.5, high: 3.5}
  ball_y: {low: -2.0, high: 2.0}
  x_g: {plus: ball_x, low: -2.0, high: 2.0}
  y_g: {plus: ball_y, low: -2.0, high: 2.0}
  phi_g: {low: -3.14159, high: 3.14159}
  v_g: {low: 0.0, high: 0.5}
