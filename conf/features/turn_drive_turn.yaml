# The paper's pose features with the turn features, plus nominal_s: the duration of the
# turn-drive-turn plan the dribble makes (hri_pipeline/features/turn_drive_turn.py), at the
# rates of the skill beside it (an action's `skill`; conf/action/dribble_ball.yaml).
_target_: hri_pipeline.features.TurnDriveTurnFeatures
mirror: true
centre_to_ball_m: 0.3806      # the soccer world's hold_distance_m: robot centre to ball centre while dribbling
top_speed_mps: ${..skill.v_max_mps}
accel_mps2: ${..skill.a_max_mps2}
pivot_omega_radps: ${..skill.pivot_omega_radps}
pivot_alpha_radps2: ${..skill.pivot_alpha_radps2}
