# Every evaluation of the paper for report.seeds, in one report (Markdown + figures, logged as
# the report run's artifacts): python -m hri_pipeline scenario=paper_report
# A finished run of the same configuration and code is reused from MLflow; the rest run now,
# one after another, in child processes that inherit this command's overrides (tracking,
# data_dir, workers, executor, ...). Each row: mean over the seeds with its 95 % interval,
# every seed's value, n and p where they apply, the paper's figure and whether the mean meets it.
# The execution scenarios evaluate on episodes 2000-2099, a block no development run used
# (development: seeds >= 100, layouts dev_*, episodes 1000-1599 of soccer_ball_approach; the
# README's per-scenario figures are episodes 0-99).
name: paper_report
kind: report
stages: [report]
report:
  seeds: [0, 1, 2]
  output_dir: report           # report.md and figures/ (relative to the working directory)
  readme: null                 # e.g. README.md: its paper_report section gets the table
evaluations:
  pioneer_models: {robot: pioneer, scenario: action_models}
  pioneer_real_models: {robot: pioneer_real, scenario: action_models}
  b21_models: {robot: b21, scenario: action_models}
  powercube_models: {robot: powercube, scenario: action_models}
  ball_approach: {robot: pioneer, scenario: soccer_ball_approach, overrides: [++scenario.first_episode=2000]}
  soccer: {robot: pioneer, scenario: soccer_approach_dribble, overrides: [++scenario.first_episode=2000]}
  kitchen_1: {robot: b21, scenario: kitchen_one_cup, overrides: [++scenario.first_episode=2000]}
  kitchen_2: {robot: b21, scenario: kitchen_two_cups, overrides: [++scenario.first_episode=2000]}
  letters: {robot: powercube, scenario: letters}
