# Per joint: distance to go and the start/goal velocities along the motion.
_target_: hri_pipeline.features.JointFeatures
n_joints: 2
