# B21 in the kitchen (simulated): round synchro-drive base (unicycle kinematics) with a
# 6-DOF arm (pybullet_data's xarm6, scaled x1.4, standing in for its PowerCube arm) and a
# constraint gripper. See hri_pipeline/sim/kitchen.py.
defaults:
  - /action@actions.goto_pose: goto_pose
  - /action@actions.reach: b21_reach
  - /action@actions.pick_up: pick_up
  - /action@actions.put_down: put_down
  - _self_

name: b21
world:
  _target_: hri_pipeline.sim.kitchen.KitchenWorld
  tables: [table_a, table_b]
  cups: [cup1, cup2]
  v_max_mps: 0.7
  a_max_mps2: 0.5
  omega_max_radps: 1.0
  alpha_max_radps2: 2.0
  room_length_m: 8.0
  room_width_m: 6.0
  arm_qdot_max_radps: 0.75
  arm_qddot_max_radps2: 1.0
  arm_rated_tool_m: [0.8, 0.0, 0.7]   # drives rated for the arm reaching 0.8 m at table height:
                                      # further out, base and shoulder accelerate slower
  physics_hz: 60.0
  control_hz: 20.0
actions:
  goto_pose:
    n_train: 2200       # paper Table I (B21 goToPose): 2200 episodes
    skill:
      v_max_mps: ${robot.world.v_max_mps}
      a_max_mps2: ${robot.world.a_max_mps2}
      omega_max_radps: ${robot.world.omega_max_radps}
    sampler:            # anywhere in the room (7 x 5 m usable), stopping at the goal
      x: {low: -3.5, high: 3.5}
      y: {low: -2.5, high: 2.5}
      phi: {low: -3.14159, high: 3.14159}
      v: {low: 0.0, high: 0.5}
      x_g: {like: x}
      y_g: {like: y}
      phi_g: {like: phi}
      v_g: {value: 0.0}
