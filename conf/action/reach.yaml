# reach: move the arm's joints to a waypoint q_g, arriving with joint velocity qd_g.
defaults:
  - /features@features: joint
  - _self_

name: reach
skill:
  _target_: hri_pipeline.skills.reach.Reach
  timeout_s: 10.0
n_train: 1100           # paper Table I (PowerCube): 1100 episodes
sampler:                # joint space (rad, rad/s)
  q1: {low: -2.0, high: 2.0}
  q2: {low: -1.8, high: 1.8}
  qd1: {low: -0.9, high: 0.9}     # the joint speed limits: refinement may choose any of them
  qd2: {low: -1.2, high: 1.2}
  q1_g: {like: q1}
  q2_g: {like: q2}
  qd1_g: {like: qd1}
  qd2_g: {like: qd2}
plot:                   # predicted time over the distance of joint 1 (joint 2 moves 0.5 rad)
  vary: q1_g
  label: dq1 (rad)
  low: 0.0
  high: 3.0
  fixed: {q1: 0.0, q2: 0.0, qd1: 0.0, qd2: 0.0, q2_g: 0.5, qd1_g: 0.0, qd2_g: 0.0}
