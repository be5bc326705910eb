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
plot:
  vary: dq1
  low: 0.0
  high: 3.0
  fixed: {dq2: 0.5}
