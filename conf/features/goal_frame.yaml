# Failure prediction: the start pose in the frame of the goal (paper Fig. 6).
_target_: hri_pipeline.features.GoalFrameFeatures
goal_offset_m: 0.0
mirror: true
target_distance: false   # approach_ball: true (distance from the ball: starts next to it touch it)
# obstacle: [ball_x, ball_y], via_m: [...]: where an obstacle lies (goto_pose_near_ball)
