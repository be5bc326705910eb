# Failure prediction by extremely randomised trees: averaged leaves of many deep, randomly split
# trees give a smooth success probability near the Fail/Success border, where refinement looks
# for its choices (the guard of the soccer approach, conf/action/approach_ball_guard.yaml).
_target_: sklearn.ensemble.ExtraTreesClassifier
n_estimators: 100
min_samples_leaf: 10     # leaves of >= 10 approaches resolve risks of a few %: tuned on development seed 101 only
random_state: ${seed}
