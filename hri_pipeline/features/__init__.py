"""Feature spaces (task context + parameters -> features); no other hri_pipeline imports."""

from hri_pipeline.features.base import FeatureSpace, RawFeatures, wrap_angle
from hri_pipeline.features.base_frame import TargetInBaseFrame
from hri_pipeline.features.goal_frame import GoalFrameFeatures
from hri_pipeline.features.joint import JointFeatures
from hri_pipeline.features.path import PathFeatures
from hri_pipeline.features.pose import PoseFeatures
from hri_pipeline.features.turn_drive_turn import TurnDriveTurnFeatures

__all__ = ["FeatureSpace", "GoalFrameFeatures", "JointFeatures", "PathFeatures", "PoseFeatures", "RawFeatures", "TargetInBaseFrame", "TurnDriveTurnFeatures", "wrap_angle"]
