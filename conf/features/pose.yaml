# The paper's goToPose features (dist, angle_to, angle_at, v, v_g) plus two turn features.
_target_: hri_pipeline.features.PoseFeatures
mirror: true
turn_features: true   # abs_angle_at, heading_change (see hri_pipeline/features/pose.py)
goal_offset_m: 0.0
