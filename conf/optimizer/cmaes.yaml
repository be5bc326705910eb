# CMA-ES (cma package); INVALID points get a large finite penalty.
_target_: hri_pipeline.optimization.cmaes.CMAESOptimizer
sigma0: 0.3
popsize: 48
max_evaluations: 5000
