# Manipulation: the target in the frame of the robot's base (distance, bearing, forward, lateral).
_target_: hri_pipeline.features.TargetInBaseFrame
include_height: false
