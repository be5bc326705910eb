# The paper's features without exploiting the robot's left/right symmetry.
_target_: hri_pipeline.features.PoseFeatures
mirror: false
goal_offset_m: 0.0
