# B21 in the kitchen (simulated): round synchro-drive base (unicycle kinematics) with a
# 6-DOF arm (pybullet_data's xarm6, scaled x1.4, standing in for its PowerCube arm) and a
# constraint gripper. See hri_pipeline/sim/kitchen.py.
defaults:
  - /action@actions.navigate: navigate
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
  cup_sensing_sigma_m: 0.005         # pick_up reaches for the cup where it sees it (per-axis noise of a
                                      # tabletop RGB-D localisation), not where the plan put it
  wheel_track_m: 0.4                 # energy (sim.energy): the synchro drive counted as two wheel drives
  rolling_resistance: 0.02           # this far apart, rolling against 2 % of the 120 kg base's weight
  physics_hz: 60.0
  control_hz: 20.0
navigation:             # the kitchen's path planner: the navigate skill's and its feature space's
  _target_: hri_pipeline.navigation.PathPlanner
  table_size_m: [1.5, 1.0]            # pybullet_data's table top (navigate checks the world's)
  clearance_m: 0.3                    # path segments keep this far from every table top ...
  corner_margin_m: 0.45               # ... and turn at the tables' corners grown by this
  approach_m: [0.6, 0.3, 0.0]         # straight final approach along the goal heading (longest that fits)
  body_radius_m: 0.09                 # the arm column (the only part above a table's underside) touches a table closer
  room_length_m: ${robot.world.room_length_m}
  room_width_m: ${robot.world.room_width_m}
  wall_clearance_m: 0.3               # the base's radius (0.26 m) and a little
  min_table_gap_m: 1.0                # layouts with tables closer than this are refused
actions:
  navigate:
    skill:
      planner: ${robot.navigation}
      goto_pose:
        _target_: hri_pipeline.skills.goto_pose.GotoPose
        v_max_mps: ${robot.world.v_max_mps}
        a_max_mps2: ${robot.world.a_max_mps2}
        omega_max_radps: ${robot.world.omega_max_radps}
    features:
      planner: ${robot.navigation}
      merge_within_m: ${robot.actions.navigate.skill.pursuit.lookahead_m}   # corners within the pursuit's lookahead are one turn
      top_speed_mps: ${robot.actions.navigate.skill.goto_pose.v_max_mps}       # nominal_s: the path at the drive's top speed,
      turn_rate_radps: ${robot.actions.navigate.skill.goto_pose.omega_max_radps}  # its in-place turns at the top turn rate
      turn_in_place_rad: ${robot.actions.navigate.skill.pursuit.turn_in_place_rad}  # (start turns beyond this, and the end turn)
