# Exactly the paper's goToPose feature space: dist, angle_to, angle_at, v, v_g.
_target_: hri_pipeline.features.PoseFeatures
mirror: true
turn_features: false
goal_offset_m: 0.0
