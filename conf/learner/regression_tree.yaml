# Baseline: a regression tree with constant leaves.
_target_: sklearn.tree.DecisionTreeRegressor
min_samples_leaf: 4
random_state: ${seed}
