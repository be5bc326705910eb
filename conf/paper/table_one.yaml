# The paper's Table I (duration models): robot -> action -> n, mean duration, MAE and MAE as
# a percentage of the mean. Scenarios print it beside our figures (action_models) or take its
# relative MAE as the target to reach (active_learning).
pioneer:
  goto_pose: {n: 750, mean_s: 6.2, mae_s: 0.22, relative_mae_pct: 3.5}
  dribble_ball: {n: 750, mean_s: 7.4, mae_s: 0.29, relative_mae_pct: 3.9}
pioneer_real:         # the paper's real-robot rows, beside the simulated proxy's
  goto_pose: {n: 290, mean_s: 6.4, mae_s: 0.32, relative_mae_pct: 5.0}
  dribble_ball: {n: 202, mean_s: 7.7, mae_s: 0.43, relative_mae_pct: 5.6}
b21:
  navigate: {n: 2200, mean_s: 9.0, mae_s: 0.52, relative_mae_pct: 5.8}   # the paper's B21 goToPose
  reach: {n: 2200, mean_s: 2.6, mae_s: 0.10, relative_mae_pct: 3.8}
powercube:
  reach: {n: 1100, mean_s: 2.9, mae_s: 0.21, relative_mae_pct: 7.2}
