# Failure prediction by a random forest: averaged leaf shares are a smoother, better-calibrated
# success probability than one tree's (a comparison learner; the guard of an asserted leg).
_target_: sklearn.ensemble.RandomForestClassifier
n_estimators: 50
min_samples_leaf: 5
random_state: ${seed}
