# Comparison learner: scikit-learn's histogram gradient boosting (constant leaves).
_target_: sklearn.ensemble.HistGradientBoostingRegressor
max_iter: 300
learning_rate: 0.05
random_state: ${seed}
