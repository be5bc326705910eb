# Random ball approaches with and without subgoal assertion (paper Sec. V, Fig. 11, Table II).
# goto_pose knows nothing of the ball; a decision tree learned from 1000 approaches predicts
# when it bumps into the ball; then a goto_pose to a refined subgoal is inserted first.
name: soccer_ball_approach
kind: assertion
stages: [train, evaluate]
action: approach_ball          # robot.actions.approach_ball: sampler = the random approaches
n_episodes: 100
subgoal:
  skill: goto_pose             # reaches the asserted subgoal
  goal_parameters: [x_g, y_g, phi_g, v_g]
  start_parameters: [x, y, phi, v]
  ranges:                      # where the subgoal may lie (field, m; rad; m/s)
    x: [-4.5, 4.5]
    y: [-2.5, 2.5]
    phi: [-3.14159, 3.14159]
    v: [0.0, 0.5]
models:                        # duration predictors for refining the subgoal
  approach_ball:
    action: goto_pose
    features: {goal_offset_m: 0.386}   # = robot.actions.approach_ball.features.goal_offset_m
figures:
  n_approaches: 4
paper: "Table II: 89 % correct; Sec. V: success 47 % -> 97 % (52 % predicted to fail)"
