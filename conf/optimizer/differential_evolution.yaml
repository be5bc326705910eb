# scipy differential evolution (vectorised; flat-fitness stops relaxed).
_target_: hri_pipeline.optimization.differential_evolution.DifferentialEvolutionOptimizer
popsize: 10
maxiter: 60
