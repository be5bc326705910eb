# Failure prediction: a decision tree (the paper's learner for collisions).
_target_: sklearn.tree.DecisionTreeClassifier
min_samples_leaf: 5
max_depth: 8
random_state: ${seed}