rows:
  # Table I: held-out relative MAE of the duration models (lower is better)
  - {table: I, label: Pioneer goToPose, evaluation: pioneer_models, metric: train/goto_pose.relative_mae, scale: 100, unit: " %", paper: scenario.paper.pioneer.goto_pose.relative_mae_pct, better: lower, n: robot.actions.goto_pose.n_train}
  - {table: I, label: Pioneer dribbleBall, evaluation: pioneer_models, metric: train/dribble_ball.relative_mae, scale: 100, unit: " %", paper: scenario.paper.pioneer.dribble_ball.relative_mae_pct, better: lower, n: robot.actions.dribble_ball.n_train}
  - {table: I, label: "Pioneer goToPose, simulated proxy of the real robot (paper: real robot)", evaluation: pioneer_real_models, metric: train/goto_pose.relative_mae, scale: 100, unit: " %", paper: scenario.paper.pioneer_real.goto_pose.relative_mae_pct, better: lower, n: robot.actions.goto_pose.n_train}
  - {table: I, label: "Pioneer dribbleBall, simulated proxy of the real robot (paper: real robot)", evaluation: pioneer_real_models, metric: train/dribble_ball.relative_mae, scale: 100, unit: " %", paper: scenario.paper.pioneer_real.dribble_ball.relative_mae_pct, better: lower, n: robot.actions.dribble_ball.n_train}
  - {table: I, label: "what the disturbances cost: proxy's goToPose MAE / simulated Pioneer's", evaluation: pioneer_real_models, metric: train/goto_pose.mae_s, divide_by: {evaluation: pioneer_models, metric: train/goto_pose.mae_s}, unit: " x", better: none}
  - {table: I, label: "what the disturbances cost: proxy's dribbleBall MAE / simulated Pioneer's", evaluation: pioneer_real_models, metric: train/dribble_ball.mae_s, divide_by: {evaluation: pioneer_models, metric: train/dribble_ball.mae_s}, unit: " x", better: none}
  - {table: I, label: "B21 goToPose (navigate)", evaluation: b21_models, metric: train/navigate.relative_mae, scale: 100, unit: " %", paper: scenario.paper.b21.navigate.relative_mae_pct, better: lower, n: robot.actions.navigate.n_train}
  - {table: I, label: B21 reach, evaluation: b21_models, metric: train/reach.relative_mae, scale: 100, unit: " %", paper: scenario.paper.b21.reach.relative_mae_pct, better: lower, n: robot.actions.reach.n_train}
  - {table: I, label: PowerCube reach, evaluation: powercube_models, metric: train/reach.relative_mae, scale: 100, unit: " %", paper: scenario.paper.powercube.reach.relative_mae_pct, better: lower, n: robot.actions.reach.n_train}
  # Table II: the approach_ball decision tree on held-out approaches
  - {table: II, label: approach_ball failure model accuracy, evaluation: ball_approach, metric: failure/approach_ball.accuracy, scale: 100, unit: " %", paper: scenario.paper.table_II_accuracy_pct, better: higher, n: robot.actions.approach_ball.n_test}
  # Table III: greedy (baseline) against refined; paired over the episodes both succeeded, and
  # over all episodes (a failure costs its time + the scenario's retry_penalty_s)
  - {table: III, label: "Soccer (simulated), paired", evaluation: soccer, metric: compare/refined.improvement, scale: 100, unit: " %", paper: scenario.paper.improvement_pct, n: compare/refined.n_paired, p: compare/refined.p_value}
  - {table: III, label: "Soccer (simulated), all episodes", evaluation: soccer, metric: compare/refined.all_improvement, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.all_p_value}
  - {table: III, label: "Soccer (simulated), success greedy", evaluation: soccer, metric: eval/greedy.success_rate, scale: 100, unit: " %", n: compare/refined.n}
  - {table: III, label: "Soccer (simulated), success refined (p: McNemar)", evaluation: soccer, metric: eval/refined.success_rate, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.mcnemar_p}
  - {table: III, label: "Soccer (simulated), oracle's gain reached", evaluation: soccer, metric: oracle/share_of_gain, scale: 100, unit: " %", n: oracle/n_used}
  - {table: III, label: "Soccer (simulated), oracle's gain reached within refined's risk policy", evaluation: soccer, metric: oracle/policy_share_of_gain, scale: 100, unit: " %", n: oracle/policy_n_used}
  - {table: III, label: "Kitchen (Sc. 1), paired", evaluation: kitchen_1, metric: compare/refined.improvement, scale: 100, unit: " %", paper: scenario.paper.improvement_pct, n: compare/refined.n_paired, p: compare/refined.p_value}
  - {table: III, label: "Kitchen (Sc. 1), all episodes", evaluation: kitchen_1, metric: compare/refined.all_improvement, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.all_p_value}
  - {table: III, label: "Kitchen (Sc. 1), delivered greedy", evaluation: kitchen_1, metric: eval/greedy.success_rate, scale: 100, unit: " %", n: compare/refined.n}
  - {table: III, label: "Kitchen (Sc. 1), delivered refined (p: McNemar)", evaluation: kitchen_1, metric: eval/refined.success_rate, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.mcnemar_p}
  - {table: III, label: "Kitchen (Sc. 2), paired", evaluation: kitchen_2, metric: compare/refined.improvement, scale: 100, unit: " %", paper: scenario.paper.improvement_pct, n: compare/refined.n_paired, p: compare/refined.p_value}
  - {table: III, label: "Kitchen (Sc. 2), all episodes", evaluation: kitchen_2, metric: compare/refined.all_improvement, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.all_p_value}
  - {table: III, label: "Kitchen (Sc. 2), delivered greedy", evaluation: kitchen_2, metric: eval/greedy.success_rate, scale: 100, unit: " %", n: compare/refined.n}
  - {table: III, label: "Kitchen (Sc. 2), delivered refined (p: McNemar)", evaluation: kitchen_2, metric: eval/refined.success_rate, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.mcnemar_p}
  - {table: III, label: "Manipulation (letters), paired", evaluation: letters, metric: compare/refined.improvement, scale: 100, unit: " %", paper: scenario.paper.improvement_pct, n: compare/refined.n_paired, p: compare/refined.p_value}
  - {table: III, label: "Manipulation (letters), all episodes", evaluation: letters, metric: compare/refined.all_improvement, scale: 100, unit: " %", n: compare/refined.n, p: compare/refined.all_p_value}
  # Sec. V: random ball approaches without and with subgoal assertion
  - {table: Sec. V, label: success without assertion, evaluation: ball_approach, metric: eval/without_assertion.success_rate, scale: 100, unit: " %", paper: scenario.paper.success_without_pct, better: none, n: compare/with_assertion.n}
  - {table: Sec. V, label: "success with assertion (p: McNemar)", evaluation: ball_approach, metric: eval/with_assertion.success_rate, scale: 100, unit: " %", paper: scenario.paper.success_with_pct, n: compare/with_assertion.n, p: compare/with_assertion.mcnemar_p}
  - {table: Sec. V, label: approaches asserted, evaluation: ball_approach, metric: eval/with_assertion.asserted_rate, scale: 100, unit: " %", paper: scenario.paper.predicted_fail_pct, better: none, n: compare/with_assertion.n}
figures:
  - {label: "Fig. 5: goToPose's predicted duration over the goal heading", evaluation: pioneer_models, artifact: figures/goto_pose_prediction_over_phi_g.png}
  - {label: "Fig. 6: where the approach_ball failure model predicts a collision", evaluation: pioneer_models, artifact: figures/approach_ball_failure_regions.png}
  - {label: "Fig. 9: the soccer chain's predicted durations over the approach heading", evaluation: soccer, artifact: figures/search_space_pos2.phi.png}
  - {label: "Fig. 11: asserted subgoals", evaluation: ball_approach, artifact: figures/asserted_subgoals.png}
  - {label: "Fig. 12: letters with and without refinement", evaluation: letters, artifact: figures/letters_joint_space.png}
