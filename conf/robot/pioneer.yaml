# Pioneer I soccer robot (simulated, AGILO RoboCuppers): differential drive, concave bar.
# Noise stands in for the real robot's variability: this is a simulated proxy.
defaults:
  - /action@actions.goto_pose: goto_pose
  - /action@actions.dribble_ball: dribble_ball
  - /action@actions.approach_ball: approach_ball
  - /action@actions.goto_pose_near_ball: goto_pose_near_ball
  - /action@actions.approach_ball_from_subgoal: approach_ball_from_subgoal
  - /action@actions.approach_ball_guard: approach_ball_guard
  - _self_

name: pioneer
label: simulated
world:
  _target_: hri_pipeline.sim.soccer.SoccerWorld
  v_max_mps: 1.0
  a_max_mps2: 1.0
  omega_max_radps: 2.0
  alpha_max_radps2: 6.0
  field_length_m: 10.0
  field_width_m: 6.0
  robot_radius_m: 0.25
  ball_radius_m: 0.11
  ball_mass_kg: 0.45
  wheel_track_m: 0.33     # energy (sim.energy): two wheel drives about the Pioneer I's track apart,
  rolling_resistance: 0.02  # rolling against 2 % of the weight (rubber wheels on carpet: 0.01-0.03)
  physics_hz: 120.0
  control_hz: 20.0
  noise:
    enabled: true
actions:                # the skills drive within the robot's limits
  goto_pose:
    skill:
      v_max_mps: ${robot.world.v_max_mps}
      a_max_mps2: ${robot.world.a_max_mps2}
      omega_max_radps: ${robot.world.omega_max_radps}
