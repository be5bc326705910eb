# Per joint: distance to go, the start/goal velocities along the motion and their squares.
_target_: hri_pipeline.features.JointFeatures
n_joints: 2
squared_velocities: true   # the terms in which profile time is linear
