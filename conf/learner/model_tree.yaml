# M5'-style model tree: linear models in the leaves, pruning and smoothing (the paper's learner).
_target_: hri_pipeline.models.M5ModelTree
split_criterion: best_linear   # M5's SDR split or the residual-SDR split, whichever fits better (see models/)
min_samples_split: 8
min_samples_leaf: 4
min_sd_fraction: 0.05
pruning: true
smoothing: true
smoothing_k: 15.0
clip_to_leaf_range: true       # a leaf predicts within the durations it was fitted on (not M5: see models/model_tree.py)
outside_leaf_box: pessimistic  # a row outside its leaf's training inputs: the larger of its leaf's and the nearest ancestor's prediction that holds it (not M5)
box_margin: 0.05
