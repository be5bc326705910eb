# A drive around furniture: features of the path the navigating skill's planner plans (length,
# detour, turns; see hri_pipeline/features/path.py). `planner` must be the skill's planner (the
# B21 sets robot.navigation); the default is the planner's own defaults.
_target_: hri_pipeline.features.PathFeatures
planner:
  _target_: hri_pipeline.navigation.PathPlanner
