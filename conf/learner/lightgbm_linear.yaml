# Comparison learner: gradient-boosted trees with linear models in the leaves.
_target_: lightgbm.LGBMRegressor
linear_tree: true
n_estimators: 300
learning_rate: 0.05
num_leaves: 15
min_child_samples: 10
verbose: -1
n_jobs: 1
random_state: ${seed}
