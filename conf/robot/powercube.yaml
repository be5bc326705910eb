# PowerCube arm (Amtec), two revolute joints of a planar arm, as in the paper's letters.
defaults:
  - /action@actions.reach: reach
  - _self_

name: powercube
world:
  _target_: hri_pipeline.sim.arm.PowerCubeArmWorld
  physics_hz: 240.0
  control_hz: 240.0
  qdot_max_radps: {q1: 0.9, q2: 1.2}
  qddot_max_radps2: {q1: 1.5, q2: 2.5}
  joint_range_rad: {q1: [-2.5, 2.5], q2: [-2.2, 2.2]}
  noise: true
