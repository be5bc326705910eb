# Uniform random search (a baseline).
_target_: hri_pipeline.optimization.random_search.RandomSearchOptimizer
